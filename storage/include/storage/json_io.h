// storage/json_io.h: every file format of the project, parsed strictly in one place (nlohmann::json).
// Unknown keys are errors (to catch typos); a bad value names the file, the key path and what was expected.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "controller/layered_controller.h"
#include "evolution/evaluator.h"
#include "evolution/experiment.h"
#include "evolution/run.h"

namespace storage {

/// Current format versions written; readers accept these only.
inline constexpr int kControllerFormatVersion = 1;
inline constexpr int kCheckpointFormatVersion = 1;

// ---- experiments -------------------------------------------------------------------------------

/// Every value of the experiment, defaults included (what manifest.json and --dry-run show).
nlohmann::json toJson(const evolution::ExperimentConfig& experiment);
/// Strict parse: missing keys take the defaults, unknown keys and bad values throw common::Error
/// "SOURCE: stages[1].task.kind: expected \"phototaxis\" or \"learning\", got \"foo\"". Validates.
evolution::ExperimentConfig experimentFromJson(const nlohmann::json& json, const std::string& source);
/// Parses text (a file's content) as JSON first; a syntax error names SOURCE, line and column.
evolution::ExperimentConfig parseExperiment(const std::string& text, const std::string& source);
/// Applies "key.path=value" (e.g. "ga.mutationRate=0.02", "stages.1.generations=50",
/// "world.collisionMode=slide") to a JSON document before it is parsed. The value is read as JSON if it
/// parses (numbers, true/false, quoted strings, arrays), else as a string. The path must exist in the
/// fully-defaulted document (toJson of the defaults), so a typo is an error naming the path.
void applySetting(nlohmann::json& document, const std::string& assignment);

// ---- controllers and layers --------------------------------------------------------------------

/// A saved controller: self-describing (SPEC section "Controller files" of the evolve issue).
struct ControllerFile {
    controller::ControllerLayout layout;
    std::string layoutName;                 ///< paper layout name it was built from, if any
    controller::ControllerGenome genome;
    std::vector<std::string> frozen;        ///< layers frozen in the stage that produced it
    controller::PlasticityConfig plasticity;
    nlohmann::json experiment;              ///< the experiment config it was evolved under (may be null)
    int stage = 0;                          ///< stage index that produced it
    evolution::TaskConfig task;                        ///< the task it was scored on
    double fitness = 0.0;                   ///< the fitness it scored
    std::vector<std::uint64_t> trialSeeds;  ///< the trial seeds it scored it on
    std::vector<evolution::TrialResult> trials;        ///< per-trial results on those seeds
};

nlohmann::json toJson(const ControllerFile& file);
ControllerFile controllerFromJson(const nlohmann::json& json, const std::string& source);
/// A controller file's text (what loadController reads); errors name SOURCE.
ControllerFile parseController(const std::string& text, const std::string& source);
ControllerFile loadController(const std::string& path);
void saveController(const std::string& path, const ControllerFile& file);

/// A single layer, saved and loaded alone (the "repository of ready-evolved layers").
struct LayerFile {
    controller::LayerSpec spec;     ///< name, shape and input wiring
    controller::LayerGenome genome;
    nlohmann::json provenance;      ///< where it came from (experiment, run, stage, fitness); may be null
};

nlohmann::json toJson(const LayerFile& file);
LayerFile layerFromJson(const nlohmann::json& json, const std::string& source);
/// A layer file's text (what loadLayer reads); errors name SOURCE.
LayerFile parseLayer(const std::string& text, const std::string& source);
LayerFile loadLayer(const std::string& path);
void saveLayer(const std::string& path, const LayerFile& file);

nlohmann::json toJson(const controller::ControllerLayout& layout);
controller::ControllerLayout layoutFromJson(const nlohmann::json& json, const std::string& path);
nlohmann::json toJson(const controller::ControllerGenome& genome);
controller::ControllerGenome genomeFromJson(const nlohmann::json& json, const std::string& path);

// ---- evaluation batches (what cluster::MpiEvaluator ships to other processes) --------------------

/// An EvaluationBatch without its genomes and trial seeds: what a process needs to score genomes the way
/// the batch does. Owns its layout (the batch only points to one).
struct BatchSettings {
    controller::ControllerLayout layout;
    controller::PlasticityConfig plasticity;
    evolution::TrialContext context;
    evolution::Aggregation aggregation = evolution::Aggregation::Min;
    std::vector<bool> lesioned;  ///< per layer, usually empty
};

/// Layout, plasticity, world, task, aggregation and lesions of `batch`; doubles round-trip bit-exactly.
nlohmann::json batchSettingsToJson(const evolution::EvaluationBatch& batch);
/// Strict parse of batchSettingsToJson's output; errors name `source` and the key path.
BatchSettings batchSettingsFromJson(const nlohmann::json& json, const std::string& source);

// ---- checkpoints -------------------------------------------------------------------------------

/// The run state plus a checksum (FNV-1a 64 of the canonical dump of "state") and the experiment's
/// canonical dump hash, so a checkpoint of another config is refused.
nlohmann::json checkpointToJson(const evolution::RunState& state, const evolution::ExperimentConfig& experiment);
/// Throws common::Error naming the file if the JSON is truncated or corrupted, the checksum does not match,
/// the format version is unknown, or the checkpoint belongs to another experiment config.
/// The state must also be one the run loop can continue: population empty or of ga.population genomes
/// fitting the stage, one finished result per earlier stage, a current result of the current stage.
evolution::RunState checkpointFromJson(const nlohmann::json& json, const evolution::ExperimentConfig& experiment, const std::string& source);
/// A checkpoint file's text (what loadCheckpoint reads); errors name SOURCE.
evolution::RunState parseCheckpoint(const std::string& text, const evolution::ExperimentConfig& experiment, const std::string& source);
void saveCheckpoint(const std::string& path, const evolution::RunState& state, const evolution::ExperimentConfig& experiment);
evolution::RunState loadCheckpoint(const std::string& path, const evolution::ExperimentConfig& experiment);

/// Deepest nesting of lists and objects any file of the project may have (the deepest real one, a
/// controller file's embedded experiment, has 7): deeper text is refused before it is parsed, since the
/// JSON library's copy, comparison and dump recurse once per level.
inline constexpr int kMaxJsonDepth = 64;

/// Parses JSON text strictly (one document, nesting at most kMaxJsonDepth); a syntax error names SOURCE,
/// the byte and line, as a truncated or corrupted file would show.
nlohmann::json parseJsonText(const std::string& text, const std::string& source);

/// FNV-1a 64-bit hash, the project's checksum.
std::uint64_t fnv1a64(const std::string& bytes);

/// Indented JSON text with every container of scalars (a synapse, a shape, a list of numbers) on one line,
/// ending in a newline: what saveController / saveLayer write, and readable for manifests. Numbers are
/// printed exactly as dump() prints them, so they read back bit-identically.
std::string dumpReadable(const nlohmann::json& document);

} // namespace storage
