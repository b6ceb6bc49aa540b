// evolution/src/trial_score.cpp: the one implementation of each score over trials.
#include "evolution/trial_score.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evolution {

double aggregate(const std::vector<TrialResult>& trials, Aggregation aggregation)
{
    if (trials.empty()) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0.0;
    double worst = std::numeric_limits<double>::infinity();
    for (const TrialResult& trial : trials) {
        if (!std::isfinite(trial.fitness)) return std::numeric_limits<double>::quiet_NaN();
        sum += trial.fitness;
        worst = std::min(worst, trial.fitness);
    }
    return aggregation == Aggregation::Min ? worst : sum / static_cast<double>(trials.size());
}

double worstOf5Mean(const std::vector<TrialResult>& trials, bool fullGroupsOnly)
{
    constexpr std::size_t kGroup = 5;
    int groups = 0;
    double sum = 0.0;
    for (std::size_t begin = 0; begin < trials.size(); begin += kGroup) {
        const std::size_t end = std::min(begin + kGroup, trials.size());
        if (fullGroupsOnly && end - begin < kGroup) break;
        double worst = std::numeric_limits<double>::infinity();
        for (std::size_t t = begin; t < end; ++t) {
            if (!std::isfinite(trials[t].fitness)) return std::numeric_limits<double>::quiet_NaN();
            worst = std::min(worst, trials[t].fitness);
        }
        sum += worst;
        ++groups;
    }
    return groups ? sum / groups : std::numeric_limits<double>::quiet_NaN();
}

TrialMeans trialMeans(const std::vector<TrialResult>& trials)
{
    TrialMeans means;
    for (const TrialResult& t : trials) {
        means.distance += t.meanDistance;
        means.rightTouches += t.rightTouches;
        means.wrongTouches += t.wrongTouches;
        means.collisions += t.collisions;
    }
    const double n = static_cast<double>(trials.size());
    means.distance /= n;
    means.rightTouches /= n;
    means.wrongTouches /= n;
    means.collisions /= n;
    return means;
}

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
    const TrialMeans means = trialMeans(trials);
    score.meanDistance = means.distance;
    score.meanRightTouches = means.rightTouches;
    score.meanWrongTouches = means.wrongTouches;
    return score;
}

}  // namespace evolution
