// storage/generations_csv.h: generations.csv, one row per stage and generation: the writer and the reader.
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
/// The stage name is quoted by the CSV rules if it holds a comma, quote or line break (csv.h's csvField).
std::string generationsCsvRow(const evolution::ExperimentConfig& experiment, const evolution::GenerationStats& stats);

/// The whole file for a run's history: header, then one row per entry, each line ending in "\n".
std::string generationsCsv(const evolution::ExperimentConfig& experiment, const std::vector<evolution::GenerationStats>& history);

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
};

/// Parses generations.csv text (generationsCsvHeader's columns; run, stage, generation, best, mean, worst and
/// mean_connections required, others ignored), rows in file order. Run, stage and generation are integers in
/// the bounds a job writes (0..99999, 0..999, 0..999999). Throws common::Error naming `source`, the line and
/// the column.
std::vector<GenerationRow> parseGenerationsCsv(const std::string& text, const std::string& source);

} // namespace storage
