// tests/apps/mpi_cli_test.cpp: evolve under mpirun (2 and 3 ranks, oversubscribed) gives the files of the
// one-process run bit for bit, in both distributions; a dead rank fails the job fast and --resume finishes it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using testing_support::lines;
using testing_support::slurp;
using testing_support::withoutSeconds;
using Result = testing_support::ProcessResult;

fs::path scratch(const std::string& name) { return testing_support::freshFolder(TEST_SCRATCH, "mpi-" + name); }

Result run(const fs::path& cwd, const std::string& command) { return testing_support::runShell(cwd, command); }

const std::string kEvolve = EVOLVE_BIN;

// `mpirun -n RANKS` with more ranks than cores allowed, as root too (CI runs as root); `timeout` so a hang
// fails the test instead of blocking the suite. Shared-memory messages are copied through the shared segment
// rather than by cross-memory attach, which containers without ptrace rights refuse.
std::string mpirun(int ranks)
{
    std::string line =
        "timeout 120 " + std::string(MPIEXEC_BIN) + " --oversubscribe --mca btl_vader_single_copy_mechanism none";
    if (geteuid() == 0) line += " --allow-run-as-root";
    return line + " -n " + std::to_string(ranks) + " ";
}

// The tiny layered job of evolve_cli_test: 3 stages x 2 generations, 6 genomes, 2 short trials, small retests.
const std::string kTiny =
    " --experiment layered --generations 2 --population 6 --trials 2 --set stages.0.task.steps=40"
    " --set stages.1.task.steps=40 --set stages.2.task.steps=40 --set stages.0.retests.0.trials=5"
    " --set stages.1.retests.0.trials=5 --set stages.1.retests.1.trials=5 --set stages.2.retests.0.trials=5 --no-plot";

