// tests/study/reproduction_test.cpp: the reproduction's analysis (study/reproduction.h, study_folder.h).
#include "study/reproduction.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/error.h"
#include "storage/experiment_file.h"
#include "storage/presets.h"

namespace {

using study::Comparison;
using study::Expectation;
using evolution::TrialResult;

TEST(GenerationsCsv, ParsesTheColumnsTheAnalysisUses)
{
    const std::string text =
        "run,stage,stage_name,generation,best,mean,median,worst,best_mean_distance,best_right_touches,"
        "best_wrong_touches,best_collisions,non_finite,mean_connections,evaluations,seconds\n"
        "0,3,merging,0,4,1.5,1,-2,30,4,0,3,0,0;0,150,0.5\n"
        "0,3,merging,1,5,nan,1,-2,30,5,0,3,0,0.25;1.5,300,0.5\n";
    const std::vector<study::GenerationRow> rows = study::parseGenerationsCsv(text, "g.csv");
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[1].stage, 3);
    EXPECT_EQ(rows[1].generation, 1);
    EXPECT_EQ(rows[1].best, 5.0);
    EXPECT_TRUE(std::isnan(rows[1].mean));
    EXPECT_EQ(rows[1].worst, -2.0);
    EXPECT_EQ(rows[1].meanConnections, (std::vector<double>{0.25, 1.5}));
}

TEST(GenerationsCsv, ABadRowNamesTheFileAndLine)
{
    const std::string text = "run,stage,generation,best,mean,worst,mean_connections\n0,0,0,1,1,1,\n0,0,1,x,1,1,\n";
    try {
        study::parseGenerationsCsv(text, "g.csv");
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("g.csv:3 best"), std::string::npos) << e.what();
    }
    EXPECT_THROW(study::parseGenerationsCsv("run,stage\n", "h.csv"), common::Error);  // missing columns
}

TEST(StudyFolder, SecondsBetweenIsoStamps)
{
    EXPECT_EQ(study::secondsBetween("2026-12-31T23:59:00Z", "2027-01-01T00:01:30Z"), 150.0);
    EXPECT_THROW(study::secondsBetween("yesterday", "2027-01-01T00:01:30Z"), common::Error);
}

TEST(Reproduction, ScoreOfTakesTheWorstOfEachGroupOfFive)
{
    std::vector<TrialResult> trials(7);
    const double fitness[] = {3, 1, 4, 1, 5, 9, 2};
    for (std::size_t i = 0; i < trials.size(); ++i) trials[i].fitness = fitness[i];
    const study::TrialScore s = study::scoreOf(trials);
    EXPECT_DOUBLE_EQ(s.mean, 25.0 / 7.0);
    EXPECT_DOUBLE_EQ(s.worstOf5Mean, (1.0 + 2.0) / 2.0);  // groups {3,1,4,1,5} and {9,2}
}

TEST(Reproduction, WorstOf5MeanCountsOrDropsAShortLastGroup)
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

TEST(Reproduction, ScoreReferenceDoesNotDependOnThreads)
{
    evolution::TrialContext context;
    context.task = evolution::defaultTask(evolution::TaskKind::Phototaxis, 10);
    context.task.steps = 50;
    const evolution::ReferenceController follower = evolution::referenceController("follower-avoid");
    const study::TrialScore one = study::scoreReference(follower, {}, context, 9, 5, 1);
    const study::TrialScore three = study::scoreReference(follower, {}, context, 9, 5, 3);
    EXPECT_EQ(one.mean, three.mean);
    EXPECT_EQ(one.worstOf5Mean, three.worstOf5Mean);
    EXPECT_EQ(one.trials, 9);
}

TEST(Reproduction, AgreementFollowsTheExpectation)
{
    study::TestResult significant;
    significant.pValue = 0.01;
    study::TestResult not_significant;
    not_significant.pValue = 0.2;
    EXPECT_TRUE(study::agreesWith(Expectation::Greater, significant, 2.0, 1.0));
    EXPECT_FALSE(study::agreesWith(Expectation::Greater, significant, 1.0, 2.0));
    EXPECT_FALSE(study::agreesWith(Expectation::Greater, not_significant, 2.0, 1.0));
    EXPECT_TRUE(study::agreesWith(Expectation::Less, significant, 1.0, 2.0));
    EXPECT_TRUE(study::agreesWith(Expectation::NotDifferent, not_significant, 2.0, 1.0));
    EXPECT_FALSE(study::agreesWith(Expectation::NotDifferent, significant, 2.0, 1.0));
    EXPECT_TRUE(study::agreesWith(Expectation::NotGreater, significant, 1.0, 2.0));
    EXPECT_FALSE(study::agreesWith(Expectation::NotGreater, significant, 2.0, 1.0));
}

