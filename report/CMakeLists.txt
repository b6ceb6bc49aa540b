# report: the self-contained HTML report of evolve output folders (apps/report; evolve writes report.html).
# Above study/ (it reads finished folders back and uses the rank tests): apps -> report -> study -> storage.
set(LE_REPORT_JS ${CMAKE_CURRENT_SOURCE_DIR}/../assets/report/viewer.js)
set(LE_REPORT_COMPARE_JS ${CMAKE_CURRENT_SOURCE_DIR}/../assets/report/compare.js)
set(LE_REPORT_CSS ${CMAKE_CURRENT_SOURCE_DIR}/../assets/report/viewer.css)
set(LE_REPORT_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cpp)
add_custom_command(
  OUTPUT ${LE_REPORT_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${LE_REPORT_ASSETS_CPP} -DJS=${LE_REPORT_JS} -DCOMPARE_JS=${LE_REPORT_COMPARE_JS} -DCSS=${LE_REPORT_CSS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${LE_REPORT_JS} ${LE_REPORT_COMPARE_JS} ${LE_REPORT_CSS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding the report viewer (assets/report/viewer.js, compare.js, viewer.css)"
  VERBATIM
)

add_library(report
  src/replay_data.cpp
  src/page.cpp
  src/compare_data.cpp
  src/comparison.cpp
  src/inputs.cpp
  ${LE_REPORT_ASSETS_CPP}
)
add_library(report::report ALIAS report)
target_include_directories(report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(report
  PUBLIC study::study storage::storage evolution::evolution controller::controller common::common
         nlohmann_json::nlohmann_json
)
le_set_warnings(report)
