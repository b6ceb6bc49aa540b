// storage/presets.h: the paper's experiments, compiled into the binary from assets/experiments/*.json.
#pragma once

#include <string>
#include <vector>

namespace storage {

/// One preset: its name and the JSON text of its experiment file.
struct Preset {
    std::string name;  ///< file stem, e.g. "layered"
    std::string json;  ///< the file's text
};

/// Every preset, sorted by name.
const std::vector<Preset>& presets();
/// The preset's JSON text; throws common::Error listing the known names if there is none.
const std::string& presetJson(const std::string& name);

}  // namespace storage
