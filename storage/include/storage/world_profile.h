// storage/world_profile.h: world profiles (assets/worlds/<name>.json, embedded like the presets), the
// `--world NAME|FILE` flag of evolve, replay and analyze, and `--set world.KEY=VALUE` on a world alone.
// Precedence, lowest first: the profile an experiment names ("worldProfile") < the experiment's "world"
// overrides < --world < --set world.* (docs/DECISIONS.md, "World profiles").
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/world_config.h"

namespace storage {

/// The profile of an experiment that names none: every file written before profiles existed is in it,
/// and it is sim::WorldConfig's defaults bit for bit (tested).
inline constexpr const char* kLegacyWorldProfile = "spec-v2";
/// The world of what has no experiment (replay --reference, analyze world without --world).
inline constexpr const char* kDefaultWorldProfile = "calibrated";
/// How a world read from a file is labelled in an experiment ("file:" + the path as given). Such an
/// experiment lists every world key itself, so it reads back without the file.
inline constexpr const char* kFileProfilePrefix = "file:";

/// One embedded profile: its name (the file stem) and the file's text.
struct WorldProfile {
    std::string name;  ///< e.g. "spec-v2"
    std::string json;  ///< the file's text: an object of the experiment's "world" keys
};

/// Every embedded profile, sorted by name.
const std::vector<WorldProfile>& worldProfiles();
/// True if `name` is an embedded profile.
bool isWorldProfile(const std::string& name);
/// The embedded profile's world (its keys over sim::WorldConfig's defaults). Throws common::Error listing
/// the known names if there is none.
sim::WorldConfig worldProfile(const std::string& name);
/// A profile file's world: the "world" section's keys, strictly (unknown key, bad value: the error names
/// the file and the key); keys it leaves out take sim::WorldConfig's defaults. Validated.
sim::WorldConfig loadWorldFile(const std::string& path);

/// A world with the name it was chosen by.
struct ResolvedWorld {
    std::string profile;  ///< an embedded profile's name, or "file:PATH"
    sim::WorldConfig world;
};

/// `--world NAME|FILE`: an embedded profile if NAME is one, else a profile file at that path. Errors name
/// `flag`, and list the embedded names when the argument is neither.
ResolvedWorld resolveWorld(const std::string& nameOrFile, const std::string& flag = "--world");

/// Puts `world` into an experiment document, above its own "world" overrides: "worldProfile" becomes its
/// label, and "world" is removed (an embedded profile) or becomes the file's every key (a file).
void applyWorld(nlohmann::json& experimentDocument, const ResolvedWorld& world);

/// `--set world.KEY=VALUE` on a world alone (replay, analyze): each assignment must start with "world." and
/// name a world key (not world.obstacleCount: the count is the task's); the value is read as JSON, as evolve's
/// --set reads it. Validated.
sim::WorldConfig applyWorldSettings(const sim::WorldConfig& world, const std::vector<std::string>& settings);

}  // namespace storage
