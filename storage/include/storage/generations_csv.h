// storage/generations_csv.h: generations.csv, one row per stage and generation: the writer and the reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "evolution/experiment.h"
#include "evolution/run.h"

namespace storage {

/// The versions of generations.csv: 1, the 16 columns of every job before the census; 2 (what a new job writes),
/// absent_equivalent, new_layer_drive_share, touch_nothing added before seconds (still the last column). A run's
/// file keeps the version it started with, so an older job resumes with the columns it has.
inline constexpr int kGenerationsCsvVersion = 2;

/// The header line of generations.csv of `version` (1 or 2; no newline). mean_connections is one column,
/// ";"-joined per connection layer (empty when the stage has none), so every stage has the same columns.
std::string generationsCsvHeader(int version = kGenerationsCsvVersion);

/// One row (no newline): run, stage, stage_name, generation, best, mean, median, worst, best_mean_distance,
/// best_right_touches, best_wrong_touches, best_collisions, non_finite, mean_connections, evaluations, [version 2:
/// absent_equivalent, new_layer_drive_share, touch_nothing, each empty when not measured (-1 / NaN in
/// GenerationStats),] seconds. The stage name is quoted by the CSV rules if it holds a comma, quote or line break.
std::string generationsCsvRow(const evolution::ExperimentConfig& experiment, const evolution::GenerationStats& stats,
                              int version = kGenerationsCsvVersion);

/// A whole file: header, then one row per entry, each line ending in "\n" (what the appends of a run add up to).
std::string generationsCsv(const evolution::ExperimentConfig& experiment,
                           const std::vector<evolution::GenerationStats>& history,
                           int version = kGenerationsCsvVersion);

/// The version whose header `line` is (no newline), or 0 if it is none.
int generationsCsvHeaderVersion(const std::string& line);

/// The length in bytes of the header line and the first `rows` rows of generations.csv `text` (each line
/// ending in "\n"; a line break inside a quoted stage name does not end a row), so the file can be cut back
/// to them: what a resumed run continues after, or what a forked run takes over. Throws common::Error naming
/// `source` if the first line is not the header of a version this build writes (rows could not be appended to
/// it) or the text holds fewer than `rows` complete rows. `version`, if given, receives the header's version.
std::size_t generationsCsvPrefix(const std::string& text, std::int64_t rows, const std::string& source,
                                 int* version = nullptr);
/// The same for the file at `path`, read in pieces only as far as the rows go (no size limit, constant memory);
/// errors name `path` ("cannot read PATH: reason" if it cannot be read).
std::size_t generationsCsvFilePrefix(const std::string& path, std::int64_t rows, int* version = nullptr);

/// The version a job's runs that start afresh write: 1 if any DIR/run-<r>/generations.csv (r < runs) starts with
/// version 1's header (a job begun before version 2, resumed), else kGenerationsCsvVersion. Unreadable or
/// unrecognised files are left to the run that owns them.
int generationsCsvJobVersion(const std::string& dir, int runs);

/// One row of generations.csv, the columns the analysis and the figures use.
struct GenerationRow {
    int run = 0;
    int stage = 0;
    std::string stageName;  ///< empty if the file has no stage_name column
    int generation = 0;
    double best = 0.0;
    double mean = 0.0;
    double worst = 0.0;
    std::vector<double> meanConnections;  ///< per connection layer (empty outside E6b)
    /// Version 2's census; -1 / NaN when the file has no such column or the cell is empty (not measured).
    int absentEquivalent = -1;
    double newLayerDriveShare = std::numeric_limits<double>::quiet_NaN();
    int touchNothing = -1;
};

/// Parses generations.csv text of either version (run, stage, generation, best, mean, worst and
/// mean_connections required; the census columns read if present; others ignored), rows in file order. Run, stage and generation are integers in
/// the bounds a job writes (0..99999, 0..999, 0..999999). Throws common::Error naming `source`, the line and
/// the column.
std::vector<GenerationRow> parseGenerationsCsv(const std::string& text, const std::string& source);

}  // namespace storage
