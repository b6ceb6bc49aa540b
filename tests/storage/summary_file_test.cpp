// tests/storage/summary_file_test.cpp: summary.json and summary.csv across runs (storage/summary_file.h).
#include "storage/summary_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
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
    EXPECT_NE(quoted.find("\n0,\"photo, free\",best_fitness,2,2,2,1,3,1.5,2.5,1,1,3,nan\n"), std::string::npos)
        << quoted;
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
    for (const char* key : {"mean", "median", "min", "max", "q1", "q3", "iqr"})
        EXPECT_TRUE(empty[key].is_null()) << key;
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

bool sameValue(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

std::string errorOf(const nlohmann::json& document)
{
    try {
        summaryFromJson(document, "s/summary.json");
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(SummaryFile, ReadsBackWhatTheWriterWrote)
{
    ExperimentConfig experiment = oneStage("photo");
    experiment.stages[0].retests.push_back(Retest{});
    experiment.stages[0].retests[0].name = "photo-free";
    std::vector<RunState> states = threeRuns();
    RetestResult retest;
    retest.name = "photo-free";
    retest.mean = 0.25;
    retest.worstOf5Mean = std::nan("");
    retest.trials = 5;
    states[1].finished[0].retests = {retest};
    // Through the file's text, as a reader meets it.
    const SummaryFile read =
        summaryFromJson(nlohmann::json::parse(summaryJson(experiment, states).dump(2)), "summary.json");
    EXPECT_EQ(read.experiment, "tiny");
    EXPECT_EQ(read.id, "T1");
    EXPECT_EQ(read.runs, 3);
    EXPECT_EQ(read.stageNames, std::vector<std::string>{"photo"});
    const auto metrics = summaryMetrics(experiment, states);
    ASSERT_EQ(read.metrics.size(), 1u);
    ASSERT_EQ(read.metrics[0].size(), metrics[0].size());
    // The file's order is the JSON library's (sorted by name); every metric and value is there.
    for (const SummaryMetric& written : metrics[0]) {
        const auto found = std::find_if(read.metrics[0].begin(), read.metrics[0].end(),
                                        [&](const SummaryMetric& m) { return m.name == written.name; });
        ASSERT_NE(found, read.metrics[0].end()) << written.name;
        ASSERT_EQ(found->perRun.size(), written.perRun.size()) << written.name;
        for (std::size_t r = 0; r < written.perRun.size(); ++r)
            EXPECT_TRUE(sameValue(found->perRun[r], written.perRun[r])) << written.name << " run " << r;
    }
    ASSERT_EQ(read.perRun.size(), 3u);
    EXPECT_EQ(read.perRun[1].seed, 101u);
    EXPECT_TRUE(read.perRun[1].finished);
    EXPECT_FALSE(read.perRun[2].finished);
    ASSERT_EQ(read.perRun[1].stages.size(), 1u);
    const StageResult& stage = read.perRun[1].stages[0];
    EXPECT_EQ(stage.bestFitness, 3.0);
    EXPECT_EQ(stage.finalMean, 1.5);
    EXPECT_EQ(stage.generations, 10);
    ASSERT_EQ(stage.bestTrials.size(), 1u);
    EXPECT_EQ(stage.bestTrials[0].meanDistance, 21.0);
    EXPECT_EQ(stage.bestTrials[0].rightTouches, 2);
    ASSERT_EQ(stage.retests.size(), 1u);
    EXPECT_EQ(stage.retests[0].name, "photo-free");
    EXPECT_EQ(stage.retests[0].mean, 0.25);
    EXPECT_TRUE(std::isnan(stage.retests[0].worstOf5Mean));
    EXPECT_EQ(stage.retests[0].trials, 5);
    EXPECT_TRUE(read.perRun[2].stages.empty());
}

TEST(SummaryFile, DamageIsNamedInTheProjectsWords)
{
    const nlohmann::json good = summaryJson(oneStage("photo"), threeRuns());
    EXPECT_EQ(errorOf(good), "");
    nlohmann::json j = good;
    j["stages"][0]["metrics"]["best_fitness"]["runs"].erase(0);
    EXPECT_EQ(errorOf(j),
              "s/summary.json: stages[0].metrics.best_fitness.runs: expected 3 entries (the job's runs), got 2");
    j = good;
    j["perRun"][1]["seed"] = "101";
    EXPECT_EQ(errorOf(j), "s/summary.json: perRun[1].seed: expected an unsigned 64-bit integer, got \"101\"");
    j = good;
    j["stages"][0]["metrics"]["final_mean"]["runs"][0] = "x";
    EXPECT_EQ(errorOf(j), "s/summary.json: stages[0].metrics.final_mean.runs[0]: expected a number or null, got \"x\"");
    j = good;
    j["perRun"].erase(2);
    EXPECT_EQ(errorOf(j), "s/summary.json: perRun: expected 3 entries (the job's runs), got 2");
    j = good;
    j["extra"] = 1;
    EXPECT_NE(errorOf(j).find("s/summary.json: extra: unknown key"), std::string::npos) << errorOf(j);
    j = good;
    j.erase("stages");
    EXPECT_EQ(errorOf(j), "s/summary.json: stages: missing key");
}

TEST(SummaryFile, LoadSummaryNamesAMissingOrTruncatedFile)
{
    const fs::path dir = fs::temp_directory_path() / ("le-summary-load-test-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    EXPECT_THROW(loadSummary(dir.string()), common::Error);
    writeSummary(dir.string(), oneStage("photo"), threeRuns());
    EXPECT_EQ(loadSummary(dir.string()).runs, 3);
    const std::string text = readFile((dir / "summary.json").string());
    writeFileAtomic((dir / "summary.json").string(), text.substr(0, text.size() / 2));
    try {
        loadSummary(dir.string());
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind((dir / "summary.json").string() + ": not valid JSON (truncated or corrupted?)", 0), 0u)
            << message;
        EXPECT_EQ(message.find("[json.exception"), std::string::npos) << message;
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace storage
