// Tests for evolution/run.h, evaluator.h, experiment.h and task.h: whole runs, determinism, resume.
#include "evolution/run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "common/error.h"
#include "evolution/operators.h"
#include "support/tiny_layered.h"

namespace evolution {
namespace {

// A small three-stage layered experiment: the paper's schedule at a test's scale.
ExperimentConfig tinyLayered(int generations = 3)
{
    return testing_support::tinyLayered("tiny-layered",
                                        {.seed = 42,
                                         .runs = 1,
                                         .population = 10,
                                         .trials = 3,
                                         .generations = generations,
                                         .steps = 60,
                                         .learningSteps = 80,
                                         .retestTrials = 10});
}

class Recorder : public Reporter {
public:
    void onGenerationEnd(const RunState&, const GenerationStats& stats) override { rows.push_back(stats); }
    std::vector<GenerationStats> rows;
};

// A finished run and the statistics rows its reporter saw (the state keeps only their count).
struct Finished {
    RunState state;
    std::vector<GenerationStats> rows;
};

Finished runWith(const ExperimentConfig& experiment, Evaluator& evaluator)
{
    Finished finished{startRun(experiment, 0), {}};
    Recorder recorder;
    finishRun(experiment, finished.state, evaluator, recorder);
    finished.rows = recorder.rows;
    return finished;
}

void expectSameResults(const Finished& x, const Finished& y)
{
    ASSERT_EQ(x.rows.size(), y.rows.size());
    for (std::size_t i = 0; i < x.rows.size(); ++i) {
        // Bitwise, not approximately: the same seed must give the same numbers.
        EXPECT_EQ(0, std::memcmp(&x.rows[i].best, &y.rows[i].best, sizeof(double))) << "row " << i;
        EXPECT_EQ(0, std::memcmp(&x.rows[i].mean, &y.rows[i].mean, sizeof(double))) << "row " << i;
        EXPECT_EQ(x.rows[i].bestMeanDistance, y.rows[i].bestMeanDistance);
    }
    const RunState& a = x.state;
    const RunState& b = y.state;
    EXPECT_EQ(a.completedGenerations, b.completedGenerations);
    EXPECT_EQ(a.completedGenerations, static_cast<std::int64_t>(x.rows.size()));
    ASSERT_EQ(a.finished.size(), b.finished.size());
    for (std::size_t s = 0; s < a.finished.size(); ++s) {
        EXPECT_EQ(a.finished[s].best, b.finished[s].best) << "stage " << s;
        EXPECT_EQ(a.finished[s].bestFitness, b.finished[s].bestFitness);
        ASSERT_EQ(a.finished[s].retests.size(), b.finished[s].retests.size());
        for (std::size_t r = 0; r < a.finished[s].retests.size(); ++r)
            EXPECT_EQ(a.finished[s].retests[r].mean, b.finished[s].retests[r].mean);
    }
    EXPECT_EQ(a.population, b.population);
}

TEST(Run, LayeredStagesFreezeInheritAndFinish)
{
    const ExperimentConfig experiment = tinyLayered();
    auto evaluator = makeSerialEvaluator();
    Recorder recorder;
    RunState state = startRun(experiment, 0);
    finishRun(experiment, state, *evaluator, recorder);
    ASSERT_TRUE(state.done(experiment));
    ASSERT_EQ(state.finished.size(), 3u);
    EXPECT_EQ(recorder.rows.size(), 9u);
    // Stage 2's best carries stage 1's best L1 byte for byte; stage 3 carries both.
    EXPECT_EQ(state.finished[1].best.layers[0], state.finished[0].best.layers[0]);
    EXPECT_EQ(state.finished[2].best.layers[0], state.finished[0].best.layers[0]);
    EXPECT_EQ(state.finished[2].best.layers[1], state.finished[1].best.layers[1]);
    EXPECT_EQ(state.finished[2].retests.size(), 1u);
    EXPECT_EQ(state.finished[2].retests[0].trials, 10);
    EXPECT_EQ(recorder.rows.back().evaluations, 9 * 10 * 3);
    EXPECT_EQ(state.completedGenerations, 9);
}

TEST(Run, InitialGateBiasSetsOnlyTheNewGatesBias)
{
    ExperimentConfig plain = tinyLayered();
    ExperimentConfig gated = plain;
    gated.stages[1].initialGateBias = -0.5;
    gated.validate();
    RunState state = startRun(plain, 0);
    Reporter none;
    auto evaluator = makeSerialEvaluator();
    while (state.stage == 0) stepRun(plain, state, *evaluator, none);  // stage 1 inherits stage 0's best
    ASSERT_EQ(state.stage, 1);
    ASSERT_TRUE(state.population.empty());
    const auto without = initialPopulation(plain, planStage(plain, 1), state);
    const auto with = initialPopulation(gated, planStage(gated, 1), state);
    ASSERT_EQ(with.size(), without.size());
    const controller::Subsumption gate = controller::paperLayout(controller::kL1L2Layout).subsumptions.at(0);
    const std::size_t biasGene = static_cast<std::size_t>(gate.gateOutput * 4 + 3);  // 3 IR inputs + bias per output
    for (std::size_t i = 0; i < with.size(); ++i) {
        EXPECT_EQ(with[i].layers[0], without[i].layers[0]);  // the inherited L1
        controller::ControllerGenome expected = without[i];
        EXPECT_NE(expected.layers[1].synapses[biasGene].weight, -0.5);
        expected.layers[1].synapses[biasGene].weight = -0.5;
        EXPECT_EQ(with[i], expected) << "genome " << i;
    }
    const std::vector<StagePlan> plans = planStages(gated);
    EXPECT_EQ(plans[0].freshGates.size(), 0u);
    EXPECT_EQ(plans[1].freshGates.size(), 1u);
    EXPECT_EQ(plans[2].freshGates.size(), 0u);  // L2 is inherited in the learning stage
    // Only a fixed layer without hidden units has a gate bias of its own.
    common::Rng rng(7);
    controller::LayerGenome l1 = randomLayer(controller::paperLayout(controller::kL1Layout).layers[0].shape, rng);
    EXPECT_THROW(setGateBias(l1, 0, 0.5), common::Error);
    controller::LayerGenome l2 = with[0].layers[1];
    EXPECT_THROW(setGateBias(l2, 3, 0.5), common::Error);
}

TEST(Run, FitnessIsTheWorstTrial)
{
    const ExperimentConfig experiment = tinyLayered(1);
    auto evaluator = makeSerialEvaluator();
    const RunState state = runWith(experiment, *evaluator).state;
    for (const StageResult& stage : state.finished) {
        double worst = 1e300;
        for (const TrialResult& t : stage.bestTrials) worst = std::min(worst, t.fitness);
        EXPECT_EQ(stage.bestFitness, worst);
        EXPECT_EQ(stage.bestTrials.size(), 3u);
    }
}

TEST(Run, BitIdenticalWithOneTwoAndFourThreads)
{
    const ExperimentConfig experiment = tinyLayered();
    auto serial = makeSerialEvaluator();
    auto two = makeThreadPoolEvaluator(2);
    auto four = makeThreadPoolEvaluator(4);
    const Finished a = runWith(experiment, *serial);
    const Finished b = runWith(experiment, *two);
    const Finished c = runWith(experiment, *four);
    expectSameResults(a, b);
    expectSameResults(a, c);
}

TEST(Run, TenGenerationsEqualFivePlusResumePlusFive)
{
    ExperimentConfig experiment = tinyLayered();
    experiment.stages.resize(1);
    experiment.stages[0].generations = 10;
    auto evaluator = makeSerialEvaluator();
    const Finished straight = runWith(experiment, *evaluator);

    Recorder recorder;
    RunState first = startRun(experiment, 0);
    for (int g = 0; g < 5; ++g) ASSERT_TRUE(stepRun(experiment, first, *evaluator, recorder));
    Finished resumed{first, {}};  // what a checkpoint holds (the JSON round trip is tested in checkpoint_file_test)
    finishRun(experiment, resumed.state, *evaluator, recorder);
    resumed.rows = recorder.rows;
    expectSameResults(straight, resumed);
}

TEST(Run, IncrementalCarriesThePopulationOn)
{
    ExperimentConfig experiment = tinyLayered(2);
    experiment.stages.resize(2);
    experiment.stages[0].controller = kMonoConditionalController;
    experiment.stages[1].controller = kMonoConditionalController;
    experiment.stages[1].inherit = Inherit::Population;
    experiment.stages[1].frozen.clear();
    auto evaluator = makeSerialEvaluator();
    Reporter none;
    RunState state = startRun(experiment, 0);
    stepRun(experiment, state, *evaluator, none);
    stepRun(experiment, state, *evaluator, none);  // ends stage 0
    ASSERT_EQ(state.stage, 1);
    const std::vector<controller::ControllerGenome> carried = state.population;
    ASSERT_EQ(carried.size(), 10u);
    Recorder recorder;
    // The first generation of stage 1 evaluates exactly the population bred at the end of stage 0.
    class Capture : public Reporter {
    public:
        void onGenerationStart(const RunState& s) override { population = s.population; }
        std::vector<controller::ControllerGenome> population;
    } capture;
    stepRun(experiment, state, *evaluator, capture);
    EXPECT_EQ(capture.population, carried);
}

TEST(Run, MergingStartsFromClonesWithEmptyConnectionLayers)
{
    ExperimentConfig experiment = tinyLayered(1);
    StageConfig merge = experiment.stages[2];
    merge.name = "merging";
    merge.frozen.clear();
    merge.connectionLayers = true;
    merge.retests.clear();
    experiment.stages.push_back(merge);
    auto evaluator = makeSerialEvaluator();
    Reporter none;
    RunState state = startRun(experiment, 0);
    for (int g = 0; g < 3; ++g) stepRun(experiment, state, *evaluator, none);
    ASSERT_EQ(state.stage, 3);
    class Capture : public Reporter {
    public:
        void onGenerationStart(const RunState& s) override { population = s.population; }
        std::vector<controller::ControllerGenome> population;
    } capture;
    stepRun(experiment, state, *evaluator, capture);
    ASSERT_EQ(capture.population.size(), 10u);
    for (const controller::ControllerGenome& genome : capture.population) {
        EXPECT_EQ(genome.layers, state.finished[2].best.layers);
        ASSERT_EQ(genome.connectionLayers.size(), 2u);
        for (const auto& layer : genome.connectionLayers) EXPECT_TRUE(layer.connections.empty());
    }
}

// A first stage whose every layer is frozen, started from clones (what evolve --base-layers does with L1): nothing
// can change in it, so it ends after 0 generations with the genome as its result; the later stages end exactly where
// they end after the stage's generations had run (every clone is the best of every generation: its best is the
// genome either way, and the later stages' seeds do not depend on it).
TEST(Run, AStageWithNothingToEvolveIsSkippedAndTheLaterStagesEndAsIfItHadRun)
{
    ExperimentConfig experiment = tinyLayered(3);
    experiment.stages[0].frozen = {controller::kPhototaxisLayer};
    experiment.stages[0].retests.push_back({"photo", experiment.stages[0].task, 5, {}});
    auto evaluator = makeSerialEvaluator();
    RunState skipped = startRun(experiment, 0);
    const controller::ControllerGenome given = initialPopulation(experiment, planStage(experiment, 0), skipped).front();
    skipped.population.assign(static_cast<std::size_t>(experiment.ga.population), given);
    Recorder recorder;
    finishRun(experiment, skipped, *evaluator, recorder);
    ASSERT_EQ(skipped.finished.size(), 3u);
    const StageResult& first = skipped.finished[0];
    EXPECT_EQ(first.generations, 0);
    EXPECT_EQ(first.best, given);
    EXPECT_EQ(first.bestTrials.size(), 3u);
    ASSERT_EQ(first.retests.size(), 1u);
    EXPECT_EQ(first.retests[0].trials, 5);
    EXPECT_EQ(skipped.completedGenerations, 6);
    for (const GenerationStats& row : recorder.rows) EXPECT_NE(row.stage, 0);

    // The expected run: stage 0 over with the genome as its best, from stage 1 on as usual.
    RunState expected = startRun(experiment, 0);
    StageResult done = first;
    expected.finished.push_back(done);
    expected.stage = 1;
    finishRun(experiment, expected, *evaluator, recorder);
    for (std::size_t s = 1; s < 3; ++s) {
        EXPECT_EQ(skipped.finished[s].best, expected.finished[s].best) << s;
        EXPECT_EQ(skipped.finished[s].bestFitness, expected.finished[s].bestFitness) << s;
        EXPECT_EQ(skipped.finished[s].generations, 3) << s;
    }
}

TEST(ExperimentValidate, ErrorsNameTheStageAndField)
{
    ExperimentConfig experiment = tinyLayered();
    experiment.stages[1].frozen = {"photo"};
    try {
        experiment.validate();
        FAIL() << "expected an error";
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("stages[1] 'avoidance'.frozen"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("'photo'"), std::string::npos) << e.what();
    }
    experiment = tinyLayered();
    experiment.stages[2].generations = 0;
    EXPECT_THROW(experiment.validate(), common::Error);
    experiment = tinyLayered();
    experiment.stages[0].inherit = Inherit::Best;
    try {
        experiment.validate();
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("stages[0] 'phototaxis'.inherit"), std::string::npos) << e.what();
    }
    experiment = tinyLayered();
    experiment.ga.population = 11;
    try {
        experiment.validate();
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("ga.population"), std::string::npos) << e.what();
    }
    experiment = tinyLayered();
    experiment.stages[1].controller = "L9";
    EXPECT_THROW(experiment.validate(), common::Error);
}

