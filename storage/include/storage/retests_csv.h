// storage/retests_csv.h: run-<r>/retests-by-generation.csv, the re-tests of ExperimentConfig::retestAt, and its reporter.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "evolution/experiment.h"
#include "evolution/run.h"
#include "storage/append_file.h"

namespace storage {

/// DIR/run-<r>/retests-by-generation.csv (written only when the experiment's retestAt is not empty).
std::string retestsByGenerationPath(const std::string& runDir);

/// The header line (no newline): stage, stageName, generation, retest, trials, mean, min, worstOf5Mean,
/// meanDistance, meanRightTouches, meanWrongTouches.
std::string retestsCsvHeader();

/// The rows (each ending in "\n") of one generation's re-tests, `stats.retests` in order: the stage's index and
/// name, the generation (0-based), the re-test's name, its trial count, mean, lowest trial, mean over groups of 5
/// of the group's worst, and the per-trial means of distance (cm), right and wrong touches.
std::string retestsCsvRows(const evolution::ExperimentConfig& experiment, const evolution::GenerationStats& stats);

/// How many rows the file of a run in `state` holds: one per re-test of each retestAt generation run so far.
std::int64_t retestsCsvRowCount(const evolution::ExperimentConfig& experiment, const evolution::RunState& state);

/// The length in bytes of the header and the first `rows` rows of `text` (quoted names may hold line breaks).
/// Throws common::Error naming `source` if the first line is not retestsCsvHeader() or there are fewer rows.
std::size_t retestsCsvPrefix(const std::string& text, std::int64_t rows, const std::string& source);

/// Appends each generation's re-test rows (flushed and fsynced), before the checkpoint is written, like CsvReporter;
/// at a run's first generation in this process the file is written afresh (header only) or cut back to the rows its
/// state records. Does nothing for an experiment with an empty retestAt.
class RetestsCsvReporter : public evolution::Reporter {
public:
    /// `experiment` must outlive the reporter.
    RetestsCsvReporter(const evolution::ExperimentConfig& experiment, std::string path);
    /// Readies the file to continue `state`; throws common::Error naming the file if it is missing, has another
    /// header or holds fewer rows than `state` has run.
    void open(const evolution::RunState& state);
    void onGenerationStart(const evolution::RunState& state) override;
    void onGenerationEnd(const evolution::RunState& state, const evolution::GenerationStats& stats) override;

private:
    const evolution::ExperimentConfig& m_experiment;
    std::string m_path;
    AppendFile m_file;
};

}  // namespace storage
