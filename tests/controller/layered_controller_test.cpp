// tests/controller/layered_controller_test.cpp: building, the top-down step, connection layers, the switch in a step.
#include "controller/layered_controller.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <optional>
#include <string>

#include "common/error.h"
#include "common/rng.h"
#include "controller/paper_layouts.h"

// Counts operator new calls in this test binary, to check that Controller::step does not allocate.
// (Test instrumentation only; Eigen allocates through malloc, but step uses no Eigen temporaries.)
namespace {
std::atomic<long> gNewCalls{0};
}  // namespace
// GCC flags free() on a pointer from a replaced operator new as a mismatch; here the pair is ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n)
{
    gNewCalls.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
    throw std::bad_alloc();
}
// The nothrow pair too: the strict JSON reader's memory probe (layouts are read through it) allocates with
// `new (std::nothrow)` and frees with plain delete, which is ours, so its allocation must be ours as well.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept
{
    gNewCalls.fetch_add(1, std::memory_order_relaxed);
    return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace controller {
namespace {

constexpr double kTol = 1e-12;

/// All-zero fixed genes for every layer of a layout.
ControllerGenome zeroGenome(const ControllerLayout& layout)
{
    ControllerGenome g;
    for (const LayerSpec& spec : layout.layers) {
        LayerGenome lg;
        lg.shape = spec.shape;
        lg.synapses.resize(static_cast<std::size_t>(synapseCount(spec.shape)));
        g.layers.push_back(lg);
    }
    return g;
}

/// Gene index of the first synapse layer (target unit, source input; the bias is source `inputs`).
int firstGene(const LayerShape& s, int target, int source) { return target * (s.inputs + (s.bias ? 1 : 0)) + source; }
/// Gene index of the hidden->output synapse (output, hidden).
int secondGene(const LayerShape& s, int output, int hidden)
{
    return s.hidden * (s.inputs + (s.bias ? 1 : 0)) + output * s.hidden + hidden;
}

void setFirst(ControllerGenome& g, int layer, int target, int source, double w)
{
    LayerGenome& l = g.layers[std::size_t(layer)];
    l.synapses[std::size_t(firstGene(l.shape, target, source))].weight = w;
}
void setSecond(ControllerGenome& g, int layer, int output, int hidden, double w)
{
    LayerGenome& l = g.layers[std::size_t(layer)];
    l.synapses[std::size_t(secondGene(l.shape, output, hidden))].weight = w;
}

std::string buildError(const ControllerLayout& layout, const ControllerGenome& genome)
{
    try {
        (void)Controller::build(layout, genome);
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

/// L1 + L2 with hand-set weights: L1 h0 = tanh(bias), o0 = tanh(h0), o1 = -tanh(h0); L2 wheels
/// tanh(+-0.5 bias) and gate = tanh(IR centre).
ControllerGenome switchGenome(const ControllerLayout& layout)
{
    ControllerGenome g = zeroGenome(layout);
    setFirst(g, 0, 0, 3, 1.0);
    setSecond(g, 0, 0, 0, 1.0);
    setSecond(g, 0, 1, 0, -1.0);
    setFirst(g, 1, 0, 3, 0.5);
    setFirst(g, 1, 1, 3, -0.5);
    setFirst(g, 1, 2, 1, 1.0);  // IR centre -> gate
    return g;
}

TEST(Switch, ThresholdViaAFullStep)
{
    const ControllerLayout layout = l1l2Layout();
    const Controller ctrl = Controller::build(layout, switchGenome(layout));
    ControllerState st = makeState(ctrl);
    common::Rng rng(1);
    resetLife(ctrl, st, rng);
    double in[kExternalInputCount] = {};
    in[kIrCentre] = std::atanh(0.49);  // gate = 0.49
    ControlOutput out = step(ctrl, st, in);
    EXPECT_NEAR(st.layers[1].output[2], 0.49, 1e-12);
    EXPECT_EQ(out.drivingLayer, 0);
    EXPECT_NEAR(out.left, std::tanh(std::tanh(1.0)), kTol);  // 0.6420
    EXPECT_NEAR(out.right, -std::tanh(std::tanh(1.0)), kTol);
    in[kIrCentre] = std::atanh(0.51);  // gate = 0.51
    out = step(ctrl, st, in);
    EXPECT_EQ(out.drivingLayer, 1);
    EXPECT_NEAR(out.left, std::tanh(0.5), kTol);  // 0.4621
    EXPECT_NEAR(out.right, -std::tanh(0.5), kTol);
}

TEST(Switch, LesionedAvoidanceNeverDrives)
{
    const ControllerLayout layout = l1l2Layout();
    const Controller ctrl = Controller::build(layout, switchGenome(layout), {}, {false, true});
    ControllerState st = makeState(ctrl);
    double in[kExternalInputCount] = {};
    in[kIrCentre] = 3.0;  // gate would be tanh(3) = 0.995
    const ControlOutput out = step(ctrl, st, in);
    EXPECT_EQ(out.drivingLayer, 0);
    EXPECT_EQ(st.layers[1].output[2], 0.0);
    EXPECT_NEAR(out.left, std::tanh(std::tanh(1.0)), kTol);
}

TEST(LayeredStep, LearningOutputReachesConditionalInputInTheSameStep)
{
    const ControllerLayout layout = l1l2l3Layout();
    ControllerGenome g = zeroGenome(layout);
    setFirst(g, 2, 0, 1, 2.0);   // L3: contact A -> h0 = 2
    setSecond(g, 2, 0, 0, 2.0);  // L3: h0 -> o = 2
    setFirst(g, 0, 0, 2, 2.0);   // L1: conditional -> h0 = 2
    setSecond(g, 0, 0, 0, 2.0);  // L1: h0 -> o0 = 2
    const Controller ctrl = Controller::build(layout, g);
    ControllerState st = makeState(ctrl);
    double in[kExternalInputCount] = {};
    in[kContactA] = 1.0;
    in[kConditional] = -1.0;  // the external conditional must be ignored by L1 in this layout
    const ControlOutput out = step(ctrl, st, in);
    // L3: o = tanh(2 tanh(2)) = tanh(1.92806) = 0.95843; L1: left = tanh(2 tanh(2 * 0.95843)) = 0.9608
    const double l3 = std::tanh(2.0 * std::tanh(2.0));
    EXPECT_NEAR(st.layers[2].output[0], l3, kTol);
    EXPECT_EQ(st.layers[0].input[2], st.layers[2].output[0]);
    EXPECT_EQ(out.drivingLayer, 0);
    EXPECT_NEAR(out.left, std::tanh(2.0 * std::tanh(2.0 * l3)), kTol);
    EXPECT_EQ(out.right, 0.0);
}

TEST(ConditionalReading, ThresholdIsStrictlyAboveOneHalf)
{
    const std::optional<double> binary = kBinaryReadingThreshold;
    EXPECT_EQ(readLayerOutput(0.5, binary), 0.0);  // the gate's rule: above, not at
    EXPECT_EQ(readLayerOutput(0.5000001, binary), 1.0);
    EXPECT_EQ(readLayerOutput(-1.0, binary), 0.0);
    EXPECT_EQ(readLayerOutput(1.0, binary), 1.0);
    EXPECT_EQ(readLayerOutput(0.0, binary), 0.0);
    // Raw: the value itself, bit for bit.
    for (double v : {0.5, 0.5000001, -1.0, 1.0, -0.3141592653589793}) EXPECT_EQ(readLayerOutput(v, std::nullopt), v);
    EXPECT_EQ(toString(ConditionalReading::Binary), std::string("binary"));
    EXPECT_EQ(parseConditionalReading("raw"), ConditionalReading::Raw);
    try {
        parseConditionalReading("half");
        ADD_FAILURE() << "no error";
    } catch (const common::Error& e) {
        EXPECT_STREQ(e.what(), "expected \"binary\" or \"raw\", got \"half\"");
    }
}

TEST(ConditionalReading, BinaryLayoutThresholdsOnlyTheLayerOutputInput)
{
    PaperLayoutOptions binary;
    binary.conditionalReading = ConditionalReading::Binary;
    const ControllerLayout layout = l1l2l3Layout(binary);
    ASSERT_EQ(layout.layers[0].inputs[2].kind, InputSource::Kind::LayerOutput);
    EXPECT_EQ(layout.layers[0].inputs[2].threshold, std::optional<double>(0.5));
    for (const LayerSpec& spec : layout.layers)
        for (const InputSource& in : spec.inputs) {
            if (in.kind == InputSource::Kind::External) {
                EXPECT_FALSE(in.threshold);
            }
        }
    // Raw (the options' default): no threshold anywhere, the layout as it was before the option.
    for (const LayerSpec& spec : l1l2l3Layout().layers) {
        for (const InputSource& in : spec.inputs) {
            EXPECT_FALSE(in.threshold);
        }
    }
    // Layouts without a layer-to-layer input are the same under both readings.
    EXPECT_EQ(l1l2Layout(binary), l1l2Layout());
}

TEST(ConditionalReading, BinaryStepFeedsZeroOrOneToTheConditionalInput)
{
    PaperLayoutOptions binary;
    binary.conditionalReading = ConditionalReading::Binary;
    const ControllerLayout layout = l1l2l3Layout(binary);
    ControllerGenome g = zeroGenome(layout);
    setFirst(g, 2, 0, 1, 2.0);   // L3: contact A -> h0
    setSecond(g, 2, 0, 0, 2.0);  // L3: h0 -> o
    setFirst(g, 0, 0, 2, 2.0);   // L1: conditional -> h0
    setSecond(g, 0, 0, 0, 2.0);  // L1: h0 -> o0
    const Controller ctrl = Controller::build(layout, g);
    ControllerState st = makeState(ctrl);
    double in[kExternalInputCount] = {};
    in[kContactA] = 1.0;  // L3 o = tanh(2 tanh(2)) = 0.95843 > 0.5: L1 reads 1
    ControlOutput out = step(ctrl, st, in);
    EXPECT_NEAR(st.layers[2].output[0], std::tanh(2.0 * std::tanh(2.0)), kTol);
    EXPECT_EQ(st.layers[0].input[2], 1.0);
    EXPECT_NEAR(out.left, std::tanh(2.0 * std::tanh(2.0)), kTol);  // tanh(2 tanh(2 * 1)) = 0.9584
    in[kContactA] = -1.0;  // L3 o = -0.95843: L1 reads 0, not the negative value the raw reading passes
    out = step(ctrl, st, in);
    EXPECT_EQ(st.layers[0].input[2], 0.0);
    EXPECT_EQ(out.left, 0.0);
    in[kContactA] = 0.2;  // L3 o = tanh(2 tanh(0.4)) = 0.6401 > 0.5: 1
    step(ctrl, st, in);
    EXPECT_EQ(st.layers[0].input[2], 1.0);
    in[kContactA] = 0.1;  // L3 o = tanh(2 tanh(0.2)) = 0.3738: 0
    step(ctrl, st, in);
    EXPECT_EQ(st.layers[0].input[2], 0.0);
}

TEST(ConditionalReading, ValidateRejectsAThresholdOnAnExternalInputOrOutsideTanhRange)
{
    auto err = [](const ControllerLayout& l) {
        try {
            l.validate();
        } catch (const common::Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    ControllerLayout l = l1l2l3Layout();
    l.layers[0].inputs[0].threshold = 0.5;
    EXPECT_NE(err(l).find("input 0: a threshold on an external input"), std::string::npos) << err(l);
    l = l1l2l3Layout();
    l.layers[0].inputs[2].threshold = 1.0;
    EXPECT_NE(err(l).find("input 2: threshold 1.000000 outside (-1, 1)"), std::string::npos) << err(l);
    l.layers[0].inputs[2].threshold = 0.25;
    EXPECT_EQ(err(l), "");
}

TEST(LayeredStep, LesionedLearningLayerFeedsZero)
{
    const ControllerLayout layout = l1l2l3Layout();
    ControllerGenome g = zeroGenome(layout);
    setFirst(g, 2, 0, 1, 2.0);
    setSecond(g, 2, 0, 0, 2.0);
    setFirst(g, 0, 0, 2, 2.0);
    setSecond(g, 0, 0, 0, 2.0);
    const Controller ctrl = Controller::build(layout, g, {}, {false, false, true});
    ControllerState st = makeState(ctrl);
    double in[kExternalInputCount] = {};
    in[kContactA] = 1.0;
    const ControlOutput out = step(ctrl, st, in);
    EXPECT_EQ(st.layers[2].output[0], 0.0);
    EXPECT_EQ(out.left, 0.0);
}

TEST(ConnectionLayerStep, InjectionActsInTheSameStep)
{
    const ControllerLayout layout = l1l2Layout();
    ControllerGenome g = zeroGenome(layout);
    setFirst(g, 1, 0, 3, 0.5);   // L2 output 0 = tanh(0.5 bias) = 0.4621
    setSecond(g, 0, 1, 0, 1.0);  // L1: h0 -> o1 = 1
    // L2 units: inputs 0..2 (IR l, c, r), outputs 3..5. L1 targets: hidden 0..2, outputs 3..4.
    g.connectionLayers = {ConnectionLayer{1, 0, {Connection{1, 3, 1.5}, Connection{3, 0, 2.0}}}};
    const Controller ctrl = Controller::build(layout, g);
    ControllerState st = makeState(ctrl);
    double in[kExternalInputCount] = {};
    in[kIrCentre] = 0.4;
    ControlOutput out = step(ctrl, st, in);
    // o0 = tanh(0 + 1.5 * IR centre) = tanh(0.6) = 0.5370
    EXPECT_NEAR(out.left, std::tanh(0.6), kTol);
    // h0 = tanh(2 * L2 o0) = tanh(2 tanh(0.5)) = tanh(0.9242); o1 = tanh(h0) = 0.6205
    EXPECT_NEAR(st.layers[0].hidden[0], std::tanh(2.0 * std::tanh(0.5)), kTol);
    EXPECT_NEAR(out.right, std::tanh(std::tanh(2.0 * std::tanh(0.5))), kTol);
    // Nothing carries over: with IR centre 0 the first connection adds nothing.
    in[kIrCentre] = 0.0;
    out = step(ctrl, st, in);
    EXPECT_NEAR(out.left, 0.0, kTol);
}

TEST(ConnectionLayerStep, FromLearningLayerHiddenUnit)
{
    const ControllerLayout layout = l1l2l3Layout();
    ControllerGenome g = zeroGenome(layout);
    setFirst(g, 2, 1, 3, 1.0);  // L3 h1 = tanh(bias) = tanh(1)
    // L3 units: inputs 0..2, hidden 3..4, output 5. L2 targets: outputs 0..2 (no hidden). Target 2: gate.
    g.connectionLayers = {ConnectionLayer{2, 1, {Connection{4, 2, 2.0}}}, ConnectionLayer{1, 0, {}}};
    const Controller ctrl = Controller::build(layout, g);
    ControllerState st = makeState(ctrl);
    const double in[kExternalInputCount] = {};
    const ControlOutput out = step(ctrl, st, in);
    // gate = tanh(2 tanh(1)) = 0.909 > 0.5: L2 drives
    EXPECT_NEAR(st.layers[1].output[2], std::tanh(2.0 * std::tanh(1.0)), kTol);
    EXPECT_EQ(out.drivingLayer, 1);
}

TEST(ControllerBuild, WrongLayerCount)
{
    const ControllerLayout layout = l1l2Layout();
    ControllerGenome g = zeroGenome(layout);
    g.layers.pop_back();
    EXPECT_NE(buildError(layout, g).find("expected 2 layers, got 1"), std::string::npos) << buildError(layout, g);
}

TEST(ControllerBuild, WrongGeneCountNamesTheLayer)
{
    const ControllerLayout layout = l1l2Layout();
    ControllerGenome g = zeroGenome(layout);
    g.layers[0].synapses.pop_back();
    EXPECT_NE(buildError(layout, g).find("layer 'phototaxis': expected 18, got 17"), std::string::npos)
        << buildError(layout, g);
    g = zeroGenome(layout);
    g.layers[1].synapses.push_back(SynapseGene{});
    EXPECT_NE(buildError(layout, g).find("layer 'avoidance': expected 12, got 13"), std::string::npos)
        << buildError(layout, g);
}

TEST(ControllerBuild, ShapeMismatch)
{
    const ControllerLayout layout = l1l2Layout();
    ControllerGenome g = zeroGenome(layout);
    g.layers[1].shape.bias = false;
    g.layers[1].synapses.resize(9);
    EXPECT_NE(buildError(layout, g).find("layer 'avoidance': genome shape differs"), std::string::npos);
}

TEST(ControllerBuild, ConnectionOnAPairNotAllowed)
{
    const ControllerLayout layout = l1l2l3Layout();
    ControllerGenome g = zeroGenome(layout);
    g.connectionLayers = {ConnectionLayer{2, 0, {}}};
    EXPECT_NE(buildError(layout, g).find("connection layer 2->0: pair not allowed"), std::string::npos)
        << buildError(layout, g);
    ControllerLayout noPairs = layout;
    noPairs.connectionPairs.clear();
    g.connectionLayers = {ConnectionLayer{1, 0, {}}};
    EXPECT_NE(buildError(noPairs, g).find("connection layer 1->0: pair not allowed"), std::string::npos);
}

TEST(ControllerBuild, ConnectionEndpointsOutOfRange)
{
    const ControllerLayout layout = l1l2l3Layout();
    ControllerGenome g = zeroGenome(layout);
    g.connectionLayers = {ConnectionLayer{1, 0, {Connection{6, 0, 0.1}}}};  // L2 has 6 source units: 0..5
    EXPECT_NE(buildError(layout, g).find("source 6 outside [0, 6)"), std::string::npos) << buildError(layout, g);
    g.connectionLayers = {ConnectionLayer{2, 1, {Connection{0, 3, 0.1}}}};  // L2 has 3 target units
    EXPECT_NE(buildError(layout, g).find("target 3 outside [0, 3)"), std::string::npos) << buildError(layout, g);
    g.connectionLayers = {ConnectionLayer{2, 1, {Connection{0, 0, 2.5}}}};
    EXPECT_NE(buildError(layout, g).find("weight"), std::string::npos) << buildError(layout, g);
    g.connectionLayers = {ConnectionLayer{1, 0, {}}, ConnectionLayer{1, 0, {}}};
    EXPECT_NE(buildError(layout, g).find("listed twice"), std::string::npos) << buildError(layout, g);
}

TEST(ControllerBuild, LesionVectorSize)
{
    const ControllerLayout layout = l1l2Layout();
    EXPECT_THROW((void)Controller::build(layout, zeroGenome(layout), {}, {true}), common::Error);
}

TEST(ControllerLayout, ValidateRejectsBadWiring)
{
    auto err = [](const ControllerLayout& l) {
        try {
            l.validate();
        } catch (const common::Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(err(l1l2l3Layout()), "");
    ControllerLayout l = l1l2l3Layout();
    l.layers[2].inputs[0] = InputSource{InputSource::Kind::LayerOutput, 0, 0, {}};  // from a lower layer
    EXPECT_NE(err(l).find("not a higher layer"), std::string::npos) << err(l);
    l = l1l2l3Layout();
    l.layers[0].inputs[0].index = 9;
    EXPECT_NE(err(l).find("external index 9"), std::string::npos) << err(l);
    l = l1l2l3Layout();
    l.subsumptions[0].gateOutput = 3;
    EXPECT_NE(err(l).find("gateOutput 3"), std::string::npos) << err(l);
    l = l1l2l3Layout();
    l.motorLayer = 2;  // L3 has one output
    EXPECT_NE(err(l).find("fewer than 2 outputs"), std::string::npos) << err(l);
    l = l1l2l3Layout();
    l.connectionPairs.push_back({0, 1});
    EXPECT_NE(err(l).find("higher to a lower"), std::string::npos) << err(l);
    l = l1l2l3Layout();
    l.layers[1].inputs.pop_back();
    EXPECT_NE(err(l).find("'avoidance'"), std::string::npos) << err(l);
}

TEST(ControllerLayout, ConnectionEndpointSizes)
{
    const ControllerLayout layout = l1l2l3Layout();
    const ConnectionEndpoints a = connectionEndpoints(layout, 2, 1);
    EXPECT_EQ(a.sourceUnits, 6);  // L3: 3 inputs + 2 hidden + 1 output
    EXPECT_EQ(a.targetUnits, 3);  // L2: 0 hidden + 3 outputs
    const ConnectionEndpoints b = connectionEndpoints(layout, 1, 0);
    EXPECT_EQ(b.sourceUnits, 6);  // L2: 3 inputs + 3 outputs
    EXPECT_EQ(b.targetUnits, 5);  // L1: 3 hidden + 2 outputs
}

/// A random genome for a layout (weights U[-2, 2], hybrid types 50/50).
ControllerGenome randomGenome(const ControllerLayout& layout, common::Rng& rng)
{
    ControllerGenome g = zeroGenome(layout);
    for (LayerGenome& l : g.layers) {
        for (SynapseGene& s : l.synapses) {
            s.weight = rng.uniform(-2.0, 2.0);
            s.sign = rng.bernoulli(0.5) ? 1 : -1;
            s.rule = static_cast<PlasticRule>(rng.below(4));
            s.rateIndex = static_cast<std::uint8_t>(rng.below(4));
            s.plastic = l.shape.kind == SynapseKind::Hybrid && rng.bernoulli(0.5);
        }
    }
    return g;
}

TEST(ControllerLife, EqualSeedsGiveEqualStatesAndTrajectories)
{
    const ControllerLayout layout = l1l2l3Layout();
    common::Rng gen(31);
    ControllerGenome g = randomGenome(layout, gen);
    g.connectionLayers = {ConnectionLayer{2, 1, {Connection{5, 1, 0.7}}},
                          ConnectionLayer{1, 0, {Connection{2, 4, -1.1}}}};
    const Controller ctrl = Controller::build(layout, g);
    ControllerState a = makeState(ctrl);
    ControllerState b = makeState(ctrl);
    common::Rng ra(1234);
    common::Rng rb(1234);
    resetLife(ctrl, a, ra);
    resetLife(ctrl, b, rb);
    for (std::size_t i = 0; i < a.layers.size(); ++i) {
        EXPECT_EQ(a.layers[i].firstW, b.layers[i].firstW);
        EXPECT_EQ(a.layers[i].secondW, b.layers[i].secondW);
    }
    for (int t = 0; t < 200; ++t) {
        double in[kExternalInputCount];
        for (double& x : in) x = gen.uniform();
        in[kFeedback] = gen.bernoulli(0.1) ? -1.0 : 0.0;
        const ControlOutput oa = step(ctrl, a, in);
        const ControlOutput ob = step(ctrl, b, in);
        ASSERT_EQ(oa.left, ob.left);
        ASSERT_EQ(oa.right, ob.right);
        ASSERT_EQ(oa.drivingLayer, ob.drivingLayer);
    }
    EXPECT_EQ(a.layers[2].firstW, b.layers[2].firstW);
}

TEST(ControllerStep, DoesNotAllocate)
{
    const ControllerLayout layout = l1l2l3Layout();
    common::Rng gen(8);
    ControllerGenome g = randomGenome(layout, gen);
    g.connectionLayers = {ConnectionLayer{2, 1, {Connection{5, 1, 0.7}}},
                          ConnectionLayer{1, 0, {Connection{2, 4, -1.1}}}};
    const Controller ctrl = Controller::build(layout, g);
    const long beforeMake = gNewCalls.load();
    ControllerState st = makeState(ctrl);
    EXPECT_GT(gNewCalls.load(), beforeMake);  // the counter is live
    resetLife(ctrl, st, gen);
    double in[kExternalInputCount] = {0.5, 0.2, 0.1, 0.0, 0.3, 1.0, 0.0, -1.0, 0.0};
    const long before = gNewCalls.load();
    double sum = 0.0;
    for (int t = 0; t < 100; ++t) sum += step(ctrl, st, in).left;
    EXPECT_EQ(gNewCalls.load(), before);
    EXPECT_TRUE(std::isfinite(sum));
}

TEST(ControllerStep, BinaryReadingDoesNotAllocate)
{
    PaperLayoutOptions binary;
    binary.conditionalReading = ConditionalReading::Binary;
    const ControllerLayout layout = l1l2l3Layout(binary);
    common::Rng gen(8);
    const Controller ctrl = Controller::build(layout, randomGenome(layout, gen));
    ControllerState st = makeState(ctrl);
    resetLife(ctrl, st, gen);
    double in[kExternalInputCount] = {0.5, 0.2, 0.1, 0.0, 0.3, 1.0, 0.0, -1.0, 0.0};
    const long before = gNewCalls.load();
    double sum = 0.0;
    for (int t = 0; t < 100; ++t) sum += step(ctrl, st, in).left;
    EXPECT_EQ(gNewCalls.load(), before);
    EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace controller