TEST(Task, PhototaxisScoresOneMinusMeanDistanceOverDiagonal)
{
    // A controller that does not move: the distance never changes, so f = 1 - d0 / diagonal exactly.
    const controller::ControllerLayout layout = controller::l1Layout();
    controller::ControllerGenome genome;
    common::Rng rng(3);
    genome.layers.push_back(randomLayer(layout.layers[0].shape, rng));
    for (auto& gene : genome.layers[0].synapses) gene.weight = 0.0;
    const controller::Controller still = controller::Controller::build(layout, genome);
    TrialContext context;
    context.task = defaultTask(TaskKind::Phototaxis, 0);
    const TrialResult result = runTrial(still, context, 77);
    EXPECT_NEAR(result.fitness, 1.0 - result.meanDistance / std::hypot(100.0, 100.0), 1e-12);
    EXPECT_GT(result.meanDistance, 15.0);  // the robot starts >= 15 cm from both lights
    EXPECT_EQ(result.rightTouches + result.wrongTouches, 0);
    // Same seed, same result, bit for bit.
    EXPECT_EQ(runTrial(still, context, 77).meanDistance, result.meanDistance);
}

TEST(Task, ExternalInputsFollowTheDocumentedOrder)
{
    sim::Readings readings;
    readings.light = {0.1, 0.2};
    readings.ir = {0.3, 0.4, 0.5};
    readings.contact = {1.0, 0.0};
    readings.feedback = -1.0;
    double photo[9];
    externalInputs(readings, TaskKind::Phototaxis, sim::LightId::B, photo);
    EXPECT_EQ(photo[controller::kLightB], 0.2);
    EXPECT_EQ(photo[controller::kIrRight], 0.5);
    EXPECT_EQ(photo[controller::kFeedback], 0.0);  // PHOTO has no feedback
    EXPECT_EQ(photo[controller::kConditional], 1.0);
    double learn[9];
    externalInputs(readings, TaskKind::Learning, sim::LightId::B, learn);
    EXPECT_EQ(learn[controller::kFeedback], -1.0);
    EXPECT_EQ(learn[controller::kConditional], 0.0);  // LEARN does not tell the target
}

}  // namespace
}  // namespace evolution
