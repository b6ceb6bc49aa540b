// storage/src/presets_data.h: the embedded preset and world-profile texts, defined in the generated
// presets_data.cpp and worlds_data.cpp.
#pragma once

#include <vector>

#include "storage/presets.h"

namespace storage::detail {

/// Every assets/experiments/*.json file as (file stem, text), in the order CMake lists them.
std::vector<Preset> embeddedPresets();
/// Every assets/worlds/*.json file as (file stem, text), in the order CMake lists them.
std::vector<Preset> embeddedWorlds();

}  // namespace storage::detail
