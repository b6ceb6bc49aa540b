// tests/study/stage_diagnostics_test.cpp: per-run stage diagnostics (study/stage_diagnostics.h) on a tiny finished
// layered job: the stages found, convergence from generations.csv, and the distance to the hand-built layer (0 when
// the run's layer is the hand-built one).
#include "study/stage_diagnostics.h"

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "evolution/reference_layers.h"
#include "storage/controller_file.h"
#include "storage/experiment_file.h"
#include "storage/job.h"
#include "storage/manifest.h"
#include "storage/output_folder.h"
#include "storage/summary_file.h"
#include "support/finished_job.h"

namespace study {
namespace {

namespace fs = std::filesystem;

fs::path tinyFolder(const std::string& name)
{
    return testing_support::finishedTinyLayeredJob("le-stage-diag-test", name, "tiny-diag", 3);
}

TEST(StageDiagnostics, FindsTheLayeredStagesAndReadsTheirLastGeneration)
{
    const fs::path dir = tinyFolder("stages");
    const StudyFolder folder = loadStudyFolder(dir.string());
    const std::vector<StageDiagnostics> stages = diagnoseStages(folder, 10, 7, 2);
    ASSERT_EQ(stages.size(), 3u);
    EXPECT_EQ(stages[0].newLayer, "phototaxis");
    EXPECT_EQ(stages[1].reference, "skirting");
    EXPECT_EQ(stages[2].reference, "latch");
    for (const StageDiagnostics& s : stages) {
        ASSERT_EQ(s.runs.size(), 2u);
        for (const StageRunDiagnostic& r : s.runs) {
            const std::vector<double> best = folder.atGeneration(s.stage, 1, "best");
            EXPECT_EQ(r.best, best[static_cast<std::size_t>(r.run)]);
            EXPECT_GE(r.best, r.mean);
            EXPECT_GE(r.mean, r.worst);
            EXPECT_GE(r.wheelDistance, 0.0);
            EXPECT_LE(r.wheelDistance, 2.0);
        }
    }
    EXPECT_TRUE(std::isnan(stages[0].runs[0].drivenShare));  // L1 has no subsumption
    EXPECT_GE(stages[1].runs[0].drivenShare, 0.0);
    EXPECT_LE(stages[1].runs[0].drivenShare, 1.0);
    // The split over threads changes nothing.
    EXPECT_EQ(toJson(diagnoseStages(folder, 10, 7, 1)).dump(), toJson(stages).dump());
}

TEST(StageDiagnostics, TheHandBuiltLayerInPlaceIsAtDistanceZeroAndDrivesAsItsShadow)
{
    const fs::path dir = tinyFolder("hand-built");
    // Put the skirting layer into run 0's stage-1 best, as if evolution had found it.
    const std::string path = storage::stageBestPath(storage::runFolderPath(dir.string(), 0), 1);
    storage::ControllerFile file = storage::loadController(path);
    file.genome.layers.back() = evolution::skirtingLayer();
    storage::saveController(path, file);
    const std::vector<StageDiagnostics> stages = diagnoseStages(loadStudyFolder(dir.string()), 10, 7, 1);
    const StageRunDiagnostic& r = stages[1].runs[0];
    EXPECT_EQ(r.wheelDistance, 0.0);
    EXPECT_EQ(r.drivenShare, r.referenceDrivenShare);
}

TEST(StageDiagnostics, AMissingStageBestIsNamed)
{
    const fs::path dir = tinyFolder("missing");
    const std::string path = storage::stageBestPath(storage::runFolderPath(dir.string(), 1), 2);
    fs::remove(path);
    try {
        diagnoseStages(loadStudyFolder(dir.string()), 5, 7, 2);
        FAIL() << "no error";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("stage-2-best.json"), std::string::npos) << e.what();
    }
}

TEST(StageReliability, SpearmanUsesAverageRanksForTies)
{
    EXPECT_DOUBLE_EQ(spearman({1, 2, 3}, {10, 20, 35}), 1.0);
    EXPECT_DOUBLE_EQ(spearman({1, 2, 3}, {3, 2, 1}), -1.0);
    // Ranks {1, 2.5, 2.5, 4} against {1, 2, 3, 4}: 4.5 / sqrt(4.5 * 5).
    EXPECT_NEAR(spearman({1, 2, 2, 3}, {1, 2, 3, 4}), 4.5 / std::sqrt(4.5 * 5.0), 1e-12);
    EXPECT_TRUE(std::isnan(spearman({1, 1, 1}, {1, 2, 3})));
    EXPECT_TRUE(std::isnan(spearman({1}, {1})));
}

TEST(StageReliability, RandomNewLayersOverEachRunsLowerLayersAtAnyThreadCount)
{
    const fs::path dir = tinyFolder("reliability");
    const StudyFolder folder = loadStudyFolder(dir.string());
    const std::vector<StageReliability> one = selectionReliability(folder, 6, 6, 11, 1);
    const std::vector<StageReliability> two = selectionReliability(folder, 6, 6, 11, 2);
    ASSERT_EQ(one.size(), 3u);
    EXPECT_EQ(one[1].drawTrials, folder.experiment.ga.trials);
    EXPECT_TRUE(std::isnan(one[0].runs[0].absentShare));  // L1 has nothing below it
    for (std::size_t s = 0; s < one.size(); ++s)
        for (std::size_t r = 0; r < one[s].runs.size(); ++r) {
            const ReliabilityRun& a = one[s].runs[r];
            const ReliabilityRun& b = two[s].runs[r];
            for (const auto& [x, y] : {std::pair{a.drawVsDraw, b.drawVsDraw},
                                       {a.drawVsTruthMean, b.drawVsTruthMean},
                                       {a.absentShare, b.absentShare},
                                       {a.touchNothingShare, b.touchNothingShare}})
                EXPECT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << s << " " << r;
        }
    EXPECT_GE(one[1].runs[0].absentShare, 0.0);
    EXPECT_LE(one[1].runs[0].absentShare, 1.0);
    EXPECT_TRUE(std::isnan(one[1].runs[0].touchNothingShare));
    EXPECT_GE(one[2].runs[1].touchNothingShare, 0.0);
    EXPECT_NE(formatSelectionReliability(one).find("generation 0"), std::string::npos);
    EXPECT_EQ(toJson(one)[2]["runs"].size(), 2u);
}

}  // namespace
}  // namespace study
