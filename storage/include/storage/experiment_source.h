// storage/experiment_source.h: an experiment named on a command line (a preset or a file, plus --set edits),
// resolved into a validated ExperimentConfig; what `analyze task` reads (evolve resolves its own flags too).
#pragma once

#include <string>
#include <vector>

#include "evolution/experiment.h"

namespace storage {

/// Where an experiment comes from: exactly one of `preset` and `file`, then the world file if given (it replaces
/// the experiment's "world" section), then `settings` applied in order.
struct ExperimentSource {
    std::string preset;                 ///< --experiment NAME (a compiled-in preset)
    std::string file;                   ///< --config FILE
    std::string world;                  ///< --world NAME|FILE (storage/world_profile.h's resolveWorld), or empty
    std::vector<std::string> settings;  ///< --set KEY.PATH=VALUE, in order (storage::applySetting)
};

/// Reads the preset or file (which must be valid as given), applies the settings, parses strictly and validates.
/// Errors name the flag ("--experiment: ...", "--config FILE: ..."), the key path or the setting.
evolution::ExperimentConfig resolveExperiment(const ExperimentSource& source);

}  // namespace storage
