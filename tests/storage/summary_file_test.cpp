// tests/storage/summary_file_test.cpp: summary.json and summary.csv across runs (storage/summary_file.h).
#include "storage/summary_file.h"

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "storage/atomic_file.h"

namespace storage {
namespace {

using namespace evolution;

namespace fs = std::filesystem;

ExperimentConfig oneStage(const std::string& name)
{
    ExperimentConfig experiment;
    experiment.name = "tiny";
    experiment.id = "T1";
    experiment.paperSection = "4.2";
    experiment.stages.resize(1);
    experiment.stages[0].name = name;
    return experiment;
}

// Three runs: two finished the stage (best 1 and 3, final mean 0.5 and 1.5), the third did not.
std::vector<RunState> threeRuns()
{
    std::vector<RunState> states(3);
    for (int r = 0; r < 3; ++r) {
        states[r].run = r;
        states[r].seed = 100 + static_cast<std::uint64_t>(r);
    }
    for (int r = 0; r < 2; ++r) {
        StageResult result;
        result.bestFitness = 1.0 + 2.0 * r;
        result.finalMean = 0.5 + r;
        result.generations = 10;
        TrialResult trial;
        trial.meanDistance = 20.0 + r;
        trial.rightTouches = 2;
        result.bestTrials = {trial};
        states[r].finished = {result};
        states[r].stage = 1;
    }
    return states;
}

TEST(SummaryMetrics, PerRunValuesNanForAnUnfinishedRun)
{
    const auto metrics = summaryMetrics(oneStage("photo"), threeRuns());
    ASSERT_EQ(metrics.size(), 1u);
    ASSERT_EQ(metrics[0].size(), 7u);
    EXPECT_EQ(metrics[0][0].name, "best_fitness");
    EXPECT_EQ(metrics[0][0].perRun[0], 1.0);
    EXPECT_EQ(metrics[0][0].perRun[1], 3.0);
    EXPECT_TRUE(std::isnan(metrics[0][0].perRun[2]));
    EXPECT_EQ(metrics[0][3].name, "best_mean_distance");
    EXPECT_EQ(metrics[0][3].perRun[1], 21.0);
}

TEST(SummaryCsv, ByteForByteWithTheFiniteRunsSummarized)
{
    const std::string csv = summaryCsv(oneStage("photo"), threeRuns());
    EXPECT_EQ(csv,
              "stage,stage_name,metric,n,mean,median,min,max,q1,q3,iqr,run_000,run_001,run_002\n"
              "0,photo,best_fitness,2,2,2,1,3,1.5,2.5,1,1,3,nan\n"
              "0,photo,final_mean,2,1,1,0.5,1.5,0.75,1.25,0.5,0.5,1.5,nan\n"
              "0,photo,generations,2,10,10,10,10,10,10,0,10,10,nan\n"
              "0,photo,best_mean_distance,2,20.5,20.5,20,21,20.25,20.75,0.5,20,21,nan\n"
              "0,photo,best_right_touches,2,2,2,2,2,2,2,0,2,2,nan\n"
              "0,photo,best_wrong_touches,2,0,0,0,0,0,0,0,0,0,nan\n"
              "0,photo,best_collisions,2,0,0,0,0,0,0,0,0,0,nan\n");
    // A name that needs it is quoted by the CSV rules; the rest of the row is unchanged.
    const std::string quoted = summaryCsv(oneStage("photo, free"), threeRuns());
    EXPECT_NE(quoted.find("\n0,\"photo, free\",best_fitness,2,2,2,1,3,1.5,2.5,1,1,3,nan\n"), std::string::npos) << quoted;
}

TEST(SummaryJson, SpreadPerMetricAndNullForMissingValues)
{
    const nlohmann::json json = summaryJson(oneStage("photo"), threeRuns());
    EXPECT_EQ(json["experiment"], "tiny");
    EXPECT_EQ(json["runs"], 3);
    const nlohmann::json& best = json["stages"][0]["metrics"]["best_fitness"];
    EXPECT_EQ(best["n"], 2);
    EXPECT_EQ(best["mean"], 2.0);
    EXPECT_EQ(best["q1"], 1.5);
    EXPECT_EQ(best["q3"], 2.5);
    EXPECT_EQ(best["iqr"], 1.0);
    EXPECT_EQ(best["runs"], nlohmann::json::parse("[1.0, 3.0, null]"));
    EXPECT_EQ(json["perRun"][2]["finished"], false);
    EXPECT_EQ(json["perRun"][1]["finished"], true);
    EXPECT_EQ(json["perRun"][1]["seed"], 101);
    EXPECT_EQ(json["perRun"][1]["stages"][0]["bestFitness"], 3.0);
    // No run has a value: every statistic is null and n is 0.
    std::vector<RunState> none(2);
    const nlohmann::json empty = summaryJson(oneStage("photo"), none)["stages"][0]["metrics"]["final_mean"];
    EXPECT_EQ(empty["n"], 0);
    for (const char* key : {"mean", "median", "min", "max", "q1", "q3", "iqr"}) EXPECT_TRUE(empty[key].is_null()) << key;
}

TEST(SummaryText, NamesTheStageAndItsFigures)
{
    const std::string text = summaryText(oneStage("photo"), threeRuns());
    EXPECT_EQ(text,
              "tiny (T1, paper section 4.2), 3 runs:\n"
              "  stage 0 'photo':\n"
              "    best_fitness: mean 2.0000, median 2.0000, min 1.0000, max 3.0000, IQR 1.0000 (n = 2)\n"
              "    final_mean: mean 1.0000, median 1.0000, min 0.5000, max 1.5000, IQR 0.5000 (n = 2)\n");
}

TEST(WriteSummary, WritesBothFilesAsTheFunctionsFormatThem)
{
    const fs::path dir = fs::temp_directory_path() / ("le-summary-file-test-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    writeSummary(dir.string(), oneStage("photo"), threeRuns());
    EXPECT_EQ(readFile((dir / "summary.csv").string()), summaryCsv(oneStage("photo"), threeRuns()));
    EXPECT_EQ(readFile((dir / "summary.json").string()), summaryJson(oneStage("photo"), threeRuns()).dump(2) + "\n");
    fs::remove_all(dir);
}

} // namespace
} // namespace storage
