// study/task_check_evolved.h: `analyze task --from-job DIR`: the task check of SPEC 4.4 v3 over each run's own
// evolved lower layers (a finished job's stage bests): the room the avoidance stage leaves its L2 over each evolved
// L1, the learners in front of each evolved L1+L2 and of each evolved L1 with the best hand-built L2, how reliably
// one shared 5-trial group prefers the hand-built new layer, and the learner criterion both absolute and relative.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/task_check.h"

namespace study {

/// What the check over a job's evolved layers runs.
struct EvolvedCheckOptions {
    int trials = 500;           ///< trials per controller and run (the same trials for all; groups of 5)
    std::uint64_t seed = 2026;  ///< trials as taskCheckTrialBase(seed), so hand-built figures are analyze task's
    int threads = 1;            ///< results do not depend on it
    std::vector<int> stages;    ///< stage indices to check; empty: every avoidance and learning stage
    int randomGenomes = 20;     ///< the learning stage's chance level (absolute learner bar), as analyze task
    int randomGenomeTrials = 100;

    /// Throws common::Error naming the flag and its range.
    void validate() const;
};

/// One hand-built new layer against none on shared groups of 5 trials under the job's aggregation.
struct PairwiseSelection {
    std::string layer;  ///< the hand-built controller with the new layer
    int groups = 0;
    int wins = 0;    ///< groups where it scores higher than the lower layers alone
    int ties = 0;    ///< exactly equal
    int losses = 0;  ///< lower
};

/// Wins/ties/losses of `with` against `without` over consecutive groups of 5 of their (shared) trials.
PairwiseSelection pairwiseSelection(const std::string& layer, const std::vector<evolution::TrialResult>& with,
                                    const std::vector<evolution::TrialResult>& without,
                                    evolution::Aggregation aggregation);

/// The median of `values` (NaN for none; non-finite values are left out).
double medianOf(std::vector<double> values);

/// One run of the avoidance stage: hand-built L2s over the run's evolved L1.
struct EvolvedAvoidanceRun {
    int run = 0;
    ControllerScore alone;                   ///< the evolved L1 alone
    std::vector<ControllerScore> handBuilt;  ///< evolved L1 + each hand-built L2 ("avoid", "skirt")
    ControllerScore evolved;                 ///< the run's own evolved L1+L2 (the stage best)
    Room room;                               ///< best hand-built minus alone, per measure (roomOf)
    double roomSelected = 0.0;               ///< the same under the job's aggregation
    PairwiseSelection pairwise;              ///< the best hand-built by mean against the L1 alone
};

/// One run of the learning stage: learners in front of the run's evolved lower layers.
struct EvolvedLearningRun {
    int run = 0;
    ControllerScore seekOne;  ///< the evolved L1+L2 alone (conditional from the task: seeks one light)
    ControllerScore latch, idealLearner, oracle;  ///< in front of the evolved L1+L2
    std::string handBuiltL2;                      ///< the best hand-built L2 over the evolved L1 by PHOTO mean
    ControllerScore latchHandL2, idealHandL2, oracleHandL2;  ///< in front of evolved L1 + that L2 (SPEC 4.4 v3)
    ControllerScore evolved;                                 ///< the run's own evolved L3 on the same trials
    double jobRetest = 0.0;        ///< the job's recorded re-test mean of that L3 (NaN if the job has none)
    PairwiseSelection pairwise;    ///< the latch against the evolved L1+L2 alone
    double relativeBar = 0.0;      ///< half the latch's mean on this run's evolved L1+L2
    bool absoluteLearner = false;  ///< evolved.mean >= the stage's absoluteBar
    bool relativeLearner = false;  ///< evolved.mean >= relativeBar
};

/// One checked stage.
struct EvolvedStageCheck {
    int index = 0;
    std::string name;
    LayerRole role = LayerRole::Avoidance;
    std::string aggregation;  ///< the job's selection rule ("min" or "mean")
    std::vector<EvolvedAvoidanceRun> avoidance;
    std::vector<EvolvedLearningRun> learning;
    // The learning stage's absolute bar, as the reproduction's: chance + (ceiling - chance) / 2, chance = random
    // genomes of the stage's layout (analyze task's), ceiling = the reproduction's LEARN ceiling controller's mean
    // ("ideal-learner": the ideal learner in front of the hand-built follower-avoid).
    double chance = 0.0;
    double ceiling = 0.0;
    std::string ceilingName;
    double absoluteBar = 0.0;
};

/// Everything the check found.
struct EvolvedTaskCheck {
    std::string job;         ///< the folder
    std::string experiment;  ///< its experiment's name
    int runs = 0;
    EvolvedCheckOptions options;
    std::vector<EvolvedStageCheck> stages;
    std::vector<Criterion> criteria;
    double seconds = 0.0;
};

/// The criteria of SPEC 4.4 v3 from the figures (pure): medians over runs of the room over evolved L1s (v3a1 mean
/// >= 0.04, v3a2 worst-of-5 >= 0.10) and of the learners in front of evolved L1 + best hand-built L2 (v3b1 latch
/// worst-of-5 >= 2.5, v3b2 ideal learner above the latch); not applicable without the stage.
std::vector<Criterion> evaluateEvolvedCriteria(const std::vector<EvolvedStageCheck>& stages);

/// Runs the check over the finished job in `dir`. Throws common::Error (one line) for a folder that is not a
/// finished job, a stage out of range or of no avoidance/learning kind, a missing or unreadable stage best.
EvolvedTaskCheck runEvolvedTaskCheck(const std::string& dir, const EvolvedCheckOptions& options);

/// As JSON ({format "layered-evolution-task-check-evolved", version 1, job, experiment, runs, options, stages[],
/// criteria[], pass, seconds}; non-finite numbers as null).
nlohmann::json toJson(const EvolvedTaskCheck& check);
/// As Markdown: per stage a table of runs and their medians, the learner criterion both ways, the criteria.
std::string formatEvolvedTaskCheck(const EvolvedTaskCheck& check);

}  // namespace study
