// storage/summary_file.h: summary.json and summary.csv, a job's figures per stage and metric across runs.
#pragma once

#include <cstdint>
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
nlohmann::json summaryJson(const evolution::ExperimentConfig& experiment,
                           const std::vector<evolution::RunState>& states);
/// summary.csv: one row per stage and metric: stage, stage_name, metric, n, mean, median, min, max, q1, q3,
/// iqr, run_000, run_001, ... (names quoted by the CSV rules if they need it).
std::string summaryCsv(const evolution::ExperimentConfig& experiment, const std::vector<evolution::RunState>& states);
/// Writes DIR/summary.json and DIR/summary.csv atomically.
void writeSummary(const std::string& dir, const evolution::ExperimentConfig& experiment,
                  const std::vector<evolution::RunState>& states);
/// One run's line of summary.json's "perRun": its seed, whether it finished, and the stages it finished (no genome
/// and no trial seeds: summary.json holds neither).
struct SummaryRun {
    int run = 0;
    std::uint64_t seed = 0;
    bool finished = false;
    std::vector<evolution::StageResult> stages;
};

/// summary.json as read back: what summaryJson wrote (the spreads are recomputed from the per-run values when
/// needed, so only those are kept).
struct SummaryFile {
    std::string experiment;                           ///< the experiment's name
    std::string id;                                   ///< the experiment's id
    int runs = 0;                                     ///< runs the job has, each metric's and perRun's length
    std::vector<std::string> stageNames;              ///< per stage
    std::vector<std::vector<SummaryMetric>> metrics;  ///< per stage, per metric (in the file's order), per run
    std::vector<SummaryRun> perRun;
};

/// Reads summary.json's document strictly (every key known, each metric and perRun one entry per run); errors
/// name SOURCE and the key path ("DIR/summary.json: stages[0].metrics.best_fitness.runs: expected 10 entries (the
/// job's runs), got 9").
SummaryFile summaryFromJson(const nlohmann::json& document, const std::string& source);
/// Reads DIR/summary.json (a missing, damaged or foreign file fails naming it, in this project's words).
SummaryFile loadSummary(const std::string& dir);

/// A few human lines: per stage, the final best and mean fitness across runs.
std::string summaryText(const evolution::ExperimentConfig& experiment, const std::vector<evolution::RunState>& states);

}  // namespace storage
