// report/src/report_assets.h: the viewer's script and style, embedded at build time (report/cmake/embed_text.cmake).
#pragma once

namespace report::detail {

const char* viewerJs();   ///< assets/report/viewer.js
const char* compareJs();  ///< assets/report/compare.js (the comparison section, called by viewer.js)
const char* viewerCss();  ///< assets/report/viewer.css

}  // namespace report::detail
