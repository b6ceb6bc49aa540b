// tests/study/folder_comparison_test.cpp: two jobs' last stages compared metric by metric (analyze compare).
#include "study/folder_comparison.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace {

study::StudyFolder folder(const std::string& dir, const std::string& stage, std::vector<storage::SummaryMetric> last)
{
    study::StudyFolder f;
    f.dir = dir;
    f.experiment.name = dir;
    evolution::StageConfig first;
    first.name = "first";
    evolution::StageConfig final;
    final.name = stage;
    f.experiment.stages = {first, final};
    f.metrics = {{{"retest.x.mean", {9.0}}}, std::move(last)};
    return f;
}

TEST(FolderComparison, TheLastStagesSharedMetricsWithTheRankTest)
{
    const study::StudyFolder a = folder(
        "a", "learning", {{"best_fitness", {1, 2, 3}}, {"retest.learning.mean", {4, 5, 6}}, {"only_a", {0, 0, 0}}});
    const study::StudyFolder b =
        folder("b", "escape", {{"retest.learning.mean", {1, 2, 3}}, {"best_fitness", {1, 2, 3}}});
    const study::FolderComparison c = study::compareFolders(a, b);
    ASSERT_EQ(c.metrics.size(), 2U);  // in a's order, only what both have
    EXPECT_EQ(c.metrics[0].metric, "best_fitness");
    EXPECT_EQ(c.metrics[1].metric, "retest.learning.mean");
    EXPECT_EQ(c.stageA, "learning");
    EXPECT_EQ(c.stageB, "escape");
    // Complete separation of two threes: U = 9, exact p = 2 / C(6, 3) = 0.1.
    EXPECT_EQ(c.metrics[1].test.statistic, 9.0);
    EXPECT_NEAR(c.metrics[1].test.pValue, 0.1, 1e-12);
    const std::string table = study::formatFolderComparison(c);
    EXPECT_NE(table.find("| `retest.learning.mean` | 5.000 [4.500, 5.500] (3) | 2.000 [1.500, 2.500] (3) | 9 | 0.1 |"),
              std::string::npos)
        << table;
}

TEST(FolderComparison, AMetricOneFolderLacksNamesTheFolder)
{
    const study::StudyFolder a = folder("a", "s", {{"best_fitness", {1}}});
    const study::StudyFolder b = folder("b", "s", {{"other", {1}}});
    try {
        study::compareFolders(a, b, {"best_fitness"});
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("b: summary.json stage 1 has no metric 'best_fitness'"), std::string::npos)
            << e.what();
    }
}

}  // namespace
