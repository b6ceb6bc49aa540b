// tests/controller/paper_layouts_test.cpp: the paper's four controllers as data.
#include "controller/paper_layouts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>

#include "common/error.h"
#include "common/rng.h"

namespace controller {
namespace {

std::vector<int> geneCounts(const ControllerLayout& layout)
{
    std::vector<int> counts;
    for (const LayerSpec& spec : layout.layers) counts.push_back(synapseCount(spec.shape));
    return counts;
}

InputSource ext(int index) { return InputSource{InputSource::Kind::External, index, 0, {}}; }

TEST(PaperLayouts, GeneCounts)
{
    EXPECT_EQ(geneCounts(monoLayout()), (std::vector<int>{66}));
    EXPECT_EQ(geneCounts(l1Layout()), (std::vector<int>{18}));
    EXPECT_EQ(geneCounts(l1l2Layout()), (std::vector<int>{18, 12}));
    EXPECT_EQ(geneCounts(l1l2l3Layout()), (std::vector<int>{18, 12, 10}));
}

TEST(PaperLayouts, OptionsChangeTheShapes)
{
    PaperLayoutOptions o;
    o.l2Bias = false;
    EXPECT_EQ(geneCounts(l1l2Layout(o)), (std::vector<int>{18, 9}));
    o = {};
    o.l2Hidden = 2;
    EXPECT_EQ(geneCounts(l1l2l3Layout(o)), (std::vector<int>{18, 14, 10}));
    o = {};
    o.l3Kind = SynapseKind::Fixed;
    o.monoKind = SynapseKind::Plastic;
    EXPECT_EQ(l1l2l3Layout(o).layers[2].shape.kind, SynapseKind::Fixed);
    EXPECT_EQ(monoLayout(o).layers[0].shape.kind, SynapseKind::Plastic);
    EXPECT_EQ(monoLayout().layers[0].shape.kind, SynapseKind::Hybrid);
    EXPECT_EQ(l1l2l3Layout().layers[2].shape.kind, SynapseKind::Hybrid);
}

TEST(PaperLayouts, MonoInputsAndConditionalSlot)
{
    const ControllerLayout mono = monoLayout();
    ASSERT_EQ(mono.layers.size(), 1U);
    EXPECT_EQ(mono.layers[0].shape, (LayerShape{8, 6, 2, SynapseKind::Hybrid, true}));
    EXPECT_EQ(mono.layers[0].inputs,
              (std::vector<InputSource>{ext(kLightA), ext(kLightB), ext(kIrLeft), ext(kIrCentre), ext(kIrRight),
                                        ext(kContactA), ext(kContactB), ext(kFeedback)}));
    PaperLayoutOptions o;
    o.monoConditionalInFeedbackSlot = true;
    EXPECT_EQ(monoLayout(o).layers[0].inputs[7], ext(kConditional));
    EXPECT_EQ(mono.externalInputs, kExternalInputCount);
    EXPECT_TRUE(mono.subsumptions.empty());
    EXPECT_TRUE(mono.connectionPairs.empty());
}

TEST(PaperLayouts, LayeredWiring)
{
    const ControllerLayout l1 = l1Layout();
    EXPECT_EQ(l1.layers[0].name, "phototaxis");
    EXPECT_EQ(l1.layers[0].shape, (LayerShape{3, 3, 2, SynapseKind::Fixed, true}));
    EXPECT_EQ(l1.layers[0].inputs, (std::vector<InputSource>{ext(kLightA), ext(kLightB), ext(kConditional)}));

    const ControllerLayout l12 = l1l2Layout();
    EXPECT_EQ(l12.layers[1].name, "avoidance");
    EXPECT_EQ(l12.layers[1].shape, (LayerShape{3, 0, 3, SynapseKind::Fixed, true}));
    EXPECT_EQ(l12.layers[1].inputs, (std::vector<InputSource>{ext(kIrLeft), ext(kIrCentre), ext(kIrRight)}));
    EXPECT_EQ(l12.subsumptions, (std::vector<Subsumption>{Subsumption{1, 2, 0.5}}));
    EXPECT_EQ(l12.motorLayer, 0);
    EXPECT_EQ(l12.connectionPairs, (std::vector<std::pair<int, int>>{{1, 0}}));

    const ControllerLayout l123 = l1l2l3Layout();
    EXPECT_EQ(l123.layers[2].name, "learning");
    EXPECT_EQ(l123.layers[2].shape, (LayerShape{3, 2, 1, SynapseKind::Hybrid, true}));
    EXPECT_EQ(l123.layers[2].inputs, (std::vector<InputSource>{ext(kFeedback), ext(kContactA), ext(kContactB)}));
    EXPECT_EQ(l123.layers[0].inputs[2], (InputSource{InputSource::Kind::LayerOutput, 0, 2, {}}));
    EXPECT_EQ(l123.connectionPairs, (std::vector<std::pair<int, int>>{{2, 1}, {1, 0}}));
    EXPECT_EQ(l123.signedExternalInputs, (std::vector<int>{kFeedback}));
}

TEST(PaperLayouts, LookupByName)
{
    EXPECT_EQ(paperLayoutNames(), (std::vector<std::string>{"mono", "L1", "L1+L2", "L1+L2+L3"}));
    for (const std::string& name : paperLayoutNames()) EXPECT_NO_THROW(paperLayout(name).validate()) << name;
    EXPECT_EQ(paperLayout("L1+L2"), l1l2Layout());
    try {
        (void)paperLayout("L2");
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("mono, L1, L1+L2, L1+L2+L3"), std::string::npos) << e.what();
    }
}

TEST(PaperLayouts, NamesAreTheConstants)
{
    // The spellings files hold are pinned by the literals above; code names them through the constants.
    EXPECT_EQ(paperLayoutNames(), (std::vector<std::string>{kMonoLayout, kL1Layout, kL1L2Layout, kL1L2L3Layout}));
    EXPECT_EQ(paperLayout(kMonoLayout), monoLayout());
    EXPECT_EQ(paperLayout(kL1Layout), l1Layout());
    EXPECT_EQ(paperLayout(kL1L2L3Layout), l1l2l3Layout());
    EXPECT_EQ(monoLayout().layers[0].name, kMonoLayer);
    const ControllerLayout full = l1l2l3Layout();
    EXPECT_EQ(full.layers[0].name, kPhototaxisLayer);
    EXPECT_EQ(full.layers[1].name, kAvoidanceLayer);
    EXPECT_EQ(full.layers[2].name, kLearningLayer);
}

TEST(PaperLayouts, RandomControllersBuildAndStayInRange)
{
    common::Rng rng(4);
    for (const std::string& name : paperLayoutNames()) {
        const ControllerLayout layout = paperLayout(name);
        ControllerGenome g;
        for (const LayerSpec& spec : layout.layers) {
            LayerGenome l;
            l.shape = spec.shape;
            for (int i = 0; i < synapseCount(spec.shape); ++i) {
                SynapseGene s;
                s.weight = rng.uniform(-2.0, 2.0);
                s.plastic = spec.shape.kind == SynapseKind::Hybrid && rng.bernoulli(0.5);
                s.rule = static_cast<PlasticRule>(rng.below(4));
                s.rateIndex = static_cast<std::uint8_t>(rng.below(4));
                l.synapses.push_back(s);
            }
            g.layers.push_back(l);
        }
        const Controller ctrl = Controller::build(layout, g);
        ControllerState st = makeState(ctrl);
        resetLife(ctrl, st, rng);
        for (int t = 0; t < 50; ++t) {
            double in[kExternalInputCount];
            for (double& x : in) x = rng.uniform();
            const ControlOutput out = step(ctrl, st, in);
            ASSERT_LT(std::fabs(out.left), 1.0) << name;
            ASSERT_LT(std::fabs(out.right), 1.0) << name;
        }
    }
}

}  // namespace
}  // namespace controller
