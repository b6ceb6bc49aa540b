// storage/controller_file.h: controller files (best.json, stage-<k>-best.json) and layer files
// (layer-<name>.json), self-describing and parsed strictly; also layouts and genomes as JSON.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "controller/layered_controller.h"
#include "controller/plasticity.h"
#include "evolution/task.h"

namespace storage {

/// Current format version written (controller and layer files); readers accept this only.
inline constexpr int kControllerFormatVersion = 1;

/// A saved controller: self-describing (SPEC section "Controller files" of the evolve issue).
struct ControllerFile {
    controller::ControllerLayout layout;
    std::string layoutName;  ///< paper layout name it was built from, if any
    controller::ControllerGenome genome;
    std::vector<std::string> frozen;  ///< layers frozen in the stage that produced it
    controller::PlasticityConfig plasticity;
    nlohmann::json experiment;                   ///< the experiment config it was evolved under (may be null)
    int stage = 0;                               ///< stage index that produced it
    evolution::TaskConfig task;                  ///< the task it was scored on
    double fitness = 0.0;                        ///< the fitness it scored
    std::vector<std::uint64_t> trialSeeds;       ///< the trial seeds it scored it on
    std::vector<evolution::TrialResult> trials;  ///< per-trial results on those seeds
};

/// The controller file's document (format, version, layout, genome, ...).
nlohmann::json toJson(const ControllerFile& file);
/// Strict parse; the genome must fit the layout and build. Errors name SOURCE and the key path.
ControllerFile controllerFromJson(const nlohmann::json& json, const std::string& source);
/// A controller file's text (what loadController reads); errors name SOURCE.
ControllerFile parseController(const std::string& text, const std::string& source);
/// Reads the file at `path`; errors name it.
ControllerFile loadController(const std::string& path);
/// Writes dumpReadable(toJson(file)) atomically.
void saveController(const std::string& path, const ControllerFile& file);

/// A single layer, saved and loaded alone (the "repository of ready-evolved layers").
struct LayerFile {
    controller::LayerSpec spec;  ///< name, shape and input wiring
    controller::LayerGenome genome;
    nlohmann::json provenance;  ///< where it came from (experiment, run, stage, fitness); may be null
};

/// The layer file's document (format, version, name, shape, inputs, synapses, provenance).
nlohmann::json toJson(const LayerFile& file);
/// Strict parse; errors name SOURCE and the key path.
LayerFile layerFromJson(const nlohmann::json& json, const std::string& source);
/// A layer file's text (what loadLayer reads); errors name SOURCE.
LayerFile parseLayer(const std::string& text, const std::string& source);
/// Reads the file at `path`; errors name it.
LayerFile loadLayer(const std::string& path);
/// Writes dumpReadable(toJson(file)) atomically.
void saveLayer(const std::string& path, const LayerFile& file);

/// A layout as a controller file's "layout" holds it.
nlohmann::json toJson(const controller::ControllerLayout& layout);
/// Strict parse of a layout that validates; errors name `path`.
controller::ControllerLayout layoutFromJson(const nlohmann::json& json, const std::string& path);
/// A genome as a controller file's "genome" holds it.
nlohmann::json toJson(const controller::ControllerGenome& genome);
/// Strict parse of a genome whose layers validate; errors name `path`.
controller::ControllerGenome genomeFromJson(const nlohmann::json& json, const std::string& path);

}  // namespace storage
