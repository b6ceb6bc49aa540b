// tests/storage/checkpoint_file_test.cpp: checkpoints: bitwise round trips, checksum, foreign configs, resumable states.
#include "storage/checkpoint_file.h"

#include <memory>

#include <gtest/gtest.h>

#include "evolution/evaluator.h"
#include "evolution/stage_plan.h"
#include "file_test_support.h"
#include "storage/json_text.h"
#include "storage/manifest.h"

namespace {

using namespace storage_test;

// ---- checkpoints ---------------------------------------------------------------------------------

evolution::StageResult randomStageResult(const ExperimentConfig& e, int stage, common::Rng& rng)
{
    evolution::StageResult s;
    s.stage = stage;
    s.best = randomGenome(evolution::planStage(e, stage).layout, rng);
    s.bestFitness = randomFinite(rng);
    s.finalMean = rng.uniform(-3.0, 3.0);
    for (int i = 0; i < 5; ++i) {
        evolution::TrialResult t;
        t.fitness = randomFinite(rng);
        t.meanDistance = randomFinite(rng);
        t.rightTouches = static_cast<int>(rng.below(9));
        t.target = i % 2 == 0 ? sim::LightId::B : sim::LightId::A;
        s.bestTrials.push_back(t);
        s.bestTrialSeeds.push_back(rng.nextU64());
    }
    s.generations = 100;
    s.retests.push_back(
        {{randomFinite(rng), randomFinite(rng), randomFinite(rng), randomFinite(rng), randomFinite(rng), 500},
         "learning"});  // the TrialScore (mean, worstOf5Mean, ..., trials), then the name
    return s;
}

evolution::RunState randomState(const ExperimentConfig& e, common::Rng& rng)
{
    evolution::RunState state;
    state.run = 7;
    state.seed = std::numeric_limits<std::uint64_t>::max() - 2;
    state.stage = 3;
    state.generation = 42;
    state.stopStreak = 2;
    state.evaluations = 123456789012345;
    for (int i = 0; i < 30; ++i) state.population.push_back(randomGenome(evolution::planStage(e, 3).layout, rng));
    state.current = randomStageResult(e, 3, rng);
    for (int s = 0; s < 3; ++s) state.finished.push_back(randomStageResult(e, s, rng));
    state.completedGenerations = 3 * 100 + 42;  // the finished stages' generations, then this stage's
    return state;
}

void expectSameStageResult(const evolution::StageResult& a, const evolution::StageResult& b)
{
    EXPECT_EQ(a.stage, b.stage);
    expectSameGenome(a.best, b.best);
    EXPECT_SAME(a.bestFitness, b.bestFitness);
    EXPECT_SAME(a.finalMean, b.finalMean);
    ASSERT_EQ(a.bestTrials.size(), b.bestTrials.size());
    for (std::size_t i = 0; i < a.bestTrials.size(); ++i) {
        EXPECT_SAME(a.bestTrials[i].fitness, b.bestTrials[i].fitness);
        EXPECT_SAME(a.bestTrials[i].meanDistance, b.bestTrials[i].meanDistance);
        EXPECT_EQ(a.bestTrials[i].rightTouches, b.bestTrials[i].rightTouches);
        EXPECT_EQ(a.bestTrials[i].target, b.bestTrials[i].target);
    }
    EXPECT_EQ(a.bestTrialSeeds, b.bestTrialSeeds);
    EXPECT_EQ(a.generations, b.generations);
    ASSERT_EQ(a.retests.size(), b.retests.size());
    for (std::size_t i = 0; i < a.retests.size(); ++i) {
        EXPECT_EQ(a.retests[i].name, b.retests[i].name);
        EXPECT_SAME(a.retests[i].mean, b.retests[i].mean);
        EXPECT_SAME(a.retests[i].worstOf5Mean, b.retests[i].worstOf5Mean);
        EXPECT_SAME(a.retests[i].meanDistance, b.retests[i].meanDistance);
        EXPECT_SAME(a.retests[i].meanRightTouches, b.retests[i].meanRightTouches);
        EXPECT_SAME(a.retests[i].meanWrongTouches, b.retests[i].meanWrongTouches);
        EXPECT_EQ(a.retests[i].trials, b.retests[i].trials);
    }
}

void expectSameState(const evolution::RunState& a, const evolution::RunState& b)
{
    EXPECT_EQ(a.run, b.run);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.stage, b.stage);
    EXPECT_EQ(a.generation, b.generation);
    EXPECT_EQ(a.stopStreak, b.stopStreak);
    EXPECT_EQ(a.evaluations, b.evaluations);
    ASSERT_EQ(a.population.size(), b.population.size());
    for (std::size_t i = 0; i < a.population.size(); ++i) expectSameGenome(a.population[i], b.population[i]);
    ASSERT_EQ(a.current.has_value(), b.current.has_value());
    if (a.current) expectSameStageResult(*a.current, *b.current);
    ASSERT_EQ(a.finished.size(), b.finished.size());
    for (std::size_t i = 0; i < a.finished.size(); ++i) expectSameStageResult(a.finished[i], b.finished[i]);
    EXPECT_EQ(a.completedGenerations, b.completedGenerations);
}

