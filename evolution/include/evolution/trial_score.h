// evolution/trial_score.h: scores over a set of trials: the GA's aggregation (worst of 5 or mean), the worst-of-5
// mean, per-trial means of the raw figures.
#pragma once

#include <vector>

#include "evolution/task.h"

namespace evolution {

/// Aggregates trial fitnesses (min or mean). Non-finite values propagate as NaN.
double aggregate(const std::vector<TrialResult>& trials, Aggregation aggregation);

/// The paper's worst-of-5 fitness as an expectation: the mean over consecutive groups of 5 trials (in order) of
/// each group's worst. A shorter last group counts as a group unless `fullGroupsOnly`. NaN when there is no group
/// or a trial is not finite.
double worstOf5Mean(const std::vector<TrialResult>& trials, bool fullGroupsOnly);

/// Per-trial means of a trial set's raw figures, each summed in trial order and divided by the count (NaN for none).
struct TrialMeans {
    double distance = 0.0;  ///< cm
    double rightTouches = 0.0;
    double wrongTouches = 0.0;
    double collisions = 0.0;
};
TrialMeans trialMeans(const std::vector<TrialResult>& trials);

/// A controller's score over a set of trial results (re-tests, reference controllers, diagnostics).
struct TrialScore {
    double mean = 0.0;              ///< mean trial fitness (aggregate(trials, Mean): NaN if a trial is not finite)
    double worstOf5Mean = 0.0;      ///< mean over consecutive groups of 5 of the group's worst (the paper's min-of-5)
    double meanDistance = 0.0;      ///< cm, per trial
    double meanRightTouches = 0.0;  ///< right touches per trial
    double meanWrongTouches = 0.0;  ///< wrong touches per trial
    int trials = 0;                 ///< how many trials were scored
};

/// The score of `trials` (groups of 5 in order; a shorter last group counts as a group unless `fullGroupsOnly`,
/// as in worstOf5Mean). Every field is NaN (trials 0) when there is no trial.
TrialScore scoreTrials(const std::vector<TrialResult>& trials, bool fullGroupsOnly);

}  // namespace evolution
