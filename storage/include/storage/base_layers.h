// storage/base_layers.h: starting a run from ready-evolved layers (evolve --base-layers FILE...).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evolution/experiment.h"
#include "evolution/run.h"
#include "storage/controller_file.h"

namespace storage {

/// A ready-evolved layer and the file it came from (named in errors and recorded in the manifest).
struct BaseLayer {
    std::string source;  ///< the file it was loaded from
    LayerFile layer;
};

/// Loads each file with loadLayer; errors name the file.
std::vector<BaseLayer> loadBaseLayers(const std::vector<std::string>& paths);

/// Checks that every base layer fits the first stage's controller: a layer of the same name exists and
/// has the same shape and the same input wiring (its `inputs`, slot by slot; the conditional input counts as
/// one whether the environment or a higher layer feeds it, SPEC A5). Throws common::Error "--base-layers FILE: layer 'x': ..." naming what was expected.
/// Two files for one layer are an error too.
void checkBaseLayers(const evolution::ExperimentConfig& experiment, const std::vector<BaseLayer>& layers);

/// The recorded configuration: `experiment` with every base layer added to the first stage's `frozen`
/// list (idempotent). Checks the layers first. This is what the manifest and --dry-run show.
evolution::ExperimentConfig withBaseLayers(const evolution::ExperimentConfig& experiment,
                                           const std::vector<BaseLayer>& layers);

/// A fresh run whose first population is initialPopulation's, with each base layer replacing the layer of
/// its name in every genome; the run loop is then given `recorded` itself. Without base layers: startRun.
evolution::RunState startRunWithBaseLayers(const evolution::ExperimentConfig& recorded, int run,
                                           const std::vector<BaseLayer>& layers);

/// [{"source": FILE, "layer": toJson(LayerFile)}, ...] for the manifest (which reads it back: manifest.h).
nlohmann::json toJson(const std::vector<BaseLayer>& layers);

}  // namespace storage
