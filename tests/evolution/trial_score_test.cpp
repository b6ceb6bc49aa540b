// tests/evolution/trial_score_test.cpp: scores over trials (evolution/trial_score.h): aggregation, worst-of-5 mean, means.
#include "evolution/trial_score.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace {

using evolution::TrialResult;

TEST(TrialScore, ScoreTrialsTakesTheWorstOfEachGroupOfFive)
{
    std::vector<TrialResult> trials(7);
    const double fitness[] = {3, 1, 4, 1, 5, 9, 2};
    for (std::size_t i = 0; i < trials.size(); ++i) trials[i].fitness = fitness[i];
    const evolution::TrialScore s = evolution::scoreTrials(trials, /*fullGroupsOnly=*/false);
    EXPECT_DOUBLE_EQ(s.mean, 25.0 / 7.0);
    EXPECT_DOUBLE_EQ(s.worstOf5Mean, (1.0 + 2.0) / 2.0);  // groups {3,1,4,1,5} and {9,2}
}

TEST(TrialScore, ScoreTrialsKeepsTheCallersRuleForAShortLastGroupAndAveragesTheRawFigures)
{
    std::vector<TrialResult> trials(7);
    const double fitness[] = {3, 1, 4, 1, 5, 9, 2};
    for (std::size_t i = 0; i < trials.size(); ++i) {
        trials[i].fitness = fitness[i];
        trials[i].meanDistance = 10.0 * static_cast<double>(i);
        trials[i].rightTouches = static_cast<int>(i);
        trials[i].wrongTouches = i % 2 == 0 ? 1 : 0;
    }
    const evolution::TrialScore s = evolution::scoreTrials(trials, /*fullGroupsOnly=*/true);  // a re-test's rule
    EXPECT_EQ(s.trials, 7);
    EXPECT_EQ(s.mean, evolution::aggregate(trials, evolution::Aggregation::Mean));  // the evaluator's value, exactly
    EXPECT_DOUBLE_EQ(s.worstOf5Mean, 1.0);                                          // {9,2} dropped
    EXPECT_DOUBLE_EQ(s.meanDistance, 30.0);
    EXPECT_DOUBLE_EQ(s.meanRightTouches, 3.0);
    EXPECT_DOUBLE_EQ(s.meanWrongTouches, 4.0 / 7.0);
    const evolution::TrialScore none = evolution::scoreTrials({}, false);
    EXPECT_EQ(none.trials, 0);
    EXPECT_TRUE(std::isnan(none.mean));
    EXPECT_TRUE(std::isnan(none.meanWrongTouches));
}

TEST(TrialScore, WorstOf5MeanCountsOrDropsAShortLastGroup)
{
    std::vector<TrialResult> trials(7);
    const double fitness[] = {3, 1, 4, 1, 5, 9, 2};
    for (std::size_t i = 0; i < trials.size(); ++i) trials[i].fitness = fitness[i];
    EXPECT_DOUBLE_EQ(evolution::worstOf5Mean(trials, false), (1.0 + 2.0) / 2.0);
    EXPECT_DOUBLE_EQ(evolution::worstOf5Mean(trials, true), 1.0);  // {9,2} is not a group of 5
    trials.resize(3);
    EXPECT_DOUBLE_EQ(evolution::worstOf5Mean(trials, false), 1.0);
    EXPECT_TRUE(std::isnan(evolution::worstOf5Mean(trials, true)));  // no full group
    trials[0].fitness = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(std::isnan(evolution::worstOf5Mean(trials, false)));
}

TEST(TrialScore, AggregateIsTheWorstOrTheMeanAndNanForANonFiniteTrial)
{
    std::vector<TrialResult> trials(3);
    trials[0].fitness = 0.5;
    trials[1].fitness = 0.25;
    trials[2].fitness = 1.0;
    EXPECT_EQ(evolution::aggregate(trials, evolution::Aggregation::Min), 0.25);
    EXPECT_EQ(evolution::aggregate(trials, evolution::Aggregation::Mean), (0.5 + 0.25 + 1.0) / 3.0);
    trials[1].fitness = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(std::isnan(evolution::aggregate(trials, evolution::Aggregation::Min)));
    EXPECT_TRUE(std::isnan(evolution::aggregate({}, evolution::Aggregation::Mean)));
}

TEST(TrialScore, TrialMeansAveragesEachRawFigureInTrialOrder)
{
    std::vector<TrialResult> trials(4);
    for (std::size_t i = 0; i < trials.size(); ++i) {
        trials[i].meanDistance = 0.1 * static_cast<double>(i + 1);
        trials[i].rightTouches = static_cast<int>(i);
        trials[i].wrongTouches = 1;
        trials[i].collisions = static_cast<int>(2 * i);
    }
    const evolution::TrialMeans m = evolution::trialMeans(trials);
    EXPECT_EQ(m.distance, (((0.1 + 0.2) + 0.30000000000000004) + 0.4) / 4.0);  // the sum in order, bit for bit
    EXPECT_EQ(m.rightTouches, 1.5);
    EXPECT_EQ(m.wrongTouches, 1.0);
    EXPECT_EQ(m.collisions, 3.0);
    EXPECT_TRUE(std::isnan(evolution::trialMeans({}).distance));
}

}  // namespace
