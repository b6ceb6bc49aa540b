// storage/src/csv_reporter.cpp: the generations.csv reporter.
#include "storage/csv_reporter.h"

#include <utility>

#include "storage/atomic_file.h"
#include "storage/generations_csv.h"

namespace storage {

using namespace evolution;

CsvReporter::CsvReporter(const ExperimentConfig& experiment, std::string path)
    : m_experiment(experiment), m_path(std::move(path))
{
}

void CsvReporter::onGenerationEnd(const RunState& state, const GenerationStats& stats)
{
    (void)stats;
    write(state);
}

void CsvReporter::write(const RunState& state) const
{
    writeFileAtomic(m_path, generationsCsv(m_experiment, state.history));
}

} // namespace storage
