// storage/src/experiment_source.cpp: a preset or experiment file plus --set edits, resolved and validated.
#include "storage/experiment_source.h"

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/experiment_file.h"
#include "storage/presets.h"
#include "storage/user_file.h"
#include "storage/world_file.h"
#include "storage/world_profile.h"

namespace storage {

evolution::ExperimentConfig resolveExperiment(const ExperimentSource& source)
{
    if (source.preset.empty() == source.file.empty())
        throw common::Error("expected exactly one of --experiment NAME or --config FILE");
    const bool preset = !source.preset.empty();
    const std::string label = preset ? "--experiment " + source.preset : source.file;
    std::string text;
    try {
        text = preset ? presetJson(source.preset) : readUserFile(source.file, FileKind::Experiment);
    } catch (const common::Error& e) {
        throw common::Error((preset ? "--experiment: " : "--config: ") + std::string(e.what()));
    }
    parseExperiment(text, label);  // the file as given must be valid; errors name its line and key
    nlohmann::json document = nlohmann::json::parse(text);
    if (!preset) resolveLayoutFiles(document, source.file);
    // --world NAME|FILE as in evolve: the profile (or file) replaces the experiment's world and its overrides.
    if (!source.world.empty()) applyWorld(document, resolveWorld(source.world, "--world"));
    for (const std::string& setting : source.settings) applySetting(document, setting);
    evolution::ExperimentConfig experiment =
        experimentFromJson(document, source.settings.empty() ? label : label + " with the command line's settings");
    experiment.validate();
    return experiment;
}

}  // namespace storage
