// storage/csv_reporter.h: generations.csv (generations_csv.h's writer) as a Reporter plug-in.
#pragma once

#include <string>

#include "evolution/experiment.h"
#include "evolution/run.h"

namespace storage {

/// Rewrites `path` (atomically) from RunState::history at the end of every generation, so the file always
/// matches the checkpoint written at the same moment, also after a resume.
class CsvReporter : public evolution::Reporter {
public:
    /// `experiment` must outlive the reporter (it names the stages).
    CsvReporter(const evolution::ExperimentConfig& experiment, std::string path);
    void onGenerationEnd(const evolution::RunState& state, const evolution::GenerationStats& stats) override;
    /// Writes the file from `state.history` now (e.g. before continuing a resumed run).
    void write(const evolution::RunState& state) const;

private:
    const evolution::ExperimentConfig& m_experiment;
    std::string m_path;
};

} // namespace storage
