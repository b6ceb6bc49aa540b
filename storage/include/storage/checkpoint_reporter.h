// storage/checkpoint_reporter.h: checkpoint.json at the end of every generation, as a Reporter plug-in.
#pragma once

#include <string>

#include "evolution/experiment.h"
#include "evolution/run.h"

namespace storage {

/// Saves the run state with saveCheckpoint (atomically) after every generation, once breeding has made it
/// consistent, so a killed run resumes from its last finished generation.
class CheckpointReporter : public evolution::Reporter {
public:
    /// `experiment` is the recorded configuration (the manifest's); it must outlive the reporter.
    CheckpointReporter(const evolution::ExperimentConfig& experiment, std::string path);
    void onGenerationEnd(const evolution::RunState& state, const evolution::GenerationStats& stats) override;

private:
    const evolution::ExperimentConfig& m_experiment;
    std::string m_path;
};

}  // namespace storage
