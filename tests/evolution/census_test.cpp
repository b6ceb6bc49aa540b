// Tests for the per-generation census of evolution/run.h (GenerationStats' absentEquivalent, newLayerDriveShare,
// touchNothing) and the retestAt re-tests: hand-built genomes whose counts are known, and the bit-for-bit guarantees.
#include "evolution/run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "common/error.h"
#include "controller/paper_layouts.h"
#include "evolution/operators.h"
#include "support/tiny_layered.h"

namespace evolution {
namespace {

using controller::ControllerGenome;
using controller::LayerGenome;

// Records every generation's statistics; asks for the census unless told not to.
class Recorder : public Reporter {
public:
    explicit Recorder(bool census = true) : m_census(census) {}
    void onGenerationEnd(const RunState&, const GenerationStats& stats) override { rows.push_back(stats); }
    bool wantsLayerCensus() const override { return m_census; }
    std::vector<GenerationStats> rows;

private:
    bool m_census;
};

// One stage over a frozen lower part: `controller` with `frozen`, 3 trials of `steps`, a population set by the test.
ExperimentConfig oneStage(const std::string& controller, std::vector<std::string> frozen, TaskKind kind)
{
    ExperimentConfig experiment;
    experiment.name = "census";
    experiment.seed = 11;
    experiment.runs = 1;
    experiment.ga.population = 2;
    experiment.ga.elites = 1;
    experiment.ga.trials = 3;
    StageConfig stage;
    stage.name = "new-layer";
    stage.controller = controller;
    stage.task = defaultTask(kind, kind == TaskKind::Learning ? 10 : 10);
    stage.task.steps = 60;
    stage.generations = 1;
    stage.frozen = std::move(frozen);
    experiment.stages = {stage};
    return experiment;
}

LayerGenome withWeights(LayerGenome layer, double weight)
{
    for (controller::SynapseGene& gene : layer.synapses) {
        gene.plastic = false;  // fixed, so the weight is the weight (no start weight drawn per life)
        gene.weight = weight;
    }
    return layer;
}

// One generation of `population` in `experiment`'s only stage: its statistics row.
GenerationStats oneGeneration(const ExperimentConfig& experiment, std::vector<ControllerGenome> population,
                              bool census = true)
{
    RunState state = startRun(experiment, 0);
    state.population = std::move(population);
    auto evaluator = makeSerialEvaluator();
    Recorder recorder(census);
    EXPECT_TRUE(stepRun(experiment, state, *evaluator, recorder));
    EXPECT_EQ(recorder.rows.size(), 1u);
    return recorder.rows.front();
}

TEST(Census, AGateNeverOpenL2CountsAsAbsentAndAGateAlwaysOpenOneDrivesEveryStep)
{
    const ExperimentConfig experiment =
        oneStage(controller::kL1L2Layout, {controller::kPhototaxisLayer}, TaskKind::Phototaxis);
    const controller::ControllerLayout layout = controller::l1l2Layout();
    common::Rng rng(5);
    const LayerGenome l1 = randomLayer(layout.layers[0].shape, rng);
    // L2 with every weight 0: its gate output is tanh(0) = 0 <= 0.5 on every step, so L1 alone drives.
    const LayerGenome closed = withWeights(randomLayer(layout.layers[1].shape, rng), 0.0);
    // The same with the gate's bias at +2: tanh(2) = 0.96 > 0.5 on every step, so L2 drives every step.
    LayerGenome open = closed;
    setGateBias(open, layout.subsumptions.front().gateOutput, 2.0);
    const GenerationStats stats = oneGeneration(experiment, {{{l1, closed}, {}}, {{l1, open}, {}}});
    EXPECT_EQ(stats.absentEquivalent, 1);
    EXPECT_EQ(stats.newLayerDriveShare, 0.5);  // 0 of 180 steps and 180 of 180
    EXPECT_EQ(stats.touchNothing, -1);         // not a learning task
}

TEST(Census, ALearningLayerEqualToItsLesionIsCountedAndHasNoDriveShare)
{
    const ExperimentConfig experiment = oneStage(
        controller::kL1L2L3Layout, {controller::kPhototaxisLayer, controller::kAvoidanceLayer}, TaskKind::Learning);
    const controller::ControllerLayout layout = controller::l1l2l3Layout();
    common::Rng rng(9);
    const LayerGenome l1 = randomLayer(layout.layers[0].shape, rng);
    const LayerGenome l2 = withWeights(randomLayer(layout.layers[1].shape, rng), 0.0);  // gate never opens
    const LayerGenome l3 = randomLayer(layout.layers[2].shape, rng);
    // L3 at 0 everywhere: its output tanh(0) = 0 is what L1's conditional input reads when L3 is lesioned.
    const LayerGenome silent = withWeights(l3, 0.0);
    // L3 at +2 everywhere: its output is near 1, so L1 steers for the other light.
    const LayerGenome loud = withWeights(l3, 2.0);
    const GenerationStats stats = oneGeneration(experiment, {{{l1, l2, silent}, {}}, {{l1, l2, loud}, {}}});
    EXPECT_EQ(stats.absentEquivalent, 1);
    EXPECT_TRUE(std::isnan(stats.newLayerDriveShare));  // L3 has no wheel outputs
    EXPECT_GE(stats.touchNothing, 0);
    // Which one: two silent L3s both count, two loud ones neither.
    EXPECT_EQ(oneGeneration(experiment, {{{l1, l2, silent}, {}}, {{l1, l2, silent}, {}}}).absentEquivalent, 2);
    EXPECT_EQ(oneGeneration(experiment, {{{l1, l2, loud}, {}}, {{l1, l2, loud}, {}}}).absentEquivalent, 0);
}

TEST(Census, TouchNothingCountsAStationaryController)
{
    const ExperimentConfig experiment = oneStage(
        controller::kL1L2L3Layout, {controller::kPhototaxisLayer, controller::kAvoidanceLayer}, TaskKind::Learning);
    const controller::ControllerLayout layout = controller::l1l2l3Layout();
    common::Rng rng(13);
    // L1 and L2 at 0: the wheels get tanh(0) = 0 every step, whatever L3 does, so the robot never touches a light.
    const LayerGenome l1 = withWeights(randomLayer(layout.layers[0].shape, rng), 0.0);
    const LayerGenome l2 = withWeights(randomLayer(layout.layers[1].shape, rng), 0.0);
    const GenerationStats stats = oneGeneration(experiment,
                                                {{{l1, l2, randomLayer(layout.layers[2].shape, rng)}, {}},
                                                 {{l1, l2, randomLayer(layout.layers[2].shape, rng)}, {}}});
    EXPECT_EQ(stats.touchNothing, 2);
    EXPECT_EQ(stats.absentEquivalent, 2);  // nothing L3 does reaches the wheels
    EXPECT_EQ(stats.best, 0.0);
}

TEST(Census, NotMeasuredWithoutFrozenLayersOrWhenNoReporterAsks)
{
    const ExperimentConfig experiment = oneStage(controller::kL1Layout, {}, TaskKind::Phototaxis);
    common::Rng rng(1);
    const LayerGenome l1 = randomLayer(controller::l1Layout().layers[0].shape, rng);
    const GenerationStats alone = oneGeneration(experiment, {{{l1}, {}}, {{l1}, {}}});
    EXPECT_EQ(alone.absentEquivalent, -1);
    EXPECT_TRUE(std::isnan(alone.newLayerDriveShare));
    EXPECT_EQ(alone.touchNothing, -1);

    const ExperimentConfig learning = oneStage(
        controller::kL1L2L3Layout, {controller::kPhototaxisLayer, controller::kAvoidanceLayer}, TaskKind::Learning);
    const controller::ControllerLayout layout = controller::l1l2l3Layout();
    std::vector<ControllerGenome> population;
    for (int i = 0; i < 2; ++i) {
        ControllerGenome genome;
        for (const controller::LayerSpec& spec : layout.layers) genome.layers.push_back(randomLayer(spec.shape, rng));
        population.push_back(genome);
    }
    // Lower layers that differ genome to genome: no one baseline, so no census of the new layer.
    const GenerationStats differing = oneGeneration(learning, population);
    EXPECT_EQ(differing.absentEquivalent, -1);
    EXPECT_GE(differing.touchNothing, 0);
    const GenerationStats unasked = oneGeneration(learning, population, /*census=*/false);
    EXPECT_EQ(unasked.touchNothing, -1);
}

ExperimentConfig tinyLayered()
{
    ExperimentConfig experiment = testing_support::tinyLayered("tiny-census",
                                                               {.seed = 3,
                                                                .runs = 1,
                                                                .population = 8,
                                                                .trials = 3,
                                                                .generations = 3,
                                                                .steps = 40,
                                                                .learningSteps = 60,
                                                                .retestTrials = 10});
    Retest avoidance;
    avoidance.name = "photo-obstacles";
    avoidance.task = experiment.stages[1].task;
    avoidance.trials = 7;  // a short last group of 5: the final re-test's rules apply to it too
    experiment.stages[1].retests.push_back(avoidance);
    return experiment;
}

std::vector<GenerationStats> rowsOf(const ExperimentConfig& experiment, Evaluator& evaluator, bool census,
                                    RunState* finished = nullptr)
{
    RunState state = startRun(experiment, 0);
    Recorder recorder(census);
    finishRun(experiment, state, evaluator, recorder);
    if (finished) *finished = state;
    return recorder.rows;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Census, ChangesNoFitnessAndIsTheSameAtOneAndTwoThreads)
{
    ExperimentConfig experiment = tinyLayered();
    auto serial = makeSerialEvaluator();
    auto pool = makeThreadPoolEvaluator(2);
    RunState plainState, censusState, pooledState;
    const std::vector<GenerationStats> plain = rowsOf(experiment, *serial, false, &plainState);
    const std::vector<GenerationStats> census = rowsOf(experiment, *serial, true, &censusState);
    const std::vector<GenerationStats> pooled = rowsOf(experiment, *pool, true, &pooledState);
    ASSERT_EQ(plain.size(), 9u);
    ASSERT_EQ(census.size(), plain.size());
    ASSERT_EQ(pooled.size(), plain.size());
    for (std::size_t i = 0; i < plain.size(); ++i) {
        for (const std::vector<GenerationStats>* other : {&census, &pooled}) {
            const GenerationStats& o = (*other)[i];
            EXPECT_TRUE(sameBits(plain[i].best, o.best)) << i;
            EXPECT_TRUE(sameBits(plain[i].mean, o.mean)) << i;
            EXPECT_TRUE(sameBits(plain[i].worst, o.worst)) << i;
            EXPECT_EQ(plain[i].evaluations, o.evaluations) << i;  // census trials are not counted
        }
        EXPECT_EQ(census[i].absentEquivalent, pooled[i].absentEquivalent) << i;
        EXPECT_TRUE(sameBits(census[i].newLayerDriveShare, pooled[i].newLayerDriveShare)) << i;
        EXPECT_EQ(census[i].touchNothing, pooled[i].touchNothing) << i;
        const int stage = census[i].stage;
        // Stage 0 has no frozen layer; stages 1 and 2 evolve over frozen, inherited ones.
        EXPECT_EQ(census[i].absentEquivalent >= 0, stage > 0) << i;
        EXPECT_EQ(!std::isnan(census[i].newLayerDriveShare), stage == 1) << i;  // L3 drives no wheel
        EXPECT_EQ(census[i].touchNothing >= 0, stage == 2) << i;
        if (stage == 1) {
            EXPECT_GE(census[i].newLayerDriveShare, 0.0);
            EXPECT_LE(census[i].newLayerDriveShare, 1.0);
        }
    }
    EXPECT_EQ(plainState.population, censusState.population);
    EXPECT_EQ(plainState.population, pooledState.population);
    ASSERT_EQ(plainState.finished.size(), 3u);
    for (std::size_t s = 0; s < 3; ++s) {
        EXPECT_EQ(plainState.finished[s].best, censusState.finished[s].best);
        EXPECT_EQ(plainState.finished[s].best, pooledState.finished[s].best);
    }
}

TEST(RetestAt, TheLastGenerationsReTestIsTheFinalReTestAndNothingElseChanges)
{
    ExperimentConfig experiment = tinyLayered();
    auto evaluator = makeSerialEvaluator();
    RunState without;
    const std::vector<GenerationStats> plain = rowsOf(experiment, *evaluator, false, &without);
    experiment.retestAt = {0, 2};
    experiment.validate();
    RunState with;
    const std::vector<GenerationStats> rows = rowsOf(experiment, *evaluator, false, &with);
    ASSERT_EQ(rows.size(), plain.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        EXPECT_TRUE(sameBits(rows[i].best, plain[i].best)) << i;
        EXPECT_EQ(rows[i].evaluations, plain[i].evaluations) << i;
        const StageConfig& stage = experiment.stages[static_cast<std::size_t>(rows[i].stage)];
        const bool listed = rows[i].generation == 0 || rows[i].generation == 2;
        ASSERT_EQ(rows[i].retests.size(), listed ? stage.retests.size() : 0u) << i;
        for (std::size_t r = 0; r < rows[i].retests.size(); ++r) {
            EXPECT_EQ(rows[i].retests[r].result.name, stage.retests[r].name);
            EXPECT_EQ(rows[i].retests[r].result.trials, stage.retests[r].trials);
        }
        if (rows[i].generation != 2) continue;
        // The last generation's rank 1 is the stage's best, on the final re-test's seeds: the same numbers.
        const StageResult& final = with.finished[static_cast<std::size_t>(rows[i].stage)];
        ASSERT_EQ(final.retests.size(), rows[i].retests.size());
        for (std::size_t r = 0; r < final.retests.size(); ++r) {
            const RetestResult& a = rows[i].retests[r].result;
            const RetestResult& b = final.retests[r];
            EXPECT_TRUE(sameBits(a.mean, b.mean));
            EXPECT_TRUE(sameBits(a.worstOf5Mean, b.worstOf5Mean));
            EXPECT_TRUE(sameBits(a.meanDistance, b.meanDistance));
            EXPECT_TRUE(sameBits(a.meanRightTouches, b.meanRightTouches));
            EXPECT_EQ(a.trials, b.trials);
            EXPECT_LE(rows[i].retests[r].worstTrial, a.mean);
        }
    }
    ASSERT_EQ(with.finished.size(), without.finished.size());
    for (std::size_t s = 0; s < with.finished.size(); ++s) {
        EXPECT_EQ(with.finished[s].best, without.finished[s].best);
        ASSERT_EQ(with.finished[s].retests.size(), without.finished[s].retests.size());
        for (std::size_t r = 0; r < with.finished[s].retests.size(); ++r)
            EXPECT_TRUE(sameBits(with.finished[s].retests[r].mean, without.finished[s].retests[r].mean));
    }
    EXPECT_EQ(with.population, without.population);
}

std::string validationError(std::vector<int> retestAt)
{
    ExperimentConfig experiment = tinyLayered();
    experiment.retestAt = std::move(retestAt);
    try {
        experiment.validate();
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(RetestAt, IsValidatedNamingTheKey)
{
    EXPECT_EQ(validationError({0, 1, 2}), "");
    EXPECT_EQ(validationError({}), "");
    EXPECT_EQ(validationError({-1}), "retestAt[0] = -1: expected a generation index >= 0");
    EXPECT_EQ(validationError({0, 2, 2}), "retestAt[2] = 2: expected increasing generations, after 2");
    EXPECT_EQ(validationError({1, 0}), "retestAt[1] = 0: expected increasing generations, after 1");
    EXPECT_EQ(validationError({0, 3}),
              "retestAt[1] = 3: expected 0..2 (stages[0] 'phototaxis' has 3 generations, numbered from 0)");
}

}  // namespace
}  // namespace evolution
