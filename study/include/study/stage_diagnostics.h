// study/stage_diagnostics.h: why a layered stage did or did not take the room it had (issue "A world that poses
// the paper's problem", part 5): per run, how converged the stage's population ended, how often its new layer
// drives, and how far its behaviour is from the hand-built layer of the same shape.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/study_folder.h"

namespace study {

/// One run's stage.
struct StageRunDiagnostic {
    int run = 0;
    double best = 0.0;        ///< generations.csv, the stage's last generation: best fitness
    double mean = 0.0;        ///< its population mean
    double worst = 0.0;       ///< its worst
    double retestMean = 0.0;  ///< the run's stage best over the diagnostic's fresh trials
    double retestWorstOf5 = 0.0;
    /// Share of control steps on which a layer above the motor layer drove the wheels (the new layer's
    /// subsumption gate open); NaN for layouts without a subsumption.
    double drivenShare = 0.0;
    /// The same for the hand-built layer run alongside on the same inputs (what it would have done there).
    double referenceDrivenShare = 0.0;
    /// Mean over steps of (|left - left'| + |right - right'|) / 2, the wheel commands of the evolved controller and
    /// of the same controller with the hand-built layer in place of its new layer, fed the same inputs: 0 when
    /// they act alike, up to 2.
    double wheelDistance = 0.0;
};

/// One stage of a folder: the stages that evolve a new top layer over frozen lower ones (or a single layer).
struct StageDiagnostics {
    int stage = 0;
    std::string name;
    std::string layout;
    std::string newLayer;   ///< the layer the stage evolves
    std::string reference;  ///< the hand-built layer compared with it
    std::vector<StageRunDiagnostic> runs;
};

/// Diagnoses every such stage of `folder`, every run: `trials` fresh trials of the stage's own task from
/// deriveSeed({seed, stage, t}) (the same trials for every run). Runs are split over `threads` threads; the
/// result does not depend on how. Throws common::Error naming a missing stage-best file.
std::vector<StageDiagnostics> diagnoseStages(const StudyFolder& folder, int trials, std::uint64_t seed, int threads);

/// A table per stage (runs as rows, then the median over runs).
std::string formatStageDiagnostics(const std::vector<StageDiagnostics>& stages);

/// The same as JSON (non-finite values as null).
nlohmann::json toJson(const std::vector<StageDiagnostics>& stages);

/// Spearman's rank correlation of x and y (average ranks for ties); NaN for fewer than 2 pairs, different sizes,
/// or a constant side.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

/// Selection reliability at generation 0 of one run's stage: `genomes` random new layers over the run's frozen lower
/// layers (drawn as the stage's initial population draws them), scored on two independent draws of the job's
/// ga.trials trials (as one generation's shared trials) and on `truthTrials` further trials.
struct ReliabilityRun {
    int run = 0;
    double drawVsDraw = 0.0;              ///< Spearman, the job's aggregation on draw 1 vs on draw 2
    double drawVsDrawMean = 0.0;          ///< the same for the draws' means
    double drawVsTruthMean = 0.0;         ///< aggregation on draw 1 vs the truth's mean
    double drawVsTruthAggregation = 0.0;  ///< aggregation on draw 1 vs the truth's aggregation (mean over its
                                          ///< groups of ga.trials of the group's aggregate)
    /// Share of the random layers equivalent to "absent" on draw 1: every trial's fitness equal to the lower layers
    /// alone's (a closed gate); NaN without lower layers.
    double absentShare = 0.0;
    double touchNothingShare = 0.0;  ///< LEARN: share that touch nothing in all draw-1 trials (NaN otherwise)
};

struct StageReliability {
    int stage = 0;
    std::string name;
    std::string aggregation;  ///< the job's ("min" or "mean")
    int genomes = 0;
    int drawTrials = 0;  ///< ga.trials
    int truthTrials = 0;
    std::vector<ReliabilityRun> runs;
};

/// Per stage diagnoseStages covers and per run. Random layer g of stage s is drawn from
/// Rng(deriveSeed({seed, 0x524c, s, g})), the same for every run; draw d (1, 2; the truth is 3) runs trial t from
/// deriveSeed({deriveSeed({seed, 0x5244, s, d}), t}). Results do not depend on `threads`. Throws common::Error
/// naming a missing stage-best file.
std::vector<StageReliability> selectionReliability(const StudyFolder& folder, int genomes, int truthTrials,
                                                   std::uint64_t seed, int threads);

/// A table per stage (runs, then medians) and the same as JSON.
std::string formatSelectionReliability(const std::vector<StageReliability>& stages);
nlohmann::json toJson(const std::vector<StageReliability>& stages);

}  // namespace study
