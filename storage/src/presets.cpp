// storage/src/presets.cpp: the paper's experiments, compiled in from assets/experiments/*.json.
#include "storage/presets.h"

#include <algorithm>

#include "common/error.h"
#include "presets_data.h"

namespace storage {

const std::vector<Preset>& presets()
{
    // Built once on first use and never changed: immutable data, not mutable state.
    static const std::vector<Preset> all = [] {
        std::vector<Preset> list = detail::embeddedPresets();
        std::sort(list.begin(), list.end(), [](const Preset& a, const Preset& b) { return a.name < b.name; });
        return list;
    }();
    return all;
}

const std::string& presetJson(const std::string& name)
{
    const std::vector<Preset>& all = presets();
    const auto it = std::find_if(all.begin(), all.end(), [&](const Preset& p) { return p.name == name; });
    if (it != all.end()) return it->json;
    std::string names;
    for (const Preset& p : all) names += (names.empty() ? "" : ", ") + p.name;
    throw common::Error("no preset named '" + name + "'; known presets: " + names);
}

}  // namespace storage
