// tests/evolution/experiment_test.cpp: the controllers a stage may name and the stage layouts built from them.
#include "evolution/experiment.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "support/tiny_layered.h"

namespace evolution {
namespace {

TEST(StageControllers, TheListIsTheEmbeddedLayoutsThePaperLayoutsFirst)
{
    const std::vector<std::string> all = controller::embeddedLayoutNames();
    const std::vector<std::string> names(all.begin(), all.begin() + 5);
    EXPECT_EQ(names, (std::vector<std::string>{"mono", "mono-conditional", "L1", "L1+L2", "L1+L2+L3"}));
    EXPECT_TRUE(isStageController("L1+L3"));
    for (const std::string& name : controller::paperLayoutNames()) EXPECT_TRUE(isStageController(name)) << name;
    EXPECT_TRUE(isStageController(kMonoConditionalController));
    EXPECT_FALSE(isStageController("L2"));
    EXPECT_FALSE(isStageController(""));
}

TEST(StageControllers, MonoConditionalIsMonoWithTheConditionalInTheFeedbackSlot)
{
    controller::PaperLayoutOptions options;
    options.monoKind = controller::SynapseKind::Plastic;  // the other options pass through
    controller::PaperLayoutOptions conditional = options;
    conditional.monoConditionalInFeedbackSlot = true;
    EXPECT_EQ(stageControllerLayout(kMonoConditionalController, options), controller::monoLayout(conditional));
    EXPECT_EQ(stageControllerLayout(controller::kMonoLayout, options), controller::monoLayout(options));
    EXPECT_EQ(stageControllerLayout(controller::kL1L2L3Layout, options), controller::l1l2l3Layout(options));
    // Any other name: the embedded layouts' error, listing them.
    try {
        (void)stageControllerLayout("L2", options);
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("layout \"L2\": expected one of \"mono\", \"mono-conditional\", \"L1\"", 0), 0U)
            << e.what();
    }
}

TEST(StageLayouts, EachStagesLayoutOnceInOrder)
{
    ExperimentConfig experiment = testing_support::tinyLayered("layouts", {});
    experiment.stages[2].connectionLayers = true;
    const std::vector<controller::ControllerLayout> layouts = stageLayouts(experiment);
    ASSERT_EQ(layouts.size(), 3u);
    for (int s = 0; s < 3; ++s) EXPECT_EQ(layouts[static_cast<std::size_t>(s)], stageLayout(experiment, s)) << s;
    EXPECT_EQ(layouts[0], controller::l1Layout());
    // Connection pairs only where the stage evolves connection layers.
    EXPECT_TRUE(layouts[1].connectionPairs.empty());
    EXPECT_EQ(layouts[2].connectionPairs, controller::l1l2l3Layout().connectionPairs);
}

TEST(StageLayouts, MutableLayersFromTheStageAndItsLayout)
{
    const ExperimentConfig experiment = testing_support::tinyLayered("mutable", {});
    const controller::ControllerLayout layout = stageLayout(experiment, 2);
    EXPECT_EQ(stageMutableLayers(experiment.stages[2], layout), (std::vector<bool>{false, false, true}));
    EXPECT_EQ(stageMutableLayers(experiment, 2), stageMutableLayers(experiment.stages[2], layout));
    EXPECT_EQ(stageMutableLayers(experiment, 1), (std::vector<bool>{false, true}));
}

} // namespace
} // namespace evolution
