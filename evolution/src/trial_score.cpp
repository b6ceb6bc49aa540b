// evolution/src/trial_score.cpp: the one implementation of a score over trials.
#include "evolution/trial_score.h"

#include <limits>

namespace evolution {

TrialScore scoreTrials(const std::vector<TrialResult>& trials, bool fullGroupsOnly)
{
    TrialScore score;
    score.trials = static_cast<int>(trials.size());
    if (trials.empty()) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        score.mean = score.worstOf5Mean = score.meanDistance = score.meanRightTouches = score.meanWrongTouches = nan;
        return score;
    }
    // The mean is the evaluator's Mean aggregation (the same sum in trial order), so a re-test's mean is bit for
    // bit the fitness a Mean-aggregated evaluation gives.
    score.mean = aggregate(trials, Aggregation::Mean);
    score.worstOf5Mean = worstOf5Mean(trials, fullGroupsOnly);
    for (const TrialResult& t : trials) {
        score.meanDistance += t.meanDistance;
        score.meanRightTouches += t.rightTouches;
        score.meanWrongTouches += t.wrongTouches;
    }
    const double n = static_cast<double>(trials.size());
    score.meanDistance /= n;
    score.meanRightTouches /= n;
    score.meanWrongTouches /= n;
    return score;
}

} // namespace evolution
