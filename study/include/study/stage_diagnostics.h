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

}  // namespace study
