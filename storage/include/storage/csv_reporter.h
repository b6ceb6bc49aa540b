// storage/csv_reporter.h: generations.csv, one row per stage and generation, as a Reporter plug-in.
#pragma once

#include <string>
#include <vector>

#include "evolution/experiment.h"
#include "evolution/run.h"

namespace storage {

/// The header line of generations.csv (no newline). mean_connections is one column, ";"-joined per
/// connection layer (empty when the stage has none), so every stage has the same columns.
std::string generationsCsvHeader();

/// One row (no newline): run, stage, stage_name, generation, best, mean, median, worst, best_mean_distance,
/// best_right_touches, best_wrong_touches, best_collisions, non_finite, mean_connections, evaluations, seconds.
std::string generationsCsvRow(const evolution::ExperimentConfig& experiment, const evolution::GenerationStats& stats);

/// The whole file for a run's history: header, then one row per entry, each line ending in "\n".
std::string generationsCsv(const evolution::ExperimentConfig& experiment, const std::vector<evolution::GenerationStats>& history);

/// A number as the project's CSV and summaries write it: "%.12g", "nan" / "inf" / "-inf" if not finite.
std::string formatNumber(double value);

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
