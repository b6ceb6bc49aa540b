// tests/study/task_check_steps_test.cpp: each named step of `analyze task` (study/task_check_steps.h) on a few
// trials, its figures checked against the same controllers run directly through evolution::runReferenceTrial.
#include "study/task_check_steps.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/rng.h"
#include "evolution/operators.h"
#include "evolution/trial_score.h"
#include "study/reference_scores.h"
#include "support/tiny_layered.h"

namespace {

using evolution::ReferenceController;
using evolution::TrialResult;
namespace tc = study::taskcheck;

study::TaskCheckOptions tinyOptions()
{
    study::TaskCheckOptions o;
    o.trials = 10;
    o.randomGenomes = 2;
    o.randomGenomeTrials = 5;
    o.evolvabilityGenomes = 3;
    o.evolvabilityTrials = 5;
    o.mutants = 2;
    o.mutantTrials = 5;
    o.threads = 2;
    return o;
}

/// `reference` on trials 0..n-1 of the task check's seeds, one runReferenceTrial at a time.
std::vector<TrialResult> direct(const ReferenceController& reference, const evolution::ExperimentConfig& experiment,
                                const evolution::TrialContext& context, int n, std::uint64_t seed,
                                const controller::PlasticityConfig* plasticity = nullptr)
{
    std::vector<TrialResult> out;
    for (int t = 0; t < n; ++t)
        out.push_back(evolution::runReferenceTrial(
            reference, plasticity ? *plasticity : experiment.plasticity, context,
            common::deriveSeed({study::taskCheckTrialBase(seed), static_cast<std::uint64_t>(t)}), reference.lesioned));
    return out;
}

double meanOf(const std::vector<TrialResult>& trials)
{
    return evolution::aggregate(trials, evolution::Aggregation::Mean);
}

struct Fixture {
    evolution::ExperimentConfig experiment = testing_support::tinyLayered("steps", {});
    std::vector<evolution::StagePlan> plans = evolution::planStages(experiment);
    study::TaskCheckOptions options = tinyOptions();
};

TEST(TaskCheckSteps, RunAllAndScoreStatsMatchDirectTrials)
{
    Fixture f;
    const evolution::StagePlan& plan = f.plans[1];
    const ReferenceController skirt = evolution::referenceController("follower-skirt");
    const auto ran =
        tc::runAll({&skirt}, f.experiment.plasticity, plan.context, 10, study::taskCheckTrialBase(f.options.seed), 2);
    const std::vector<TrialResult> expected = direct(skirt, f.experiment, plan.context, 10, f.options.seed);
    ASSERT_EQ(ran.size(), 1u);
    ASSERT_EQ(ran[0].size(), 10u);
    for (std::size_t t = 0; t < expected.size(); ++t) EXPECT_EQ(ran[0][t].result.fitness, expected[t].fitness) << t;
    const study::ControllerScore score = tc::scoreStats("skirt", "L1+L2", ran[0]);
    EXPECT_EQ(score.mean, meanOf(expected));
    EXPECT_EQ(score.worstOf5, evolution::worstOf5Mean(expected, false));
    EXPECT_EQ(tc::selected(expected, evolution::Aggregation::Min), score.worstOf5);
    EXPECT_EQ(tc::selected(score, evolution::Aggregation::Mean), score.mean);
    EXPECT_EQ(tc::resultsOf(ran[0], 3).size(), 3u);
}

TEST(TaskCheckSteps, BenchCachesByNameAndTask)
{
    Fixture f;
    tc::Bench bench(f.experiment, f.options);
    const evolution::TaskConfig task = f.experiment.stages[1].task;
    const auto first = bench.scores(tc::l1References(), task);
    const auto again = bench.scores(tc::l1References(), task);
    ASSERT_EQ(first.size(), 2u);
    EXPECT_EQ(first[0].mean, again[0].mean);
    const std::vector<TrialResult> expected = direct(evolution::referenceController("follower"), f.experiment,
                                                     evolution::trialContext(f.experiment, task), 10, f.options.seed);
    EXPECT_EQ(first[0].mean, meanOf(expected));
    EXPECT_EQ(bench.stats("follower", task).size(), 10u);
    EXPECT_THROW((void)bench.stats("follower", f.experiment.stages[0].task), std::out_of_range);
}

TEST(TaskCheckSteps, RoleOfNamesThePaperStages)
{
    Fixture f;
    const study::LayerRole roles[] = {study::LayerRole::Phototaxis, study::LayerRole::Avoidance,
                                      study::LayerRole::Learning};
    const char* layers[] = {"phototaxis", "avoidance", "learning"};
    for (std::size_t s = 0; s < 3; ++s) {
        std::string layer;
        EXPECT_EQ(tc::roleOf(f.plans[s].layout, f.plans[s].mutableLayers, layer), roles[s]) << s;
        EXPECT_EQ(layer, layers[s]);
    }
    std::string layer;
    EXPECT_EQ(tc::roleOf(f.plans[2].layout, {true, true, true}, layer), study::LayerRole::Whole);
    EXPECT_EQ(layer, "");
}

TEST(TaskCheckSteps, MeasureChanceIsTheStationaryRobotAndTheSeededRandomGenomes)
{
    Fixture f;
    tc::Bench bench(f.experiment, f.options);
    const evolution::StagePlan& plan = f.plans[1];
    study::StageCheck stage;
    tc::measureChance(stage, bench, f.experiment, plan, f.options);
    EXPECT_EQ(stage.stationary.mean,
              meanOf(direct(evolution::referenceController("stationary"), f.experiment,
                            evolution::trialContext(f.experiment, plan.config.task), 10, f.options.seed)));
    double sum = 0.0, best = -1e300;
    for (int g = 0; g < f.options.randomGenomes; ++g) {
        const ReferenceController r = study::randomReference(
            plan.layout,
            common::deriveSeed({f.options.seed, tc::kRandomGenomeStream, 1, static_cast<std::uint64_t>(g)}));
        const double m = meanOf(direct(r, f.experiment, plan.context, f.options.randomGenomeTrials, f.options.seed));
        sum += m;
        best = std::max(best, m);
    }
    EXPECT_DOUBLE_EQ(stage.random.mean, sum / f.options.randomGenomes);
    EXPECT_EQ(stage.randomBestMean, best);
    EXPECT_EQ(stage.random.trials, f.options.randomGenomes * f.options.randomGenomeTrials);
}

TEST(TaskCheckSteps, MeasureCeilingsOfTheAvoidanceStageAreTheHandBuiltL1sAndL1L2s)
{
    Fixture f;
    tc::Bench bench(f.experiment, f.options);
    study::StageCheck stage;
    stage.role = study::LayerRole::Avoidance;
    tc::measureChance(stage, bench, f.experiment, f.plans[1], f.options);
    const tc::Ceilings ceilings = tc::measureCeilings(stage, bench, f.experiment, f.plans[1]);
    ASSERT_EQ(stage.ceilings.size(), 6u);  // 2 L1s, 4 L1+L2s
    EXPECT_EQ(ceilings.with.size(), 4u);
    EXPECT_EQ(ceilings.without.size(), 2u);
    const ReferenceController searcherSkirt = evolution::referenceController("searcher-skirt");
    for (const study::ControllerScore& c : stage.ceilings) {
        if (c.name != "searcher-skirt") continue;
        EXPECT_EQ(c.mean,
                  meanOf(direct(searcherSkirt, f.experiment,
                                evolution::trialContext(f.experiment, f.plans[1].config.task), 10, f.options.seed)));
    }
    // The random new layers sit on the best hand-built L1 under the experiment's rule (worst of the trials).
    const study::ControllerScore& bestL1 =
        ceilings.without[0].worstOf5 >= ceilings.without[1].worstOf5 ? ceilings.without[0] : ceilings.without[1];
    EXPECT_EQ(ceilings.baseline.name, bestL1.name);
    EXPECT_EQ(ceilings.below.size(), 1u);
    const study::Room room = study::roomOf(ceilings.with, ceilings.without);
    EXPECT_TRUE(std::isfinite(room.mean));
}

TEST(TaskCheckSteps, MeasureEvolvabilityCountsRandomLayersThatBeatTheBaseline)
{
    Fixture f;
    tc::Bench bench(f.experiment, f.options);
    const evolution::StagePlan& plan = f.plans[1];
    study::StageCheck stage;
    stage.role = tc::roleOf(plan.layout, plan.mutableLayers, stage.newLayer);
    tc::measureChance(stage, bench, f.experiment, plan, f.options);
    const tc::Ceilings ceilings = tc::measureCeilings(stage, bench, f.experiment, plan);
    stage.room = study::roomOf(ceilings.with, ceilings.without);
    tc::measureEvolvability(stage, bench, f.experiment, plan, f.options, ceilings);
    const study::Evolvability& ev = stage.evolvability;
    EXPECT_EQ(ev.baseline, ceilings.baseline.name);
    EXPECT_EQ(ev.randomGenomes, 3);
    // Recomputed: random L2s over the baseline's L1, drawn from the new-layer stream, on the same first trials.
    const double base =
        evolution::worstOf5Mean(direct(ceilings.baseline, f.experiment,
                                       evolution::trialContext(f.experiment, plan.config.task), 5, f.options.seed),
                                false);
    int beat = 0;
    double bestGain = -1e300;
    for (int g = 0; g < 3; ++g) {
        ReferenceController r;
        r.layoutName = "custom";
        r.layout = controller::paperLayout("L1+L2");
        r.genome.layers = ceilings.below;
        r.genome.layers.resize(2);
        common::Rng rng(common::deriveSeed({f.options.seed, tc::kNewLayerStream, 1, static_cast<std::uint64_t>(g)}));
        r.genome.layers[1] = evolution::randomLayer(r.layout.layers[1].shape, rng);
        const double gain =
            evolution::worstOf5Mean(direct(r, f.experiment, plan.context, 5, f.options.seed), false) - base;
        beat += gain > ev.margin ? 1 : 0;
        bestGain = std::max(bestGain, gain);
    }
    EXPECT_EQ(ev.randomBestGain, bestGain);
    EXPECT_DOUBLE_EQ(ev.randomBeatShare, beat / 3.0);
    EXPECT_EQ(ev.handBuiltGain, stage.room.worstOf5);
}

TEST(TaskCheckSteps, MeasureMutantsRetestsTheEvolvedControllerOnTheCheckTrials)
{
    Fixture f;
    const evolution::StagePlan& plan = f.plans[1];
    study::EvolvedController evolved;
    evolved.source = "x.json";
    evolved.file.layoutName = "L1+L2";
    evolved.file.layout = plan.layout;
    evolved.file.genome = evolution::referenceController("follower-skirt").genome;
    evolved.file.plasticity = f.experiment.plasticity;
    study::Evolvability ev;
    ev.margin = 0.005;
    tc::measureMutants(ev, evolved, f.experiment, plan, f.options);
    ReferenceController original;
    original.layoutName = "custom";
    original.layout = evolved.file.layout;
    original.genome = evolved.file.genome;
    EXPECT_EQ(ev.evolvedRetest,
              evolution::worstOf5Mean(direct(original, f.experiment, plan.context, 5, f.options.seed), false));
    EXPECT_EQ(ev.mutants, 2);
    EXPECT_TRUE(ev.evolved);
    EXPECT_EQ(ev.evolvedSource, "x.json");
    EXPECT_LE(ev.mutantImproveShare + ev.mutantWorseShare, 1.0);
}

}  // namespace
