// storage/checkpoint_file.h: run-*/checkpoint.json: a run's resumable state, checksummed and tied to the
// experiment configuration it was written for.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "evolution/experiment.h"
#include "evolution/run.h"

namespace storage {

/// Current checkpoint format version written. Version 2 holds what the loop needs and a count of the rows of
/// generations.csv ("completedGenerations"), so its size does not grow with the generations run; version 1
/// also held every generation's statistics ("history").
inline constexpr int kCheckpointFormatVersion = 2;
/// The oldest version read: version 1 checkpoints resume (their history is checked and counted, not kept).
inline constexpr int kOldestCheckpointFormatVersion = 1;

/// The run state plus a checksum (FNV-1a 64 of the canonical dump of "state") and the experiment's
/// canonical dump hash, so a checkpoint of another config is refused.
nlohmann::json checkpointToJson(const evolution::RunState& state, const evolution::ExperimentConfig& experiment);
/// Throws common::Error naming the file if the JSON is truncated or corrupted, the checksum does not match,
/// the format version is unknown, or the checkpoint belongs to another experiment config.
/// The state must also be one the run loop can continue: population empty or of ga.population genomes
/// fitting the stage, one finished result per earlier stage, a current result of the current stage.
evolution::RunState checkpointFromJson(const nlohmann::json& json, const evolution::ExperimentConfig& experiment,
                                       const std::string& source);
/// A checkpoint file's text (what loadCheckpoint reads); errors name SOURCE.
evolution::RunState parseCheckpoint(const std::string& text, const evolution::ExperimentConfig& experiment,
                                    const std::string& source);
/// Writes checkpointToJson's compact dump atomically.
void saveCheckpoint(const std::string& path, const evolution::RunState& state,
                    const evolution::ExperimentConfig& experiment);
/// Reads the file at `path`; errors name it.
evolution::RunState loadCheckpoint(const std::string& path, const evolution::ExperimentConfig& experiment);

}  // namespace storage
