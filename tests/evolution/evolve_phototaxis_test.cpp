// A short real evolution: layer 1 on obstacle-free conditional phototaxis must beat random genomes.
#include <gtest/gtest.h>

#include "controller/paper_layouts.h"
#include "evolution/operators.h"
#include "evolution/run.h"

namespace evolution {
namespace {

TEST(EvolvePhototaxis, BestRisesClearlyAboveRandomGenomes)
{
    ExperimentConfig experiment;
    experiment.seed = 2026;
    experiment.runs = 1;
    StageConfig photo;
    photo.name = "phototaxis";
    photo.controller = controller::kL1Layout;
    photo.task = defaultTask(TaskKind::Phototaxis, 0);
    photo.generations = 20;
    Retest retest;
    retest.name = "photo-free";
    retest.task = photo.task;
    retest.trials = 100;
    photo.retests.push_back(retest);
    experiment.stages = {photo};
    auto evaluator = makeThreadPoolEvaluator(2);
    RunState state = startRun(experiment, 0);
    Reporter none;
    finishRun(experiment, state, *evaluator, none);
    const double evolved = state.finished[0].retests[0].mean;

    // Random genomes, on the same 100 re-test trials each: the chance level of SPEC 4.2.
    const StagePlan plan = planStage(experiment, 0);
    const controller::ControllerLayout& layout = plan.layout;
    common::Rng rng(9);
    double randomSum = 0.0;
    const int randomCount = 30;
    for (int i = 0; i < randomCount; ++i) {
        controller::ControllerGenome genome;
        genome.layers.push_back(randomLayer(layout.layers[0].shape, rng));
        randomSum += runRetest(experiment, plan, genome, 0, state.seed, *evaluator).mean;
    }
    const double chance = randomSum / randomCount;
    // Measured with this seed: see the closing note of the evolution issue. "Clearly" = 0.1 above, which is
    // more than the ~0.1 spread of a best across trial sets and far above the re-test's standard error.
    EXPECT_GT(evolved, chance + 0.1) << "evolved " << evolved << " vs random " << chance;
    std::printf("evolved L1 re-test mean %.4f, random genomes %.4f\n", evolved, chance);
}

}  // namespace
}  // namespace evolution
