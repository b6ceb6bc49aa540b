// tests/apps/study_cli_test.cpp: `study run` as processes on a tiny plan of 2 conditions × 3 runs: the study folder,
// every job bit for bit what `evolve` with the same flags writes, a SIGKILL mid-study resumed to the same files as an
// uninterrupted study, --dry-run's jobs and cost (nothing written), refused plans (nothing written), `study status`.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/job_folder.h"
#include "support/process.h"

namespace {

namespace fs = std::filesystem;
using testing_support::runShell;
using testing_support::slurp;
using testing_support::spit;

const char* kPlan = R"({
  "format": "layered-evolution-study", "version": 1,
  "name": "tiny", "description": "2 conditions x 3 runs", "runs": 3, "seed": 5, "control": "E1",
  "conditions": [
    {"label": "E1", "experiment": "monolithic", "set": ["ga.population=10"]},
    {"label": "E5 mean", "experiment": "layered", "set": ["ga.population=10", "ga.aggregation=\"mean\""]}
  ]
})";

// Few generations and short re-tests for every job (study run's flags, recorded in study.json).
const std::string kScale = " --generations 4 --retest-trials 5 --no-plot --no-report";

fs::path scratch(const std::string& name)
{
    const fs::path dir = testing_support::freshFolder(TEST_SCRATCH, "study-" + name);
    spit(dir / "plan.json", kPlan);
    return dir;
}

std::string study(const std::string& args) { return std::string("'") + STUDY_BIN + "' " + args; }

int rowsIn(const fs::path& job)
{
    int rows = 0;
    for (const char* run : {"run-000", "run-001", "run-002"})
        rows += std::max(0, static_cast<int>(testing_support::lines(slurp(job / run / "generations.csv")).size()) - 1);
    return rows;
}

void expectSameStudy(const fs::path& reference, const fs::path& other)
{
    EXPECT_EQ(slurp(reference / "study.json"), slurp(other / "study.json"));
    for (const char* job : {"E1", "E5_mean"}) {
        SCOPED_TRACE(job);
        testing_support::expectSameFiles(reference / job, other / job);
    }
}

TEST(StudyCli, RunsEveryJobIntoAStudyFolderAsEvolveWould)
{
    const fs::path dir = scratch("run");
    const auto result = runShell(dir, study("run plan.json --out out --jobs 2 --quiet" + kScale));
    ASSERT_EQ(result.status, 0) << result.err;
    EXPECT_NE(result.err.find("2 of 2 jobs complete"), std::string::npos) << result.err;
    const nlohmann::json recorded = nlohmann::json::parse(slurp(dir / "out" / "study.json"));
    EXPECT_EQ(recorded["control"], "E1");
    ASSERT_EQ(recorded["jobs"].size(), 2u);
    EXPECT_EQ(recorded["jobs"][1]["label"], "E5 mean");
    EXPECT_EQ(recorded["jobs"][1]["folder"], "E5_mean");
    EXPECT_EQ(recorded["jobs"][1]["sets"], nlohmann::json({"ga.population=10", "ga.aggregation=\"mean\""}));
    EXPECT_EQ(rowsIn(dir / "out" / "E1"), 12);  // 3 runs × 1 stage × 4 generations

    // The same flags to evolve itself: the same job folder, file for file (times masked).
    std::string flags;
    for (const nlohmann::json& flag : recorded["jobs"][1]["flags"]) flags += " '" + flag.get<std::string>() + "'";
    const auto evolve = runShell(
        dir, std::string("'") + EVOLVE_BIN + "'" + flags + " --out alone --threads 1 --quiet --no-plot --no-report");
    ASSERT_EQ(evolve.status, 0) << evolve.err;
    testing_support::expectSameFiles(dir / "alone", dir / "out" / "E5_mean");

    const std::string recordedText = slurp(dir / "out" / "study.json");
    // Run again: every job complete, kept; status says so.
    const auto again = runShell(dir, study("run plan.json --out out --quiet" + kScale));
    EXPECT_EQ(again.status, 0) << again.err;
    EXPECT_NE(again.err.find("2 of 2 jobs complete, kept"), std::string::npos) << again.err;
    const auto status = runShell(dir, study("status out"));
    EXPECT_EQ(status.status, 0) << status.err;
    EXPECT_NE(status.out.find("2 done, 0 started, 0 not started, of 2"), std::string::npos) << status.out;

    // Another plan into the same folder is refused, and the folder kept.
    spit(dir / "other.json", std::string(kPlan).replace(std::string(kPlan).find("\"seed\": 5"), 9, "\"seed\": 6"));
    const auto other = runShell(dir, study("run other.json --out out" + kScale));
    EXPECT_EQ(other.status, 2);
    EXPECT_NE(other.err.find("holds another study"), std::string::npos) << other.err;
    EXPECT_EQ(slurp(dir / "out" / "study.json"), recordedText) << "study.json untouched";
}

