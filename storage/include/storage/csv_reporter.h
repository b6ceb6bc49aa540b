// storage/csv_reporter.h: generations.csv (generations_csv.h's writer) as a Reporter plug-in.
#pragma once

#include <string>

#include "evolution/experiment.h"
#include "evolution/run.h"
#include "storage/append_file.h"
#include "storage/generations_csv.h"

namespace storage {

/// Appends one row to `path` at the end of every generation (flushed and fsynced, storage::AppendFile), so a
/// generation writes the same few bytes at any age of the run. The file runs ahead of the checkpoint by at
/// most the row of the generation in progress: the checkpoint is written after it, and `open` cuts the file
/// back to the rows the checkpoint records.
class CsvReporter : public evolution::Reporter {
public:
    /// `experiment` must outlive the reporter (it names the stages). A file started afresh gets `freshVersion`'s
    /// header (generations_csv.h); a resumed one continues in the version its header has.
    CsvReporter(const evolution::ExperimentConfig& experiment, std::string path,
                int freshVersion = kGenerationsCsvVersion);
    /// Readies the file to continue `state` (fresh or resumed), before its next generation: a run with no
    /// generation done gets a file holding just the header (written atomically); otherwise the file is cut
    /// back to its header and its first `state.completedGenerations` rows, dropping the rows (or the part of
    /// one) written after the checkpoint, which the run will write again. Throws common::Error naming the file
    /// if it is missing, has no header of a known version or holds fewer rows.
    void open(const evolution::RunState& state);
    /// The version of the file being written (0 before `open`).
    int version() const { return m_version; }
    /// Calls `open` at the run's first generation in this process (so a run that does not continue here is left alone).
    void onGenerationStart(const evolution::RunState& state) override;
    /// Appends the row of `stats`.
    void onGenerationEnd(const evolution::RunState& state, const evolution::GenerationStats& stats) override;
    /// Version 2 has the census columns.
    bool wantsLayerCensus() const override { return m_version >= 2; }

private:
    const evolution::ExperimentConfig& m_experiment;
    std::string m_path;
    int m_freshVersion;
    int m_version = 0;
    AppendFile m_file;
};

}  // namespace storage