class CheckpointJson : public ::testing::Test {
protected:
    void SetUp() override
    {
        m_path = tempPath("checkpoint-" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    }
    void TearDown() override { std::filesystem::remove(m_path); }

    ExperimentConfig m_experiment =
        storage::parseExperiment(storage::presetJson("merging-connections"), "merging-connections");
    common::Rng m_rng{99};
    std::string m_path;
};

TEST_F(CheckpointJson, RoundTripsBitwise)
{
    const evolution::RunState state = randomState(m_experiment, m_rng);
    storage::saveCheckpoint(m_path, state, m_experiment);
    const evolution::RunState back = storage::loadCheckpoint(m_path, m_experiment);
    expectSameState(state, back);
    EXPECT_EQ(storage::checkpointToJson(back, m_experiment), storage::checkpointToJson(state, m_experiment));
}

TEST_F(CheckpointJson, FreshStateRoundTrips)
{
    evolution::RunState state;
    state.seed = 5;
    storage::saveCheckpoint(m_path, state, m_experiment);
    const evolution::RunState back = storage::loadCheckpoint(m_path, m_experiment);
    expectSameState(state, back);
    EXPECT_FALSE(back.current.has_value());
}

TEST_F(CheckpointJson, FlippedDigitIsRefusedByTheChecksum)
{
    storage::saveCheckpoint(m_path, randomState(m_experiment, m_rng), m_experiment);
    std::string text = storage::readFile(m_path);
    const std::size_t state = text.find("\"state\"");
    ASSERT_NE(state, std::string::npos);
    const std::size_t weight = text.find("\"weight\":", state);
    ASSERT_NE(weight, std::string::npos);
    const std::size_t digit = text.find_first_of("0123456789", weight);
    // Up one (9 down to 8): never a leading zero, so the text stays valid JSON.
    text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
    storage::writeFileAtomic(m_path, text);
    EXPECT_EQ(errorOf([&] { storage::loadCheckpoint(m_path, m_experiment); }),
              m_path + ": checksum mismatch: the checkpoint is corrupted; it was not used");
}

TEST_F(CheckpointJson, TruncatedFileIsRefused)
{
    storage::saveCheckpoint(m_path, randomState(m_experiment, m_rng), m_experiment);
    const std::string text = storage::readFile(m_path);
    storage::writeFileAtomic(m_path, text.substr(0, text.size() / 2));
    const std::string error = errorOf([&] { storage::loadCheckpoint(m_path, m_experiment); });
    EXPECT_EQ(error.rfind(m_path + ": not valid JSON (truncated or corrupted?) at byte ", 0), 0u) << error;
}

TEST_F(CheckpointJson, AnotherExperimentIsRefused)
{
    storage::saveCheckpoint(m_path, randomState(m_experiment, m_rng), m_experiment);
    ExperimentConfig other = m_experiment;
    other.ga.mutationRate = 0.02;
    EXPECT_EQ(errorOf([&] { storage::loadCheckpoint(m_path, other); }),
              m_path + ": written for a different experiment configuration");
}

TEST_F(CheckpointJson, UnknownVersionIsRefused)
{
    json j = storage::checkpointToJson(randomState(m_experiment, m_rng), m_experiment);
    j["version"] = 3;
    EXPECT_EQ(errorOf([&] { storage::checkpointFromJson(j, m_experiment, "ck.json"); }),
              "ck.json: version: unsupported version 3; this build reads versions 1 to 2");
    j = storage::checkpointToJson(randomState(m_experiment, m_rng), m_experiment);
    j["format"] = "layered-evolution-controller";
    EXPECT_EQ(errorOf([&] { storage::checkpointFromJson(j, m_experiment, "ck.json"); }),
              "ck.json: this is a controller file; expected a checkpoint");
}

TEST_F(CheckpointJson, HeaderHoldsHexHashes)
{
    const json j = storage::checkpointToJson(evolution::RunState{}, m_experiment);
    // The label is left out of the hash (docs/DECISIONS.md, "World profiles").
    nlohmann::json experimentWithoutProfile = storage::toJson(m_experiment);
    experimentWithoutProfile.erase("worldProfile");
    // And with the obstacle count every world section held before it was the task's alone.
    experimentWithoutProfile["world"]["obstacleCount"] = 10;
    // And without the stages' initialGateBias while it is null (it did not exist before).
    for (auto& stage : experimentWithoutProfile["stages"]) stage.erase("initialGateBias");
    char expected[17];
    std::snprintf(expected, sizeof expected, "%016llx",
                  static_cast<unsigned long long>(storage::fnv1a64(experimentWithoutProfile.dump())));
    EXPECT_EQ(j["experimentHash"], std::string(expected));
    std::snprintf(expected, sizeof expected, "%016llx",
                  static_cast<unsigned long long>(storage::fnv1a64(j["state"].dump())));
    EXPECT_EQ(j["checksum"], std::string(expected));
    EXPECT_EQ(j["format"], "layered-evolution-checkpoint");
    EXPECT_EQ(j["version"], storage::kCheckpointFormatVersion);
}

class ResumableCheckpoint : public ::testing::Test {
protected:
    std::string errorFor(const evolution::RunState& state) const
    {
        return errorOf([&] {
            storage::checkpointFromJson(storage::checkpointToJson(state, m_experiment), m_experiment, "ck.json");
        });
    }

