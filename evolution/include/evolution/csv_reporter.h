// evolution/csv_reporter.h: generations.csv, one row per stage and generation, as a Reporter plug-in.
#pragma once

#include <string>
#include <vector>

#include "evolution/experiment.h"
#include "evolution/run.h"

namespace evolution {

/// The header line of generations.csv (no newline). mean_connections is one column, ";"-joined per
/// connection layer (empty when the stage has none), so every stage has the same columns.
std::string generationsCsvHeader();

/// One row (no newline): run, stage, stage_name, generation, best, mean, median, worst, best_mean_distance,
/// best_right_touches, best_wrong_touches, best_collisions, non_finite, mean_connections, evaluations, seconds.
std::string generationsCsvRow(const ExperimentConfig& experiment, const GenerationStats& stats);

/// The whole file for a run's history: header, then one row per entry, each line ending in "\n".
std::string generationsCsv(const ExperimentConfig& experiment, const std::vector<GenerationStats>& history);

/// A number as the project's CSV and summaries write it: "%.12g", "nan" / "inf" / "-inf" if not finite.
std::string formatNumber(double value);

/// Rewrites `path` (atomically) from RunState::history at the end of every generation, so the file always
/// matches the checkpoint written at the same moment, also after a resume.
class CsvReporter : public Reporter {
public:
    /// `experiment` must outlive the reporter (it names the stages).
    CsvReporter(const ExperimentConfig& experiment, std::string path);
    void onGenerationEnd(const RunState& state, const GenerationStats& stats) override;
    /// Writes the file from `state.history` now (e.g. before continuing a resumed run).
    void write(const RunState& state) const;

private:
    const ExperimentConfig& m_experiment;
    std::string m_path;
};

} // namespace evolution
