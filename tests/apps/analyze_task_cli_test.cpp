// tests/apps/analyze_task_cli_test.cpp: `analyze task` and `evolve --check-only` as a user runs them, with few,
// short trials (seconds): the JSON and the table, determinism across thread counts, and bad input (exit 2).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/process.h"

namespace {

namespace fs = std::filesystem;
using Result = testing_support::ProcessResult;

fs::path scratch(const std::string& name) { return testing_support::freshFolder(TEST_SCRATCH, name); }
Result run(const fs::path& cwd, const std::string& command) { return testing_support::runShell(cwd, command); }

const std::string kAnalyze = ANALYZE_BIN;
const std::string kEvolve = EVOLVE_BIN;
// The layered preset with 40-step trials and small samples: every part of the check runs, in a second or two.
const std::string kShort =
    " --experiment layered --set stages.0.task.steps=40 --set stages.1.task.steps=40 --set stages.2.task.steps=60";
const std::string kSmall = " --trials 10 --random-genomes 2 --random-genome-trials 5 --evolvability-genomes 3"
                           " --evolvability-trials 5 --layouts 200";

TEST(AnalyzeTaskCli, JsonHasEveryStageCeilingsRoomAndCriteria)
{
    const Result r = run(scratch("task-json"), kAnalyze + " task" + kShort + kSmall + " --threads 2 --json");
    // Criterion (d) needs 10^5 layouts, so this small check fails it: exit 1, not 2.
    ASSERT_EQ(r.status, 1) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["stages"].size(), 3u);
    EXPECT_EQ(j["stages"][0]["role"], "phototaxis");
    EXPECT_EQ(j["stages"][1]["role"], "avoidance");
    EXPECT_EQ(j["stages"][2]["role"], "learning");
    EXPECT_EQ(j["stages"][1]["ceilings"].size(), 6u);  // 2 L1 + 4 L1+L2
    EXPECT_EQ(j["stages"][2]["stationary"]["worstOf5"], 0.0);
    EXPECT_EQ(j["stages"][2]["ceilings"].back()["role"], "oracle");
    EXPECT_EQ(j["placement"]["layouts"], 200);
    EXPECT_EQ(j["criteria"].size(), 9u);
    EXPECT_EQ(j["pass"], false);
    EXPECT_EQ(j["options"]["seed"], 2026u);
}

TEST(AnalyzeTaskCli, TableDoesNotDependOnThreadsAndNamesTheSeed)
{
    const fs::path dir = scratch("task-table");
    const Result one = run(dir, kAnalyze + " task" + kShort + kSmall + " --threads 1 --json");
    const Result two = run(dir, kAnalyze + " task" + kShort + kSmall + " --threads 2 --json");
    nlohmann::json a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(two.out);
    a.erase("seconds");
    b.erase("seconds");
    EXPECT_EQ(a, b);
    const Result table = run(dir, kAnalyze + " task" + kShort + kSmall + " --seed 5");
    EXPECT_EQ(table.status, 1) << table.err;
    EXPECT_NE(table.out.find("deriveSeed({deriveSeed({5, 1}), t})"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("room for 'avoidance'"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("FAIL (d1)"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("latch on "), std::string::npos) << table.out;
}

TEST(AnalyzeTaskCli, EvolvedControllerGetsItsMutationTestAndTheJsonFile)
{
    const fs::path dir = scratch("task-evolved");
    const std::string shipped = std::string(LE_ASSETS_DIR) + "/controllers/layered-seed1-run0.json";
    const Result r = run(dir,
                         kAnalyze + " task" + kShort + kSmall + " --mutants 4 --mutant-trials 5 --evolved " + shipped +
                             " --write-json check.json");
    ASSERT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.out.find("evolved (" + shipped + ")"), std::string::npos) << r.out;
    const nlohmann::json j = nlohmann::json::parse(testing_support::slurp(dir / "check.json"));
    EXPECT_FALSE(j["stages"][1]["evolvability"].contains("evolved"));
    const nlohmann::json& evolved = j["stages"][2]["evolvability"]["evolved"];  // the shipped file is stage 2's
    EXPECT_EQ(evolved["mutants"], 4);
    EXPECT_EQ(evolved["file"], shipped);
    const Result twice =
        run(dir, kAnalyze + " task --experiment layered --evolved " + shipped + " --evolved " + shipped);
    EXPECT_EQ(twice.status, 2);
    EXPECT_NE(twice.err.find("already has an evolved controller"), std::string::npos) << twice.err;
}

TEST(AnalyzeTaskCli, WorldFileReplacesTheWorldBeforeTheSettings)
{
    const fs::path dir = scratch("task-world");
    {
        std::ofstream out(dir / "world.json");
        out << "{\"haltSteps\": 50, \"irRange\": 8}\n";
    }
    const Result r =
        run(dir, kAnalyze + " task" + kShort + kSmall + " --world world.json --set world.irRange=6 --json");
    ASSERT_EQ(r.status, 1) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["world"]["haltSteps"], 50);
    EXPECT_EQ(j["world"]["irRange"], 6.0);
    const Result bad = run(dir, kAnalyze + " task --experiment layered --world missing.json");
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.err.find("--world"), std::string::npos) << bad.err;
    // A profile by name, as evolve and replay take it: spec-v2's values, not the preset's calibrated world.
    const Result named = run(dir, kAnalyze + " task" + kShort + kSmall + " --world spec-v2 --json");
    ASSERT_NE(named.out, "") << named.err;
    const nlohmann::json n = nlohmann::json::parse(named.out);
    EXPECT_EQ(n["world"]["arenaWidth"], 100.0);
    EXPECT_EQ(n["world"]["haltSteps"], 0);
}

