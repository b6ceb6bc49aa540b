// storage/src/csv_reporter.cpp: the generations.csv reporter: one appended row a generation.
#include "storage/csv_reporter.h"

#include <cassert>
#include <utility>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/generations_csv.h"

namespace storage {

using namespace evolution;

CsvReporter::CsvReporter(const ExperimentConfig& experiment, std::string path, int freshVersion)
    : m_experiment(experiment), m_path(std::move(path)), m_freshVersion(freshVersion)
{}

void CsvReporter::open(const RunState& state)
{
    if (state.completedGenerations == 0) {
        const std::string header = generationsCsvHeader(m_freshVersion) + "\n";
        writeFileAtomic(m_path, header);
        m_file = AppendFile(m_path, header.size());
        m_version = m_freshVersion;
        return;
    }
    // Read once per resume, as far as the rows go: the only time the file's length in rows is needed.
    std::size_t keep = 0;
    try {
        keep = generationsCsvFilePrefix(m_path, state.completedGenerations, &m_version);
    } catch (const common::Error& e) {
        if (std::string(e.what()).rfind("cannot read ", 0) == 0) throw;
        throw common::Error(std::string(e.what()) +
                            " (the generations its run's checkpoint records); the run cannot be continued");
    }
    m_file = AppendFile(m_path, keep);
}

void CsvReporter::onGenerationStart(const RunState& state)
{
    if (!m_file.isOpen()) open(state);
}

void CsvReporter::onGenerationEnd(const RunState& state, const GenerationStats& stats)
{
    (void)state;
    assert(m_file.isOpen() && "onGenerationStart opens the file");
    m_file.append(generationsCsvRow(m_experiment, stats, m_version) + "\n");
}

}  // namespace storage