int occurrences(const std::string& text, const std::string& what)
{
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

// Every result file of `runs` runs in `b` equals `a`'s (generations.csv without its seconds column).
void expectSameResults(const fs::path& a, const fs::path& b, int runs)
{
    for (int r = 0; r < runs; ++r) {
        const std::string run = "run-00" + std::to_string(r);
        ASSERT_TRUE(fs::exists(b / run / "best.json")) << b / run;
        EXPECT_EQ(withoutSeconds(a / run / "generations.csv"), withoutSeconds(b / run / "generations.csv")) << b / run;
        for (const char* file : {"best.json", "stage-0-best.json", "stage-1-best.json", "layer-phototaxis.json",
                                 "layer-avoidance.json", "layer-learning.json"})
            EXPECT_EQ(slurp(a / run / file), slurp(b / run / file)) << b / run / file;
    }
    EXPECT_EQ(slurp(a / "summary.json"), slurp(b / "summary.json")) << b;
    EXPECT_EQ(slurp(a / "summary.csv"), slurp(b / "summary.csv")) << b;
}

TEST(MpiCli, TwoRanksSplittingEachGenerationGiveTheOneProcessFilesBitForBit)
{
    const fs::path dir = scratch("two-ranks");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 1 --threads 1 --out single --quiet").status, 0);
    const Result r = run(dir, mpirun(2) + kEvolve + kTiny + " --runs 1 --threads 1 --out ranks");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("2 MPI ranks x 1 threads, each generation over all ranks"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("6 genomes x 2 trials (6 batches)"), std::string::npos) << r.err;  // the traffic summary
    EXPECT_EQ(occurrences(r.out, "results: ranks"), 1) << r.out;                            // only rank 0 reports
    expectSameResults(dir / "single", dir / "ranks", 1);
    const nlohmann::json manifest = nlohmann::json::parse(slurp(dir / "ranks" / "manifest.json"));
    EXPECT_EQ(manifest["ranks"], 2);
    EXPECT_TRUE(manifest["endTime"].is_string());
}

TEST(MpiCli, ThreeRanksGiveTheSameFilesWithWholeRunsOrSplitGenerations)
{
    const fs::path dir = scratch("three-ranks");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 3 --threads 1 --out single --quiet").status, 0);
    const Result runs =
        run(dir, mpirun(3) + kEvolve + kTiny + " --runs 3 --threads 1 --out runs");  // auto: 3 runs >= 3 ranks
    ASSERT_EQ(runs.status, 0) << runs.err;
    EXPECT_NE(runs.err.find("whole runs per rank"), std::string::npos) << runs.err;
    expectSameResults(dir / "single", dir / "runs", 3);
    const Result genomes =
        run(dir, mpirun(3) + kEvolve + kTiny + " --runs 3 --threads 2 --distribute genomes --out genomes --quiet");
    ASSERT_EQ(genomes.status, 0) << genomes.err;
    expectSameResults(dir / "single", dir / "genomes", 3);
}

TEST(MpiCli, MoreRunsThanRanksAreDealtOutAndMatch)
{
    const fs::path dir = scratch("dealt");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 3 --threads 1 --out single --quiet").status, 0);
    const Result r = run(dir, mpirun(2) + kEvolve + kTiny + " --runs 3 --threads 1 --out ranks --quiet");  // 2 + 1 runs
    ASSERT_EQ(r.status, 0) << r.err;
    expectSameResults(dir / "single", dir / "ranks", 3);
}

TEST(MpiCli, ADeadRankFailsTheJobFastWithAMessageAndResumeFinishesIt)
{
    const fs::path dir = scratch("dead-rank");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 1 --threads 1 --out single --quiet").status, 0);
    // Rank 1 kills itself (SIGKILL) on the 5th batch: stage 1, generation 1.
    const Result dead =
        run(dir, mpirun(2) + kEvolve + kTiny + " --runs 1 --threads 1 --out cut --quiet --kill-rank-after-batches 1:5");
    EXPECT_NE(dead.status, 0);
    EXPECT_LT(dead.seconds, 60.0);  // failed, not hung (the timeout is 120 s)
    EXPECT_NE(dead.err.find("evolve: the MPI job is being ended from outside"), std::string::npos) << dead.err;
    EXPECT_NE(dead.err.find("--resume cut"), std::string::npos) << dead.err;
    EXPECT_FALSE(fs::exists(dir / "cut" / "summary.json"));
    const std::size_t rows = lines(slurp(dir / "cut" / "run-000" / "generations.csv")).size();
    EXPECT_GE(rows, 1u + 2);  // stage 0 was finished and checkpointed
    EXPECT_LT(rows, 1u + 6);
    const Result resumed = run(dir, mpirun(2) + kEvolve + " --resume cut --threads 1 --quiet --no-plot");
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    expectSameResults(dir / "single", dir / "cut", 1);
}

TEST(MpiCli, AStoppedRunLevelJobResumesOnAnotherRankCountAndMatches)
{
    const fs::path dir = scratch("stop-resume");
    ASSERT_EQ(run(dir, kEvolve + kTiny + " --runs 2 --threads 1 --out single --quiet").status, 0);
    // Whole runs on 2 ranks, each stopping after 2 generations; then 3 ranks split the remaining generations.
    const Result stopped =
        run(dir, mpirun(2) + kEvolve + kTiny + " --runs 2 --threads 1 --out cut --stop-after-generations 2");
    EXPECT_EQ(stopped.status, 3) << stopped.err;
    EXPECT_EQ(occurrences(stopped.err, "continue with --resume cut"), 1) << stopped.err;
    for (const char* run : {"run-000", "run-001"})
        EXPECT_EQ(lines(slurp(dir / "cut" / run / "generations.csv")).size(), 1u + 2) << run;
    const Result resumed = run(dir, mpirun(3) + kEvolve + " --resume cut --threads 1 --no-plot");
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("each generation over all ranks"), std::string::npos)
        << resumed.err;  // 2 runs < 3 ranks
    expectSameResults(dir / "single", dir / "cut", 2);
    const nlohmann::json manifest = nlohmann::json::parse(slurp(dir / "cut" / "manifest.json"));
    EXPECT_EQ(manifest["resumes"][0]["ranks"], 3);
}

TEST(MpiCli, BadInputUnderMpirunIsReportedOnceAndEveryRankExitsWithTwo)
{
    const fs::path dir = scratch("bad-input");
    const Result flag = run(dir, mpirun(2) + kEvolve + " --experiment layered --distribute ranks --out out");
    EXPECT_EQ(flag.status, 2);
    EXPECT_EQ(occurrences(flag.err, "evolve: --distribute ranks: expected auto, runs or genomes"), 1) << flag.err;
    // A setup error only rank 0 can see (the folder): the other ranks are let go, not left waiting.
    fs::create_directories(dir / "taken");
    std::ofstream(dir / "taken" / "notes.txt") << "keep";
    const Result taken = run(dir, mpirun(2) + kEvolve + kTiny + " --out taken");
    EXPECT_EQ(taken.status, 2);
    EXPECT_LT(taken.seconds, 60.0);
    EXPECT_EQ(occurrences(taken.err, "evolve: --out taken: folder exists and is not empty"), 1) << taken.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
