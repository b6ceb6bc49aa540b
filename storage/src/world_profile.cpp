// storage/src/world_profile.cpp: the embedded world profiles, --world NAME|FILE and --set world.* on a world.
#include "storage/world_profile.h"

#include <algorithm>
#include <filesystem>

#include "common/error.h"
#include "json_reader.h"
#include "presets_data.h"
#include "storage/atomic_file.h"
#include "storage/json_text.h"
#include "storage/user_file.h"
#include "storage/world_file.h"

namespace storage {

namespace {

std::string knownNames()
{
    std::string names;
    for (const WorldProfile& p : worldProfiles()) names += (names.empty() ? "" : ", ") + p.name;
    return names;
}

}  // namespace

const std::vector<WorldProfile>& worldProfiles()
{
    // Built once on first use and never changed: immutable data, not mutable state.
    static const std::vector<WorldProfile> all = [] {
        std::vector<WorldProfile> list;
        for (const Preset& p : detail::embeddedWorlds()) list.push_back({p.name, p.json});
        std::sort(list.begin(), list.end(),
                  [](const WorldProfile& a, const WorldProfile& b) { return a.name < b.name; });
        return list;
    }();
    return all;
}

bool isWorldProfile(const std::string& name)
{
    const std::vector<WorldProfile>& all = worldProfiles();
    return std::any_of(all.begin(), all.end(), [&](const WorldProfile& p) { return p.name == name; });
}

sim::WorldConfig worldProfile(const std::string& name)
{
    for (const WorldProfile& p : worldProfiles()) {
        if (p.name == name) {
            const std::string source = "world profile " + name + " (assets/worlds/" + name + ".json)";
            return worldFromJson(parseJsonText(p.json, source), source, sim::WorldConfig{});
        }
    }
    throw common::Error("no world profile named '" + name + "'; known profiles: " + knownNames());
}

sim::WorldConfig loadWorldFile(const std::string& path)
{
    return worldFromJson(parseJsonText(readUserFile(path, FileKind::World), path), path, sim::WorldConfig{});
}

ResolvedWorld resolveWorld(const std::string& nameOrFile, const std::string& flag)
{
    if (isWorldProfile(nameOrFile)) return {nameOrFile, worldProfile(nameOrFile)};
    std::error_code ec;
    if (nameOrFile.empty() || !std::filesystem::is_regular_file(nameOrFile, ec)) {
        throw common::Error(flag + " " + nameOrFile + ": neither an embedded world profile (" + knownNames() +
                            ") nor a file");
    }
    try {
        return {kFileProfilePrefix + nameOrFile, loadWorldFile(nameOrFile)};
    } catch (const common::Error& e) {
        common::rethrowWithContext(flag, e);
    }
}

void applyWorld(nlohmann::json& experimentDocument, const ResolvedWorld& world)
{
    experimentDocument["worldProfile"] = world.profile;
    if (isWorldProfile(world.profile)) {
        experimentDocument.erase("world");  // the experiment's overrides are below --world
    } else {
        experimentDocument["world"] = toJson(world.world);  // every key: the experiment reads back without the file
    }
}

sim::WorldConfig applyWorldSettings(const sim::WorldConfig& world, const std::vector<std::string>& settings)
{
    nlohmann::json document = toJson(world);
    for (const std::string& setting : settings) {
        const std::size_t equals = setting.find('=');
        const std::string key = setting.substr(0, equals);
        const std::string where = "--set " + key;
        if (equals == std::string::npos || key.rfind("world.", 0) != 0 || key.size() <= 6)
            throw common::Error("--set " + setting + ": expected world.KEY=VALUE, e.g. world.haltSteps=50");
        const std::string name = key.substr(6);
        if (name == detail::kObstacleCountKey) throw common::Error(where + ": " + detail::kObstacleCountRefused);
        if (!document.contains(name)) {
            std::string keys;
            for (const auto& [k, v] : document.items()) keys += (keys.empty() ? "" : ", ") + k;
            throw common::Error(where + ": no such key (world has keys " + keys + ")");
        }
        const std::string text = setting.substr(equals + 1);
        nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
        // As evolve's --set: a string key stays a string even if it looks like a literal.
        if (value.is_discarded() || (document[name].is_string() && !value.is_string())) value = text;
        document[name] = value;
    }
    return worldFromJson(document, settings.empty() ? "the world" : "the world with the command line's --set",
                         sim::WorldConfig{});
}

}  // namespace storage
