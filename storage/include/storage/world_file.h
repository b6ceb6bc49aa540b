// storage/world_file.h: a world configuration as JSON: the experiment's "world" section, or a file of its
// own. Read by one strict reader: unknown keys are errors, missing keys take sim::WorldConfig's defaults.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "sim/world_config.h"

namespace storage {

/// Every field of the world, defaults included (the experiment's "world" section), but obstacleCount: the
/// obstacle count is each stage's task.obstacles, which evolution::runTrial puts into the world it builds.
nlohmann::json toJson(const sim::WorldConfig& world);
/// Strict parse of a world object (the rules of the experiment's "world" section): missing keys take the
/// defaults; unknown keys and bad values throw common::Error "SOURCE: irRange: expected a number, got ...", and
/// so does "obstacleCount" ("SOURCE: obstacleCount: not a world key: the obstacle count is each stage's
/// task.obstacles"). Validates (sim::WorldConfig::validate), errors naming SOURCE.
sim::WorldConfig worldFromJson(const nlohmann::json& json, const std::string& source);
/// The same over `base` (a world profile's values): keys left out keep base's values. Validates.
sim::WorldConfig worldFromJson(const nlohmann::json& json, const std::string& source, const sim::WorldConfig& base);
/// A world file's text; a syntax error names SOURCE.
sim::WorldConfig parseWorld(const std::string& text, const std::string& source);
/// Reads the file at `path`; errors name it.
sim::WorldConfig loadWorld(const std::string& path);

}  // namespace storage
