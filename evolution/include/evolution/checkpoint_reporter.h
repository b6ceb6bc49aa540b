// evolution/checkpoint_reporter.h: checkpoint.json at the end of every generation, as a Reporter plug-in.
#pragma once

#include <string>

#include "evolution/experiment.h"
#include "evolution/run.h"

namespace evolution {

/// Saves the run state with saveCheckpoint (atomically) after every generation, once breeding has made it
/// consistent, so a killed run resumes from its last finished generation.
class CheckpointReporter : public Reporter {
public:
    /// `experiment` is the recorded configuration (the manifest's); it must outlive the reporter.
    CheckpointReporter(const ExperimentConfig& experiment, std::string path);
    void onGenerationEnd(const RunState& state, const GenerationStats& stats) override;

private:
    const ExperimentConfig& m_experiment;
    std::string m_path;
};

} // namespace evolution
