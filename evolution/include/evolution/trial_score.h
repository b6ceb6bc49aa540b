// evolution/trial_score.h: a controller's score over a set of trials: mean, worst-of-5 mean and raw figures.
#pragma once

#include <vector>

#include "evolution/task.h"

namespace evolution {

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

} // namespace evolution