TEST(Reproduction, ComparisonsRunTheRightTest)
{
    const std::vector<double> high{10, 11, 12, 13, 14, 15, 16, 17, 18, 19};
    const std::vector<double> low{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    const Comparison mw = study::compareSamples("a vs b", "a > b", "x", high, low, Expectation::Greater);
    EXPECT_TRUE(mw.agrees);
    EXPECT_EQ(mw.result.statistic, 100.0);  // every pair a_i > b_j
    EXPECT_LT(mw.result.pValue, 0.001);
    std::vector<double> shifted = low;
    for (std::size_t i = 0; i < shifted.size(); ++i) shifted[i] += static_cast<double>(i) + 1.0;  // distinct gains
    const Comparison paired = study::comparePaired("a vs b", "a > b", "x", shifted, low, Expectation::Greater);
    EXPECT_TRUE(paired.agrees);
    EXPECT_TRUE(paired.result.exact);
    EXPECT_NEAR(paired.result.pValue, 2.0 / 1024.0, 1e-12);  // all ten differences positive, exact
    const Comparison zero = study::compareToValue("a vs 0", "= 0", "x", low, 4.5, Expectation::NotDifferent);
    EXPECT_TRUE(zero.agrees);
    EXPECT_THROW(study::comparePaired("a vs b", "", "", high, {1.0}, Expectation::Greater), common::Error);
}

TEST(Reproduction, NeutralConnectionSizeIsTheSpecFormula)
{
    EXPECT_NEAR(study::neutralConnectionSize(0.01, 5.0, 100), 3.17, 0.005);  // SPEC section 6
    EXPECT_EQ(study::neutralConnectionSize(0.05, 5.0, 0), 0.0);
    EXPECT_NEAR(study::neutralConnectionSize(0.05, 5.0, 1000), 5.0, 1e-9);
}

TEST(Reproduction, NeutralDriftOfTheRealOperatorApproachesFive)
{
    const evolution::ExperimentConfig e =
        storage::parseExperiment(storage::presetJson("merging-connections"), "merging-connections");
    const std::vector<double> curve = study::neutralConnectionDrift(e, 3, 10, 1);
    ASSERT_EQ(curve.size(), 100u);
    EXPECT_EQ(curve[0], 0.0);  // empty at the start [P]
    // p_m = 0.05; a lineage is mutated in about 25 of 30 breedings, so about 83 of 99 events: 5 (1 - 0.95^83) = 4.93.
    EXPECT_GT(curve[99], 4.5);
    EXPECT_LT(curve[99], 5.3);
    EXPECT_GT(curve[10], curve[1]);
    EXPECT_THROW(study::neutralConnectionDrift(e, 2, 1, 1), common::Error);  // stage 2 has no connection layers
}

TEST(Reproduction, LearningTraceAnalysisSplitsThePhasesAtTouches)
{
    // Output 0 until the wrong touch counted in row 3 is sensed (row 4 on), then ~0.9; a right touch in row 6;
    // the trace ends within the 10-step switch window, so the switch is counted from the rows there are.
    const std::string trace =
        "time,learning_out0,right_touches,wrong_touches\n"
        "0.1,0.01,0,0\n0.2,0.02,0,0\n0.3,0.03,0,1\n0.4,0.8,0,1\n0.5,0.9,0,1\n0.6,0.9,1,1\n0.7,0.95,1,1\n";
    const study::LearningTraceAnalysis a = study::analyzeLearningTraces({trace}, {"t.csv"}, "learning_out0");
    EXPECT_EQ(a.trials, 1);
    EXPECT_EQ(a.trialsWithWrongTouch, 1);
    EXPECT_EQ(a.switched, 1);
    EXPECT_EQ(a.beforeFirstTouch.steps, 3);
    EXPECT_NEAR(a.beforeFirstTouch.mean, 0.02, 1e-12);
    EXPECT_EQ(a.afterWrongTouch.steps, 3);  // rows 4-6
    EXPECT_EQ(a.afterWrongTouch.min, 0.8);
    EXPECT_EQ(a.afterRightTouch.steps, 1);
    EXPECT_EQ(a.rightTouches, 1);
    EXPECT_EQ(a.wrongTouches, 1);
    EXPECT_THROW(study::analyzeLearningTraces({trace}, {"t.csv"}, "missing_out0"), common::Error);
}

} // namespace
