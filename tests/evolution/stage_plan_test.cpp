// tests/evolution/stage_plan_test.cpp: a stage resolved once: its layout, mutable layers, inheritance, fresh
// gates and re-tests.
#include "evolution/stage_plan.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "support/tiny_layered.h"

namespace evolution {
namespace {

ExperimentConfig oneStage(const std::string& controllerName, const controller::PaperLayoutOptions& options)
{
    ExperimentConfig experiment = testing_support::tinyLayered("one", {});
    experiment.stages.resize(1);
    experiment.stages[0].controller = controllerName;
    experiment.stages[0].connectionLayers = true;  // keep the pairs, to compare whole layouts
    experiment.layoutOptions = options;
    return experiment;
}

TEST(StagePlan, AnEmbeddedControllerIsBuiltWithTheExperimentsLayoutOptions)
{
    controller::PaperLayoutOptions options;
    options.monoKind = controller::SynapseKind::Plastic;  // the other options pass through
    controller::PaperLayoutOptions conditional = options;
    conditional.monoConditionalInFeedbackSlot = true;
    EXPECT_EQ(planStage(oneStage(kMonoConditionalController, options), 0).layout, controller::monoLayout(conditional));
    EXPECT_EQ(planStage(oneStage(controller::kMonoLayout, options), 0).layout, controller::monoLayout(options));
    EXPECT_EQ(planStage(oneStage(controller::kL1L2L3Layout, options), 0).layout, controller::l1l2l3Layout(options));
    // Any other name: the embedded layouts' error, listing them.
    try {
        (void)planStage(oneStage("L2", options), 0);
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_EQ(
            std::string(e.what()).rfind("layout \"L2\": expected one of \"mono\", \"mono-conditional\", \"L1\"", 0), 0U)
            << e.what();
    }
}

TEST(StagePlan, PlanStagesIsEachStagesPlanOnceInOrder)
{
    ExperimentConfig experiment = testing_support::tinyLayered("layouts", {});
    experiment.stages[2].connectionLayers = true;
    const std::vector<StagePlan> plans = planStages(experiment);
    ASSERT_EQ(plans.size(), 3u);
    for (int s = 0; s < 3; ++s) {
        const StagePlan one = planStage(experiment, s);
        const StagePlan& all = plans[static_cast<std::size_t>(s)];
        EXPECT_EQ(all.index, s);
        EXPECT_EQ(all.layout, one.layout) << s;
        EXPECT_EQ(all.mutableLayers, one.mutableLayers) << s;
        EXPECT_EQ(all.inheritedFrom, one.inheritedFrom) << s;
        EXPECT_EQ(all.freshGates, one.freshGates) << s;
        EXPECT_EQ(all.config.name, experiment.stages[static_cast<std::size_t>(s)].name);
    }
    EXPECT_EQ(plans[0].layout, controller::l1Layout());
    // Connection pairs only where the stage evolves connection layers.
    EXPECT_TRUE(plans[1].layout.connectionPairs.empty());
    EXPECT_EQ(plans[2].layout.connectionPairs, controller::l1l2l3Layout().connectionPairs);
    EXPECT_THROW((void)planStage(experiment, 3), std::out_of_range);
}

TEST(StagePlan, MutableLayersAreTheLayersTheStageDoesNotFreeze)
{
    const std::vector<StagePlan> plans = planStages(testing_support::tinyLayered("mutable", {}));
    EXPECT_EQ(plans[0].mutableLayers, (std::vector<bool>{true}));
    EXPECT_EQ(plans[1].mutableLayers, (std::vector<bool>{false, true}));
    EXPECT_EQ(plans[2].mutableLayers, (std::vector<bool>{false, false, true}));
}

TEST(StagePlan, InheritBestCopiesTheLayersOfTheSameNameAndShape)
{
    ExperimentConfig experiment = testing_support::tinyLayered("inherit", {});
    std::vector<StagePlan> plans = planStages(experiment);
    EXPECT_EQ(plans[0].inheritedFrom, (std::vector<int>{-1}));
    EXPECT_EQ(plans[1].inheritedFrom, (std::vector<int>{0, -1}));
    EXPECT_EQ(plans[2].inheritedFrom, (std::vector<int>{0, 1, -1}));
    // The fresh gates are those of the layers not inherited: L2's in the avoidance stage.
    ASSERT_EQ(plans[1].freshGates.size(), 1u);
    EXPECT_EQ(plans[1].freshGates[0].layer, 1);
    EXPECT_TRUE(plans[2].freshGates.empty());  // L2 is inherited, L3 has no gate
    EXPECT_TRUE(plans[0].freshGates.empty());  // L1 has no gate
    // Inherit none: every layer and gate starts fresh.
    experiment.stages[2].inherit = Inherit::None;
    const StagePlan fresh = planStage(experiment, 2);
    EXPECT_EQ(fresh.inheritedFrom, (std::vector<int>{-1, -1, -1}));
    EXPECT_EQ(fresh.freshGates, fresh.layout.subsumptions);
}

TEST(StagePlan, InheritPopulationHasNoFreshGate)
{
    ExperimentConfig experiment = testing_support::tinyLayered("carry", {});
    experiment.stages[2].controller = controller::kL1L2Layout;
    experiment.stages[2].frozen = {controller::kPhototaxisLayer};
    experiment.stages[2].inherit = Inherit::Population;
    experiment.validate();
    const StagePlan plan = planStage(experiment, 2);
    EXPECT_TRUE(plan.freshGates.empty());
    EXPECT_EQ(plan.inheritedFrom, (std::vector<int>{-1, -1}));
}

TEST(StagePlan, TrialContextsAndRetestsComeFromTheStage)
{
    ExperimentConfig experiment = testing_support::tinyLayered("retests", {});
    experiment.world.arenaWidth = 123.0;
    Retest lesioned{"without-avoidance", defaultTask(TaskKind::Phototaxis, 3), 7, {controller::kAvoidanceLayer}};
    experiment.stages[2].retests = {lesioned};
    const StagePlan plan = planStage(experiment, 2);
    EXPECT_EQ(plan.context.world.arenaWidth, 123.0);
    EXPECT_EQ(plan.context.task.kind, TaskKind::Learning);
    EXPECT_EQ(plan.context.task.steps, experiment.stages[2].task.steps);
    ASSERT_EQ(plan.retests.size(), 1u);
    EXPECT_EQ(plan.retests[0].config.name, "without-avoidance");
    EXPECT_EQ(plan.retests[0].config.trials, 7);
    EXPECT_EQ(plan.retests[0].context.task.obstacles, 3);
    EXPECT_EQ(plan.retests[0].context.world.arenaWidth, 123.0);
    EXPECT_EQ(plan.retests[0].lesioned, (std::vector<bool>{false, true, false}));
    const TrialContext other = trialContext(experiment, defaultTask(TaskKind::Phototaxis, 5));
    EXPECT_EQ(other.task.obstacles, 5);
    EXPECT_EQ(other.world.arenaWidth, 123.0);
}

}  // namespace
}  // namespace evolution