TEST(StudyCli, KilledMidStudyAndResumedEndsLikeAnUninterruptedStudy)
{
    const fs::path dir = scratch("kill");
    const auto reference = runShell(dir, study("run plan.json --out reference --jobs 2 --quiet" + kScale));
    ASSERT_EQ(reference.status, 0) << reference.err;

    std::vector<std::string> args{"run", "plan.json", "--out",         "killed", "--jobs",
                                  "2",   "--quiet",   "--generations", "4",      "--retest-trials",
                                  "5",   "--no-plot", "--no-report"};
    const pid_t pid = testing_support::startProcess(dir, STUDY_BIN, args, dir / "killed.err");
    // SIGKILL once the layered job has written a generation but not all (12 of its 36).
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    bool mid = false;
    while (std::chrono::steady_clock::now() < until) {
        const int rows = rowsIn(dir / "killed" / "E5_mean");
        if (rows >= 2) {
            mid = rows < 36;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << slurp(dir / "killed.err");
    EXPECT_TRUE(mid) << "the study ended before it was killed";
    EXPECT_FALSE(fs::exists(dir / "killed" / "E5_mean" / "summary.json"));
    // The jobs died with the study (their parent-death signal): their folder locks are free at once.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));

    const auto resumed = runShell(dir, study("run --resume killed --quiet"));
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("resuming \"E5 mean\""), std::string::npos) << resumed.err;
    expectSameStudy(dir / "reference", dir / "killed");
}

TEST(StudyCli, InterruptedByCtrlCStopsEveryJobResumably)
{
    const fs::path dir = scratch("interrupt");
    std::vector<std::string> args{"run", "plan.json", "--out",         "out", "--jobs",
                                  "2",   "--quiet",   "--generations", "30",  "--retest-trials",
                                  "5",   "--no-plot", "--no-report"};
    const pid_t pid = testing_support::startProcess(dir, STUDY_BIN, args, dir / "err");
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < until && rowsIn(dir / "out" / "E5_mean") < 2)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ::kill(pid, SIGINT);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << slurp(dir / "err");
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT) << slurp(dir / "err");
    EXPECT_NE(slurp(dir / "err").find("continue with `study run --resume out`"), std::string::npos);
    const auto st = runShell(dir, study("status out"));
    EXPECT_NE(st.out.find("started  E5 mean"), std::string::npos) << st.out;
}

TEST(StudyCli, DryRunListsEveryJobAndTheCostAndWritesNothing)
{
    const fs::path dir = scratch("dry");
    spit(dir / "grid.json", R"({"format": "layered-evolution-study", "version": 1, "name": "g",
      "conditions": [{"label": "E1", "experiment": "monolithic"}],
      "grid": {"ga.trials": ["5", "10"], "ga.aggregation": ["\"mean\"", "\"min\""]}})");
    const auto result = runShell(dir, study("run grid.json --out out --dry-run"));
    ASSERT_EQ(result.status, 0) << result.err;
    // The grid's keys in sorted order (the JSON reader's), the last fastest.
    for (const char* text : {"study \"g\": 4 jobs", "E1 aggregation=mean trials=5", "E1 aggregation=min trials=10",
                             "folder E1_aggregation_min_trials_10", "sets ga.aggregation=\"min\" ga.trials=10",
                             "runs 10  generations ", "cost: ", "bench figure"})
        EXPECT_NE(result.out.find(text), std::string::npos) << text << "\n" << result.out;
    EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(StudyCli, RefusesABadPlanBeforeAnythingIsWritten)
{
    const fs::path dir = scratch("refused");
    const auto refused = [&](const std::string& plan) {
        spit(dir / "bad.json", plan);
        const auto result = runShell(dir, study("run bad.json --out out"));
        EXPECT_EQ(result.status, 2) << plan;
        EXPECT_FALSE(fs::exists(dir / "out")) << plan;
        EXPECT_EQ(testing_support::lines(result.err).size(), 1u) << result.err;
        return result.err;
    };
    const std::string head = R"({"format": "layered-evolution-study", "version": 1, "name": "b", )";
    EXPECT_NE(
        refused(head + R"("conditions": [{"label": "A", "experiment": "monolithic", "set": ["ga.mutationRat=0.1"]}]})")
            .find("study: bad.json: job \"A\": --set ga.mutationRat: no such key"),
        std::string::npos);
    EXPECT_NE(
        refused(head + R"("conditions": [{"label": "A", "experiment": "monolithic", "set": ["ga.population=-4"]}]})")
            .find("bad.json: job \"A\": "),
        std::string::npos);
    EXPECT_NE(refused(head + R"("conditions": [{"label": "A", "experiment": "monolithc"}]})")
                  .find("bad.json: conditions[0].experiment: expected a preset name"),
              std::string::npos);
    EXPECT_NE(refused(head + R"("conditions": [{"label": "A", "experiment": "no/such.json"}]})")
                  .find("bad.json: job \"A\": --config"),
              std::string::npos);
    EXPECT_NE(refused(head + R"("conditions": [{"label": "A", "experiment": "monolithic"},
                                               {"label": "A", "experiment": "layered"}]})")
                  .find("bad.json: conditions[1].label: \"A\" twice"),
              std::string::npos);
    EXPECT_NE(
        refused(head + R"("conditions": [{"label": "A", "experiment": "monolithic"}], "grid": {"ga.trials": []}})")
            .find("bad.json: grid.ga.trials: expected at least one value"),
        std::string::npos);
}

}  // namespace
