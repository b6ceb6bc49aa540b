// storage/experiment_file.h: experiment files (assets/experiments/*.json, --set overrides), written with
// every default and parsed strictly: unknown keys are errors (to catch typos); a bad value names the file,
// the key path and what was expected.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "evolution/experiment.h"

namespace storage {

/// Every value of the experiment, defaults included (what manifest.json and --dry-run show).
nlohmann::json toJson(const evolution::ExperimentConfig& experiment);
/// A stage's "layout": "FILE" is relative to the experiment file's folder: rewrites every relative one of `document`
/// (read from `experimentFile`) to that folder, so the document can be edited (--set) and parsed under another label.
void resolveLayoutFiles(nlohmann::json& document, const std::string& experimentFile);
/// Strict parse of a user's experiment: missing keys take the defaults, unknown keys and bad values throw
/// common::Error "SOURCE: stages[1].task.kind: expected \"phototaxis\" or \"learning\", got \"foo\"", and so
/// does a retired key ("SOURCE: world.obstacleCount: not a world key: the obstacle count is each stage's
/// task.obstacles"). Validates.
evolution::ExperimentConfig experimentFromJson(const nlohmann::json& json, const std::string& source);
/// The same for an experiment this tool recorded (a manifest's, a controller file's, an MPI job's announcement): a retired key
/// that files written before held (world.obstacleCount, whose value runs always replaced) is skipped.
evolution::ExperimentConfig recordedExperimentFromJson(const nlohmann::json& json, const std::string& source);
/// Parses text (a file's content) as JSON first; a syntax error names SOURCE, line and column. When SOURCE is the
/// file's path, its stages' "layout" files are relative to its folder (resolveLayoutFiles).
evolution::ExperimentConfig parseExperiment(const std::string& text, const std::string& source);
/// Applies "key.path=value" (e.g. "ga.mutationRate=0.02", "stages.1.generations=50",
/// "world.collisionMode=slide") to a JSON document before it is parsed. The value is read as JSON if it
/// parses (numbers, true/false, quoted strings, arrays), else as a string. The path must exist in the
/// fully-defaulted document (toJson of the defaults), so a typo is an error naming the path; world.obstacleCount
/// is refused, saying that the count is each stage's task.obstacles.
void applySetting(nlohmann::json& document, const std::string& assignment);

}  // namespace storage
