// storage/summary_file.h: summary.json and summary.csv, a job's figures per stage and metric across runs.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evolution/experiment.h"
#include "evolution/run.h"

namespace storage {

/// One figure of a stage, per run ("best_fitness", "final_mean", "best_mean_distance", ...,
/// "retest.<name>.mean", ...).
struct SummaryMetric {
    std::string name;
    std::vector<double> perRun;  ///< one per run, in run order
};

/// Every metric of every stage: stages[k] lists stage k's metrics.
std::vector<std::vector<SummaryMetric>> summaryMetrics(const evolution::ExperimentConfig& experiment,
                                                       const std::vector<evolution::RunState>& states);

/// summary.json: per stage, per metric, the per-run values and their summarizeFinite (n, mean, median, min, max, q1, q3, iqr); plus each run's seed and stages.
nlohmann::json summaryJson(const evolution::ExperimentConfig& experiment, const std::vector<evolution::RunState>& states);
/// summary.csv: one row per stage and metric: stage, stage_name, metric, n, mean, median, min, max, q1, q3,
/// iqr, run_000, run_001, ... (names quoted by the CSV rules if they need it).
std::string summaryCsv(const evolution::ExperimentConfig& experiment, const std::vector<evolution::RunState>& states);
/// Writes DIR/summary.json and DIR/summary.csv atomically.
void writeSummary(const std::string& dir, const evolution::ExperimentConfig& experiment, const std::vector<evolution::RunState>& states);
/// A few human lines: per stage, the final best and mean fitness across runs.
std::string summaryText(const evolution::ExperimentConfig& experiment, const std::vector<evolution::RunState>& states);

} // namespace storage
