// evolution/src/presets_data.h: the embedded preset texts, defined in the generated presets_data.cpp.
#pragma once

#include <vector>

#include "evolution/presets.h"

namespace evolution::detail {

/// Every assets/experiments/*.json file as (file stem, text), in the order CMake lists them.
std::vector<Preset> embeddedPresets();

} // namespace evolution::detail
