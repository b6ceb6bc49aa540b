// storage/src/checkpoint_reporter.cpp: the per-generation checkpoint writer.
#include "storage/checkpoint_reporter.h"

#include <utility>

#include "storage/checkpoint_file.h"

namespace storage {

using namespace evolution;

CheckpointReporter::CheckpointReporter(const ExperimentConfig& experiment, std::string path)
    : m_experiment(experiment), m_path(std::move(path))
{}

void CheckpointReporter::onGenerationEnd(const RunState& state, const GenerationStats& stats)
{
    (void)stats;
    saveCheckpoint(m_path, state, m_experiment);
}

}  // namespace storage
