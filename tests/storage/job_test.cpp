// tests/storage/job_test.cpp: forking a job (storage/job.h forkRuns, evolve --fork-from).
#include "storage/job.h"

#include <cstring>
#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "support/tiny_layered.h"

namespace storage {
namespace {

using namespace evolution;

namespace fs = std::filesystem;

// A small layered experiment with a merging stage (E6a's shape); `connections` makes it E6b's.
ExperimentConfig tinyMerging(bool connections)
{
    ExperimentConfig experiment = testing_support::tinyLayered(
        connections ? "tiny-merging-connections" : "tiny-merging",
        {.seed = 7, .runs = 2, .population = 8, .trials = 2, .generations = 2, .steps = 30, .learningSteps = 40,
         .retestTrials = 5});
    StageConfig merge = experiment.stages.back();
    merge.name = "merging";
    merge.frozen.clear();
    merge.connectionLayers = connections;
    experiment.stages.push_back(merge);
    return experiment;
}

fs::path scratch(const std::string& name)
{
    const fs::path dir = fs::temp_directory_path() / ("le-job-test-" + std::to_string(getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::vector<RunState> runFresh(const ExperimentConfig& experiment, const fs::path& dir)
{
    std::vector<RunState> states = loadOrStartRuns(experiment, {}, dir.string());
    EXPECT_TRUE(runJob(experiment, dir.string(), states, JobOptions{}));
    return states;
}

TEST(JobFork, SharedStagesStopAtTheFirstDifference)
{
    EXPECT_EQ(sharedStages(tinyMerging(false), tinyMerging(true)), 3);
    EXPECT_EQ(sharedStages(tinyMerging(false), tinyMerging(false)), 4);
    ExperimentConfig other = tinyMerging(true);
    other.seed = 8;
    EXPECT_EQ(sharedStages(tinyMerging(false), other), 0);
}

TEST(JobFork, ForkedRunsEndBitForBitWhereARunFromScratchEnds)
{
    const ExperimentConfig e6a = tinyMerging(false);
    const ExperimentConfig e6b = tinyMerging(true);
    const fs::path a = scratch("a");
    runFresh(e6a, a);
    const std::vector<RunState> fromScratch = runFresh(e6b, scratch("b-scratch"));

    const fs::path forkedDir = scratch("b-fork");
    std::vector<RunState> forked = forkRuns(e6a, a.string(), e6b, 3, forkedDir.string());
    ASSERT_EQ(forked.size(), 2u);
    EXPECT_EQ(forked[0].stage, 3);
    EXPECT_TRUE(fs::exists(forkedDir / "run-001" / "stage-2-best.json"));
    // runJob picks the forked checkpoints up, as evolve does.
    std::vector<RunState> loaded = loadOrStartRuns(e6b, {}, forkedDir.string());
    ASSERT_TRUE(runJob(e6b, forkedDir.string(), loaded, JobOptions{}));
    for (std::size_t r = 0; r < loaded.size(); ++r) {
        const RunState& x = loaded[r];
        const RunState& y = fromScratch[r];
        ASSERT_EQ(x.history.size(), y.history.size()) << "run " << r;
        for (std::size_t i = 0; i < x.history.size(); ++i) {
            EXPECT_EQ(0, std::memcmp(&x.history[i].best, &y.history[i].best, sizeof(double))) << "row " << i;
            EXPECT_EQ(0, std::memcmp(&x.history[i].mean, &y.history[i].mean, sizeof(double))) << "row " << i;
            EXPECT_EQ(x.history[i].meanConnections, y.history[i].meanConnections) << "row " << i;
            EXPECT_EQ(x.history[i].evaluations, y.history[i].evaluations) << "row " << i;
        }
        ASSERT_EQ(x.finished.size(), 4u);
        for (std::size_t s = 0; s < 4; ++s) {
            EXPECT_EQ(x.finished[s].best, y.finished[s].best) << "stage " << s;
            EXPECT_EQ(x.finished[s].bestFitness, y.finished[s].bestFitness) << "stage " << s;
        }
        EXPECT_EQ(x.finished[3].retests[0].mean, y.finished[3].retests[0].mean);
        EXPECT_EQ(x.population, y.population);
    }
}

TEST(JobFork, RefusesMoreStagesThanShared)
{
    const ExperimentConfig e6a = tinyMerging(false);
    const fs::path a = scratch("refuse");
    runFresh(e6a, a);
    EXPECT_THROW(forkRuns(e6a, a.string(), tinyMerging(true), 4, scratch("refuse-b").string()), common::Error);
    EXPECT_THROW(forkRuns(e6a, a.string(), tinyMerging(true), 0, scratch("refuse-c").string()), common::Error);
}

} // namespace
} // namespace storage