TEST(AnalyzeTaskCli, BadInputGetsOneLineAndExitTwo)
{
    const fs::path dir = scratch("task-bad");
    for (const std::string& args :
         {std::string(" task --experiment layered --trials 3"),
          std::string(" task --experiment layered --set world.nope=1"), std::string(" task --experiment nosuch"),
          std::string(" task --config missing.json"), std::string(" task --experiment layered --evolved missing.json"),
          std::string(" task --experiment layered --config x.json")}) {
        const Result r = run(dir, kAnalyze + args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.out;
        EXPECT_EQ(testing_support::lines(r.err).size(), 1u) << args << ": " << r.err;
    }
    EXPECT_NE(run(dir, kAnalyze + " task --experiment layered --trials 3").err.find("--trials 3"), std::string::npos);
}

TEST(AnalyzeTaskCli, FromJobBadInputGetsOneLineAndExitTwo)
{
    const fs::path dir = scratch("task-from-job-bad");
    // The committed calibrated merging job (E5's stages 0-2, then merging): errors come before any trial.
    const std::string job =
        (fs::path(LE_ASSETS_DIR).parent_path() / "docs/reproduction/calibrated/data/main/merging").string();
    const std::pair<std::string, std::string> cases[] = {
        {" task --from-job " + dir.string(), "not a finished job"},
        {" task --from-job " + job + " --stage 4", "--stage 4: expected 0..3"},
        {" task --from-job " + job + " --stage 0", "evolves no avoidance or learning layer"},
        {" task --from-job " + job + " --experiment layered", "drop --experiment"},
        {" task --experiment layered --stage 1", "--stage: only with --from-job"}};
    for (const auto& [args, message] : cases) {
        const Result r = run(dir, kAnalyze + args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.out;
        EXPECT_EQ(testing_support::lines(r.err).size(), 1u) << args << ": " << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    }
}

TEST(EvolveCheckCli, CheckOnlyPrintsTheCheckAndWritesNothing)
{
    const fs::path dir = scratch("evolve-check");
    const Result r = run(dir, kEvolve + kShort + " --check-only --check-trials 5 --threads 2 --out job");
    EXPECT_EQ(r.status, 1) << r.err;  // 5 trials cannot pass every criterion
    EXPECT_NE(r.out.find("criteria of SPEC 4.4"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "job"));
    const Result bad = run(dir, kEvolve + " --experiment layered --check-trials 5 --dry-run");
    EXPECT_EQ(bad.status, 2);
}

}  // namespace
