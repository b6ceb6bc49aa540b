// evolution/src/checkpoint_reporter.cpp: the per-generation checkpoint writer.
#include "evolution/checkpoint_reporter.h"

#include <utility>

#include "evolution/json_io.h"

namespace evolution {

CheckpointReporter::CheckpointReporter(const ExperimentConfig& experiment, std::string path)
    : m_experiment(experiment), m_path(std::move(path))
{
}

void CheckpointReporter::onGenerationEnd(const RunState& state, const GenerationStats& stats)
{
    (void)stats;
    saveCheckpoint(m_path, state, m_experiment);
}

} // namespace evolution
