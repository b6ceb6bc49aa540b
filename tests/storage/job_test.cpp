// tests/storage/job_test.cpp: forking a job (storage/job.h forkRuns, evolve --fork-from).
#include "storage/job.h"

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "file_test_support.h"
#include "storage/atomic_file.h"
#include "storage/checkpoint_file.h"
#include "storage/output_folder.h"
#include "support/tiny_layered.h"

namespace storage {
namespace {

using namespace evolution;

namespace fs = std::filesystem;

// A small layered experiment with a merging stage (E6a's shape); `connections` makes it E6b's.
ExperimentConfig tinyMerging(bool connections)
{
    ExperimentConfig experiment =
        testing_support::tinyLayered(connections ? "tiny-merging-connections" : "tiny-merging",
                                     {.seed = 7,
                                      .runs = 2,
                                      .population = 8,
                                      .trials = 2,
                                      .generations = 2,
                                      .steps = 30,
                                      .learningSteps = 40,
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

// A generations.csv without its last column (seconds, the one value that differs between two runs).
std::string withoutSeconds(const fs::path& csv)
{
    std::istringstream in(readFile(csv.string()));
    std::string result;
    for (std::string line; std::getline(in, line);) result += line.substr(0, line.rfind(',')) + "\n";
    return result;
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
    const fs::path scratchDir = scratch("b-scratch");
    const std::vector<RunState> fromScratch = runFresh(e6b, scratchDir);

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
        // The rows taken over from SRC and the rows run after them: the same file as from scratch, times apart.
        const std::string run = "run-00" + std::to_string(r);
        EXPECT_EQ(withoutSeconds(forkedDir / run / "generations.csv"),
                  withoutSeconds(scratchDir / run / "generations.csv"))
            << run;
        EXPECT_EQ(x.completedGenerations, y.completedGenerations);
        EXPECT_EQ(x.evaluations, y.evaluations);
        ASSERT_EQ(x.finished.size(), 4u);
        for (std::size_t s = 0; s < 4; ++s) {
            EXPECT_EQ(x.finished[s].best, y.finished[s].best) << "stage " << s;
            EXPECT_EQ(x.finished[s].bestFitness, y.finished[s].bestFitness) << "stage " << s;
        }
        EXPECT_EQ(x.finished[3].retests[0].mean, y.finished[3].retests[0].mean);
        EXPECT_EQ(x.population, y.population);
    }
}

// SPEC A5 v3: the binary reading changes only the learning stage (L1 reads L3's output); a raw job's first two stages
// seed a binary job, which ends bit for bit where the binary job from scratch ends.
TEST(JobFork, ARawJobsStagesBeforeTheConditionalSeedABinaryJob)
{
    const ExperimentConfig raw = tinyMerging(false);
    ASSERT_EQ(raw.layoutOptions.conditionalReading, controller::ConditionalReading::Raw);
    ExperimentConfig binary = raw;
    binary.layoutOptions.conditionalReading = controller::ConditionalReading::Binary;
    EXPECT_EQ(sharedStages(raw, binary), 2);  // phototaxis (L1), avoidance (L1+L2); learning reads L3's output
    const fs::path a = scratch("reading-raw");
    const std::vector<RunState> rawStates = runFresh(raw, a);
    const std::vector<RunState> fromScratch = runFresh(binary, scratch("reading-binary"));
    const fs::path forkedDir = scratch("reading-fork");
    forkRuns(raw, a.string(), binary, 2, forkedDir.string());
    std::vector<RunState> loaded = loadOrStartRuns(binary, {}, forkedDir.string());
    ASSERT_TRUE(runJob(binary, forkedDir.string(), loaded, JobOptions{}));
    for (std::size_t r = 0; r < loaded.size(); ++r) {
        for (std::size_t s = 0; s < 4; ++s) {
            EXPECT_EQ(loaded[r].finished[s].best, fromScratch[r].finished[s].best) << "stage " << s;
            EXPECT_EQ(loaded[r].finished[s].bestFitness, fromScratch[r].finished[s].bestFitness) << "stage " << s;
        }
        EXPECT_EQ(loaded[r].population, fromScratch[r].population);
        // The stages before the learning one are the same under both readings.
        for (std::size_t s = 0; s < 2; ++s) EXPECT_EQ(rawStates[r].finished[s].best, fromScratch[r].finished[s].best);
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

// ---- a generation's writes do not grow with the run ------------------------------------------------

// One stage of many short generations: 4 genomes, 1 trial of 5 steps.
ExperimentConfig manyGenerations(int generations)
{
    ExperimentConfig experiment = testing_support::tinyLayered("many-generations",
                                                               {.seed = 3,
                                                                .runs = 1,
                                                                .population = 4,
                                                                .trials = 1,
                                                                .generations = generations,
                                                                .steps = 5,
                                                                .learningSteps = 5,
                                                                .retestTrials = 5});
    experiment.stages.resize(1);
    experiment.stages[0].retests.clear();
    return experiment;
}

// The run's files as they stand at the end of chosen generations (progress is called after the file reporters).
class FilesAt : public Reporter {
public:
    FilesAt(fs::path runDir, std::vector<std::int64_t> at) : m_runDir(std::move(runDir)), m_at(std::move(at)) {}
    void onGenerationEnd(const RunState& state, const GenerationStats&) override
    {
        for (const std::int64_t g : m_at) {
            if (state.completedGenerations != g) continue;
            checkpoints.push_back(readFile((m_runDir / "checkpoint.json").string()));
            csvs.push_back(readFile((m_runDir / "generations.csv").string()));
        }
    }
    std::vector<std::string> checkpoints, csvs;

private:
    fs::path m_runDir;
    std::vector<std::int64_t> m_at;
};

std::size_t lineCount(const std::string& text)
{
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(JobFiles, TheCheckpointDoesNotGrowWithTheGenerationsAndGenerationsCsvOnlyGrowsByAppends)
{
    const ExperimentConfig experiment = manyGenerations(400);
    const fs::path dir = scratch("many-generations");
    std::vector<RunState> states = loadOrStartRuns(experiment, {}, dir.string());
    FilesAt files(dir / "run-000", {10, 390});
    JobOptions options;
    options.progress = &files;
    ASSERT_TRUE(runJob(experiment, dir.string(), states, options));
    ASSERT_EQ(files.checkpoints.size(), 2u);
    // 380 generations later the checkpoint holds the same kind of state: 4 genomes, the latest best, counters.
    // (The numbers' digits vary a little; a row per generation would have added about 380 x 400 bytes.)
    EXPECT_LE(files.checkpoints[1].size(), files.checkpoints[0].size() + files.checkpoints[0].size() / 20)
        << files.checkpoints[0].size() << " bytes at generation 10, " << files.checkpoints[1].size() << " at 390";
    EXPECT_EQ(files.checkpoints[1].find("\"history\""), std::string::npos);
    // One row a generation, each appended after the ones before: the early file is the late one's beginning.
    EXPECT_EQ(lineCount(files.csvs[0]), 1u + 10u);
    EXPECT_EQ(lineCount(files.csvs[1]), 1u + 390u);
    EXPECT_EQ(files.csvs[1].compare(0, files.csvs[0].size(), files.csvs[0]), 0);
}

TEST(JobFiles, AResumedRunCutsGenerationsCsvBackToTheRowsItsCheckpointRecords)
{
    const ExperimentConfig experiment = manyGenerations(12);
    const fs::path reference = scratch("cut-reference");
    runFresh(experiment, reference);
    const fs::path dir = scratch("cut");
    std::vector<RunState> states = loadOrStartRuns(experiment, {}, dir.string());
    JobOptions stopAfter5;
    stopAfter5.stopAfterGenerations = 5;
    ASSERT_FALSE(runJob(experiment, dir.string(), states, stopAfter5));
    // As a job killed after writing the next rows but before its checkpoint: one whole row and part of one.
    const fs::path csv = dir / "run-000" / "generations.csv";
    const std::string rows = readFile(csv.string());
    ASSERT_EQ(lineCount(rows), 1u + 5u);
    const std::string lastRow = rows.substr(rows.rfind('\n', rows.size() - 2) + 1);
    writeFileAtomic(csv.string(), rows + lastRow + lastRow.substr(0, 7));
    states = loadOrStartRuns(experiment, {}, dir.string());
    ASSERT_EQ(states[0].completedGenerations, 5);
    ASSERT_TRUE(runJob(experiment, dir.string(), states, JobOptions{}));
    EXPECT_EQ(withoutSeconds(csv), withoutSeconds(reference / "run-000" / "generations.csv"));
}

TEST(JobFiles, AGenerationsCsvThatCannotBeContinuedIsRefusedNamingIt)
{
    const ExperimentConfig experiment = manyGenerations(12);
    const fs::path dir = scratch("refuse-csv");
    std::vector<RunState> states = loadOrStartRuns(experiment, {}, dir.string());
    JobOptions stopAfter5;
    stopAfter5.stopAfterGenerations = 5;
    ASSERT_FALSE(runJob(experiment, dir.string(), states, stopAfter5));
    const std::string csv = (dir / "run-000" / "generations.csv").string();
    const std::string rows = readFile(csv);
    const auto resumeError = [&] {
        std::vector<RunState> resumed = loadOrStartRuns(experiment, {}, dir.string());
        return storage_test::errorOf([&] { runJob(experiment, dir.string(), resumed, JobOptions{}); });
    };
    // Fewer rows than the checkpoint records: rows were lost, and appending would leave a gap.
    writeFileAtomic(csv, rows.substr(0, rows.rfind('\n', rows.size() - 2) + 1));
    EXPECT_EQ(resumeError(),
              csv +
                  ": holds 4 complete rows, expected at least 5 (the generations its run's checkpoint "
                  "records); the run cannot be continued");
    // Another header (a file of another version): rows of this one would not fit under it.
    writeFileAtomic(csv, "run,stage,generation,best\n" + rows.substr(rows.find('\n') + 1));
    EXPECT_EQ(
        resumeError().rfind(
            csv + ": the first line is not this version's generations.csv header, got 'run,stage,generation,best'", 0),
        0u);
    fs::remove(csv);
    EXPECT_EQ(resumeError(), "cannot read " + csv + ": No such file or directory");
    // Nothing was written: the checkpoint still says 5.
    EXPECT_EQ(loadOrStartRuns(experiment, {}, dir.string())[0].completedGenerations, 5);
}

TEST(JobFiles, ACheckpointWhoseRunSeedContradictsTheManifestIsRefused)
{
    // Before, a checkpoint edited to another run seed, its checksum recomputed, resumed a different run.
    const ExperimentConfig experiment = manyGenerations(12);
    const fs::path dir = scratch("other-seed");
    std::vector<RunState> states = loadOrStartRuns(experiment, {}, dir.string());
    JobOptions stopAfter5;
    stopAfter5.stopAfterGenerations = 5;
    ASSERT_FALSE(runJob(experiment, dir.string(), states, stopAfter5));
    const std::string checkpoint = (dir / "run-000" / "checkpoint.json").string();
    RunState edited = loadCheckpoint(checkpoint, experiment);
    edited.seed += 1;
    saveCheckpoint(checkpoint, edited, experiment);  // a valid file, checksum and all
    const std::uint64_t expected = runSeed(experiment.seed, 0);
    EXPECT_EQ(storage_test::errorOf([&] { loadOrStartRuns(experiment, {}, dir.string()); }),
              checkpoint + ": state.seed = " + std::to_string(expected + 1) + ": expected " + std::to_string(expected) +
                  ", run 0's seed from the experiment's seed " + std::to_string(experiment.seed) + " in manifest.json");
}

}  // namespace
}  // namespace storage
