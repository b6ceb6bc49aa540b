// tests/evolution/job_test.cpp: forking a job (evolution/job.h forkRuns, evolve --fork-from).
#include "evolution/job.h"

#include <cstring>
#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"

namespace evolution {
namespace {

namespace fs = std::filesystem;

// A small layered experiment with a merging stage (E6a's shape); `connections` makes it E6b's.
ExperimentConfig tinyMerging(bool connections)
{
    ExperimentConfig experiment;
    experiment.name = connections ? "tiny-merging-connections" : "tiny-merging";
    experiment.seed = 7;
    experiment.runs = 2;
    experiment.ga.population = 8;
    experiment.ga.elites = 2;
    experiment.ga.trials = 2;
    StageConfig photo;
    photo.name = "phototaxis";
    photo.controller = "L1";
    photo.task = defaultTask(TaskKind::Phototaxis, 0);
    photo.task.steps = 30;
    photo.generations = 2;
    StageConfig avoid = photo;
    avoid.name = "avoidance";
    avoid.controller = "L1+L2";
    avoid.task.obstacles = 10;
    avoid.inherit = Inherit::Best;
    avoid.frozen = {"phototaxis"};
    StageConfig learn;
    learn.name = "learning";
    learn.controller = "L1+L2+L3";
    learn.task = defaultTask(TaskKind::Learning, 10);
    learn.task.steps = 40;
    learn.generations = 2;
    learn.inherit = Inherit::Best;
    learn.frozen = {"phototaxis", "avoidance"};
    Retest retest;
    retest.name = "learning";
    retest.task = learn.task;
    retest.trials = 5;
    learn.retests.push_back(retest);
    StageConfig merge = learn;
    merge.name = "merging";
    merge.frozen.clear();
    merge.connectionLayers = connections;
    experiment.stages = {photo, avoid, learn, merge};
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
} // namespace evolution
