// tests/study/reproduction_steps_test.cpp: the steps of `analyze report` one at a time, on small hand-made inputs:
// the rules, the comparisons' claims from the plan, and each table's Markdown and JSON.
#include "study/reproduction_steps.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"

namespace {

using study::kNan;

/// A folder of `runs` runs of stage 0 with the given per-generation mean fitness (the same in every run) and
/// connection sizes.
study::StudyFolder folderWith(int runs, const std::vector<double>& means, const std::vector<double>& connections = {})
{
    study::StudyFolder folder;
    folder.dir = "f";
    for (int r = 0; r < runs; ++r) {
        std::vector<storage::GenerationRow> rows;
        for (std::size_t g = 0; g < means.size(); ++g) {
            storage::GenerationRow row;
            row.run = r;
            row.generation = static_cast<int>(g);
            row.best = row.mean = row.worst = means[g] + 0.001 * r;  // runs differ a little, for the rank tests
            row.meanConnections = connections;
            rows.push_back(row);
        }
        folder.runs.push_back(rows);
    }
    return folder;
}

TEST(ReproductionSteps, FiguresAndPValuesAsTheTablesShowThem)
{
    EXPECT_EQ(study::figureText(0.12345), "0.123");
    EXPECT_EQ(study::figureText(2.0, 1), "2.0");
    EXPECT_EQ(study::figureText(kNan), "–");
    EXPECT_EQ(study::pValueText(0.0123), "0.012");
    EXPECT_EQ(study::pValueText(0.00012), "1.2e-04");
    EXPECT_EQ(study::pValueText(kNan), "–");
    evolution::Summary s;
    s.median = 0.5;
    s.q1 = 0.25;
    s.q3 = 0.75;
    EXPECT_EQ(study::medianIqr(s, 2), "0.50 [0.25, 0.75]");
}

TEST(ReproductionSteps, TheRulesAndNames)
{
    EXPECT_TRUE(study::successful(0.5, 0.0, 1.0));  // exactly halfway
    EXPECT_FALSE(study::successful(0.49, 0.0, 1.0));
    EXPECT_EQ(study::chanceKey("layered", 2), "layered/2");
    EXPECT_EQ(study::retestMetric("learning", "mean"), "retest.learning.mean");
    EXPECT_EQ(study::mainFolderName("layered"), "merging");
    EXPECT_EQ(study::mainFolderName("monolithic"), "monolithic");
    EXPECT_EQ(study::ceilingName("photo-free"), "follower");
    EXPECT_EQ(study::ceilingName("photo-obstacles"), "follower-avoid");
    EXPECT_EQ(study::ceilingName("learning-biased"), "ideal-learner");
    EXPECT_EQ(study::referenceTask("photo-obstacles").obstacles, 10);
    EXPECT_EQ(study::referenceTask("photo-free").kind, evolution::TaskKind::Phototaxis);
    EXPECT_DOUBLE_EQ(study::referenceTask("learning-biased").targetAProbability, 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(study::neutralExpected(0.05, 1.0, 0), 0.0);
    EXPECT_GT(study::neutralExpected(0.05, 1.0, 10), 0.0);
}

TEST(ReproductionSteps, ConnectionSizesAverageTheLayersOfEachRun)
{
    const study::StudyFolder folder = folderWith(3, {0.1, 0.2}, {2.0, 4.0});
    EXPECT_EQ(study::connectionSizes(folder, 0, 1), (std::vector<double>{3.0, 3.0, 3.0}));
    const std::vector<double> none = study::connectionSizes(folder, 0, 7);  // no such generation: NaN per run
    ASSERT_EQ(none.size(), 3u);
    EXPECT_TRUE(std::isnan(none[0]));
}

TEST(ReproductionSteps, E1BlocksAreBlocksOfTenGenerationsWithThePlansClaim)
{
    std::vector<double> means(25, 0.0);
    const std::vector<study::Comparison> blocks = study::e1Blocks(folderWith(5, means), "never differs from 0");
    ASSERT_EQ(blocks.size(), 3u);
    EXPECT_EQ(blocks[0].id, "gens 0-9");
    EXPECT_EQ(blocks[2].id, "gens 20-24");
    EXPECT_EQ(blocks[1].claim, "never differs from 0");
    EXPECT_EQ(blocks[1].expectation, study::Expectation::NotDifferent);
}

TEST(ReproductionSteps, AComparisonRowShowsItsClaimMediansTestAndVerdict)
{
    study::Comparison c = study::compareSamples("E5.3 vs E1", "E5.3 > E1", "re-test mean", {1, 2, 3, 4, 5},
                                                {0, 0.1, 0.2, 0.3, 0.4}, study::Expectation::Greater);
    const std::string row = study::comparisonRow(c);
    EXPECT_EQ(row.rfind("| E5.3 vs E1 | E5.3 > E1 | re-test mean | 3.000 [2.000, 4.000] | 0.200 [0.100, 0.300] | ", 0),
              0u)
        << row;
    EXPECT_NE(row.find(c.agrees ? "| yes |" : "| **no** |"), std::string::npos) << row;
    const nlohmann::json j = study::comparisonJson(c);
    EXPECT_EQ(j["claim"], "E5.3 > E1");
    EXPECT_EQ(j["b"]["n"], 5);
    EXPECT_FALSE(j.contains("mu"));
}

TEST(ReproductionSteps, TheReferenceTableHasAColumnPerReferenceAndNaWhereNoneRan)
{
    study::ReferenceScores refs;
    evolution::TrialScore s;
    s.trials = 10;
    s.mean = 0.5;
    s.worstOf5Mean = 0.25;
    refs.byTask["photo-free"]["follower"] = s;
    nlohmann::json out;
    const std::string md = study::referenceTable(refs, out);
    EXPECT_EQ(md.substr(0, md.find('\n')),
              "| task | stationary | follower | follower-avoid | learner | ideal-learner | oracle | ");
    EXPECT_NE(md.find("| photo-free | n/a | 0.500 / 0.250 | n/a | "), std::string::npos) << md;
    EXPECT_EQ(out["photo-free"]["follower"]["mean"], 0.5);
    EXPECT_FALSE(out["photo-free"].contains("stationary"));
}

TEST(ReproductionSteps, TheSensitivityTableMarksADisagreement)
{
    study::SensitivityRow row;
    row.label = "mutation-0.1";
    row.what = "p_m = 0.1";
    row.runsE1 = row.runsE5 = 10;
    row.e1Blocks = 10;
    row.e1BlocksZero = 9;
    row.e52BeatsL1 = true;
    nlohmann::json out;
    const std::string md = study::sensitivityTable({row}, out);
    EXPECT_NE(md.find("| mutation-0.1: p_m = 0.1 | 10 / 10 | – | 9/10 **no** | – | – vs – (–) yes | – | – **no** |"),
              std::string::npos)
        << md;
    EXPECT_TRUE(out[0]["e1RetestMedian"].is_null());  // NaN has no JSON form
    EXPECT_EQ(out[0]["e1BlocksAtZero"], 9);
}

TEST(ReproductionSteps, AComparisonWithoutAClaimInThePlanIsRefused)
{
    study::ReproductionStudy s;
    s.plan.name = "p";
    s.plan.comparisonClaims = {{"E5.3 vs E1", "E5.3 > E1"}};
    s.main.emplace("monolithic", folderWith(5, std::vector<double>(12, 0.0)));
    // sensitivityRows asks the plan for E1's claim first, before any folder is read.
    try {
        (void)study::sensitivityRows(s, study::ReproductionReportOptions{});
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_STREQ(e.what(), "study plan 'p': claims.comparisons: no claim for 'E1 mean population vs 0'");
    }
}

}  // namespace