    ExperimentConfig m_experiment =
        storage::parseExperiment(storage::presetJson("merging-connections"), "merging-connections");
    common::Rng m_rng{5};
};

TEST_F(ResumableCheckpoint, AConsistentStateIsAccepted) { EXPECT_EQ(errorFor(randomState(m_experiment, m_rng)), ""); }

TEST_F(ResumableCheckpoint, FinishedStagesMustBeTheEarlierOnesInOrder)
{
    evolution::RunState state = randomState(m_experiment, m_rng);
    state.finished.pop_back();
    EXPECT_EQ(errorFor(state),
              "ck.json: state.finished: expected 3 entries (one per stage before state.stage 3), got 2");
    state = randomState(m_experiment, m_rng);
    state.stage = 1;  // the population is still stage 3's: the stage's layout is checked first
    state.finished.resize(1);
    state.current.reset();
    state.population.clear();
    state.generation = 0;
    state.completedGenerations = 100;
    EXPECT_EQ(errorFor(state), "");
    state.finished[0] = randomState(m_experiment, m_rng).finished[1];
    EXPECT_EQ(errorFor(state), "ck.json: state.finished[0].stage: expected 0, got 1");
}

TEST_F(ResumableCheckpoint, APopulationOfTheWrongSizeIsRefused)
{
    evolution::RunState state = randomState(m_experiment, m_rng);
    state.population.pop_back();
    EXPECT_EQ(errorFor(state), "ck.json: state.population: expected 30 genomes (ga.population), got 29");
    state.population.clear();
    EXPECT_EQ(errorFor(state), "ck.json: state.population: expected 30 genomes (ga.population), got 0");
}

TEST_F(ResumableCheckpoint, CurrentAndGenerationMustAgree)
{
    evolution::RunState state = randomState(m_experiment, m_rng);
    state.current.reset();
    EXPECT_EQ(errorFor(state), "ck.json: state.current: missing after generation 41");
    state = randomState(m_experiment, m_rng);
    state.generation = 100;
    EXPECT_EQ(errorFor(state), "ck.json: state.generation: expected 0..99 (stage 3 has 100 generations), got 100");
}

TEST_F(ResumableCheckpoint, ACountOfGenerationsThatDoesNotAddUpIsRefused)
{
    // generations.csv is cut back to this count on resume: a wrong one would cut off or keep rows.
    evolution::RunState state = randomState(m_experiment, m_rng);
    state.completedGenerations = 341;
    EXPECT_EQ(errorFor(state),
              "ck.json: state.completedGenerations: expected 342 (the finished stages' generations "
              "plus state.generation), got 341");
}

TEST_F(CheckpointJson, HoldsNoPerGenerationRowsSoItsSizeDoesNotGrowWithTheRun)
{
    evolution::RunState state = randomState(m_experiment, m_rng);
    const json early = storage::checkpointToJson(state, m_experiment);
    EXPECT_FALSE(early["state"].contains("history"));
    // The same state 10^5 generations on (the finished stages ran longer): only a number changes.
    for (evolution::StageResult& result : state.finished) result.generations += 100000 / 3;
    state.completedGenerations += 3 * (100000 / 3);
    const json late = storage::checkpointToJson(state, m_experiment);
    EXPECT_LE(late.dump().size(), early.dump().size() + 3 * 6 + 6);  // the digits of the larger counts
    EXPECT_NO_THROW(storage::checkpointFromJson(late, m_experiment, "ck.json"));
}

TEST_F(ResumableCheckpoint, AGenomeThatCannotBuildIsRefusedNamingIt)
{
    evolution::RunState state = randomState(m_experiment, m_rng);
    ASSERT_FALSE(state.population[4].connectionLayers.empty());
    state.population[4].connectionLayers.push_back(state.population[4].connectionLayers.front());
    const std::string error = errorFor(state);
    EXPECT_EQ(error.rfind("ck.json: state.population[4]: ", 0), 0u) << error;
}

// ---- a job written before world.obstacleCount was retired ------------------------------------------

/// tests/data/job-before-task-obstacles: a tiny layered job in a world from a file (its command line is in its
/// manifest), written at 7c468ed, when every world section held "obstacleCount": 10, and stopped after 3
/// generations; finished-checkpoint.json is the checkpoint of the same job run to the end in one go.
TEST(CheckpointWrittenBefore, ObstacleCountWasRetiredStillResumesAndFinishesAsTheUninterruptedRun)
{
    const std::string dir = std::string(LE_SOURCE_DIR) + "/tests/data/job-before-task-obstacles";
    const storage::Manifest manifest = storage::loadManifest(dir);
    ASSERT_EQ(manifest.experiment.at("world").at("obstacleCount"), 10);
    const ExperimentConfig experiment =
        storage::recordedExperimentFromJson(manifest.experiment, dir + "/manifest.json: experiment");
    EXPECT_FALSE(storage::toJson(experiment)["world"].contains("obstacleCount"));
    evolution::RunState state;
    ASSERT_NO_THROW(state = storage::loadCheckpoint(dir + "/run-000/checkpoint.json", experiment));
    EXPECT_EQ(state.stage, 1);
    // A version-1 checkpoint: its 3 history rows are counted, not kept.
    EXPECT_EQ(nlohmann::json::parse(storage::readFile(dir + "/run-000/checkpoint.json"))["version"], 1);
    EXPECT_EQ(state.completedGenerations, 3);
    const std::unique_ptr<evolution::Evaluator> evaluator = evolution::makeSerialEvaluator();
    evolution::Reporter nothing;
    evolution::finishRun(experiment, state, *evaluator, nothing);
    evolution::RunState uninterrupted;
    ASSERT_NO_THROW(uninterrupted = storage::loadCheckpoint(dir + "/finished-checkpoint.json", experiment));
    EXPECT_EQ(uninterrupted.completedGenerations, 6);
    expectSameState(state, uninterrupted);
    // Written again, it is a version-2 checkpoint, the same state without the rows.
    const json rewritten = storage::checkpointToJson(state, experiment);
    EXPECT_EQ(rewritten["version"], 2);
    EXPECT_FALSE(rewritten["state"].contains("history"));
    EXPECT_EQ(rewritten["state"]["completedGenerations"], 6);
}

/// The same job, written before layoutOptions.conditionalReading (SPEC A5 v3): its manifest means the raw reading,
/// its checkpoint's experiment hash is still the one this build computes, and the binary reading is refused.
TEST(CheckpointWrittenBefore, ConditionalReadingResumesRawAndRefusesBinary)
{
    const std::string dir = std::string(LE_SOURCE_DIR) + "/tests/data/job-before-task-obstacles";
    const storage::Manifest manifest = storage::loadManifest(dir);
    ASSERT_FALSE(manifest.experiment.at("layoutOptions").contains("conditionalReading"));
    ExperimentConfig experiment =
        storage::recordedExperimentFromJson(manifest.experiment, dir + "/manifest.json: experiment");
    EXPECT_EQ(experiment.layoutOptions.conditionalReading, controller::ConditionalReading::Raw);
    const std::string path = dir + "/run-000/checkpoint.json";
    evolution::RunState state;
    ASSERT_NO_THROW(state = storage::loadCheckpoint(path, experiment));
    const json written = json::parse(storage::readFile(path));
    EXPECT_EQ(storage::checkpointToJson(state, experiment)["experimentHash"], written["experimentHash"]);
    experiment.layoutOptions.conditionalReading = controller::ConditionalReading::Binary;
    const std::string error = errorOf([&] { storage::loadCheckpoint(path, experiment); });
    EXPECT_EQ(error, path + ": written for a different experiment configuration");
}

}  // namespace
