// storage/batch_settings.h: an evaluation batch's settings as JSON (what cluster::MpiEvaluator ships to
// other processes), doubles round-tripping bit-exactly.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "controller/layered_controller.h"
#include "controller/plasticity.h"
#include "evolution/evaluator.h"
#include "evolution/ga_config.h"

namespace storage {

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

}  // namespace storage
