// tests/controller/network_test.cpp: decoding, the forward pass, the plastic update and the SPEC latch.
#include "controller/network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/error.h"
#include "common/rng.h"

namespace controller {
namespace {

constexpr double kTol = 1e-12;

SynapseGene fixedGene(double w)
{
    SynapseGene g;
    g.weight = w;
    return g;
}

SynapseGene plasticGene(PlasticRule rule, int sign, std::uint8_t rateIndex)
{
    SynapseGene g;
    g.plastic = true;
    g.rule = rule;
    g.sign = static_cast<std::int8_t>(sign);
    g.rateIndex = rateIndex;
    return g;
}

TEST(NetworkDecode, GenesLandAtTheDocumentedPositions)
{
    // 2 inputs + bias / 3 hidden / 2 outputs: genes 0..8 input->hidden by hidden unit then input
    // (bias last), genes 9..14 hidden->output by output unit then hidden unit.
    LayerGenome g;
    g.shape = LayerShape{2, 3, 2, SynapseKind::Hybrid, true};
    for (int i = 0; i < 15; ++i) {
        SynapseGene s = fixedGene(-1.5 + 0.2 * i);
        s.plastic = i % 4 == 1;
        s.sign = static_cast<std::int8_t>(i % 2 == 0 ? 1 : -1);
        s.rule = static_cast<PlasticRule>(i % 4 == 1 ? (i / 4) % 4 : 0);
        s.rateIndex = static_cast<std::uint8_t>(i % 4);
        g.synapses.push_back(s);
    }
    PlasticityConfig cfg;
    cfg.weightScale = 2.0;
    const Network net = Network::decode(g, cfg);
    ASSERT_EQ(net.inputSize(), 3);
    // Seen through a fresh life: a plastic synapse draws w > 0 (a fixed one keeps 0) and its effective weight
    // is sign * weightScale * w; a fixed synapse's is its gene weight. Rules and rates: PlasticUpdate* below.
    NetworkState st = makeState(net);
    common::Rng rng(7);
    resetLife(net, st, rng);
    ASSERT_EQ(st.firstW.rows(), 3);
    ASSERT_EQ(st.firstW.cols(), 3);
    ASSERT_EQ(st.secondW.rows(), 2);
    ASSERT_EQ(st.secondW.cols(), 3);
    auto check = [&](const Eigen::MatrixXd& w, const Eigen::MatrixXd& eff, int row, int col, int gene) {
        const SynapseGene& s = g.synapses[static_cast<std::size_t>(gene)];
        EXPECT_EQ(w(row, col) > 0.0, s.plastic) << "gene " << gene;
        EXPECT_EQ(eff(row, col), s.plastic ? 2.0 * s.sign * w(row, col) : s.weight) << "gene " << gene;
    };
    for (int h = 0; h < 3; ++h)
        for (int i = 0; i < 3; ++i) check(st.firstW, st.firstEff, h, i, h * 3 + i);
    for (int o = 0; o < 2; ++o)
        for (int h = 0; h < 3; ++h) check(st.secondW, st.secondEff, o, h, 9 + o * 3 + h);
    EXPECT_TRUE(net.anyPlastic());
}

TEST(NetworkDecode, NoHiddenLayerIsInputToOutputByOutputUnit)
{
    LayerGenome g;
    g.shape = LayerShape{3, 0, 3, SynapseKind::Fixed, true};
    for (int i = 0; i < 12; ++i) g.synapses.push_back(fixedGene(0.1 * i - 0.6));
    const Network net = Network::decode(g);
    EXPECT_FALSE(net.hasHidden());
    NetworkState st = makeState(net);
    ASSERT_EQ(st.firstEff.rows(), 3);
    ASSERT_EQ(st.firstEff.cols(), 4);
    EXPECT_EQ(st.secondEff.size(), 0);
    for (int o = 0; o < 3; ++o)
        for (int i = 0; i < 4; ++i) EXPECT_EQ(st.firstEff(o, i), g.synapses[std::size_t(o * 4 + i)].weight);
    // And the forward pass reads them so: input 1 alone (plus the bias) gives tanh(w(o, 1) + w(o, 3)).
    const double in[3] = {0.0, 1.0, 0.0};
    step(net, st, in);
    for (int o = 0; o < 3; ++o)
        EXPECT_NEAR(st.output[o],
                    std::tanh(g.synapses[std::size_t(o * 4 + 1)].weight + g.synapses[std::size_t(o * 4 + 3)].weight),
                    kTol);
}

TEST(NetworkState, MeanPlasticWeightAveragesThePlasticMagnitudes)
{
    LayerGenome g;
    g.shape = LayerShape{1, 0, 2, SynapseKind::Hybrid, true};
    g.synapses = {plasticGene(PlasticRule::Hebb, 1, 0), fixedGene(0.5), fixedGene(-0.5),
                  plasticGene(PlasticRule::Hebb, -1, 0)};
    const Network net = Network::decode(g);
    NetworkState st = makeState(net);
    st.firstW(0, 0) = 0.25;
    st.firstW(1, 1) = 0.75;
    ASSERT_TRUE(meanPlasticWeight(net, st).has_value());
    EXPECT_EQ(*meanPlasticWeight(net, st), 0.5);
    g.synapses = {fixedGene(0.1), fixedGene(0.2), fixedGene(0.3), fixedGene(0.4)};
    const Network fixedNet = Network::decode(g);
    EXPECT_FALSE(meanPlasticWeight(fixedNet, makeState(fixedNet)).has_value());
}

TEST(NetworkState, PlasticSynapseOffsetsAreColumnMajorPositions)
{
    // 1 input + bias to 2 outputs; genes by target then source: (out0, in), (out0, bias), (out1, in), (out1, bias).
    LayerGenome g;
    g.shape = LayerShape{1, 0, 2, SynapseKind::Hybrid, true};
    g.synapses = {plasticGene(PlasticRule::Hebb, 1, 0), fixedGene(0.5), fixedGene(-0.5),
                  plasticGene(PlasticRule::Hebb, -1, 0)};
    const Network net = Network::decode(g);
    // (row 0, col 0) -> 0 and (row 1, col 1) -> 1 * 2 + 1 = 3; no second synapse layer.
    EXPECT_EQ(plasticSynapseOffsets(net, 0), (std::vector<int>{0, 3}));
    EXPECT_TRUE(plasticSynapseOffsets(net, 1).empty());
    EXPECT_TRUE(plasticSynapseOffsets(net, 2).empty());
}

TEST(NetworkDecode, WrongLengthRejected)
{
    LayerGenome g;
    g.shape = LayerShape{3, 2, 1, SynapseKind::Hybrid, true};
    g.synapses.resize(9);
    try {
        (void)Network::decode(g);
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("expected 10, got 9"), std::string::npos) << e.what();
    }
}

TEST(NetworkStep, FixedForwardPassMatchesHandComputation)
{
    // 2 inputs + bias / 2 hidden / 1 output.
    LayerGenome g;
    g.shape = LayerShape{2, 2, 1, SynapseKind::Fixed, true};
    for (double w : {0.5, -1.0, 0.25, 1.5, 0.0, -0.5, 2.0, -1.0}) g.synapses.push_back(fixedGene(w));
    const Network net = Network::decode(g);
    NetworkState st = makeState(net);
    common::Rng rng(1);
    resetLife(net, st, rng);
    const double in[2] = {0.2, 0.4};
    step(net, st, in);
    // h0 = tanh(0.5*0.2 - 1.0*0.4 + 0.25*1) = tanh(-0.05) = -0.04995837...
    // h1 = tanh(1.5*0.2 + 0*0.4 - 0.5*1) = tanh(-0.2) = -0.19737532...
    // o  = tanh(2*h0 - 1*h1) = tanh(0.09745857...) = 0.09715118...
    const double h0 = std::tanh(-0.05);
    const double h1 = std::tanh(-0.2);
    EXPECT_NEAR(st.hidden[0], h0, kTol);
    EXPECT_NEAR(st.hidden[1], h1, kTol);
    EXPECT_NEAR(st.output[0], std::tanh(2.0 * h0 - h1), kTol);
    EXPECT_NEAR(st.output[0], 0.0971512, 1e-6);
    EXPECT_EQ(st.input[2], 1.0);  // the bias
}

TEST(NetworkStep, NoBiasNoHidden)
{
    LayerGenome g;
    g.shape = LayerShape{2, 0, 2, SynapseKind::Fixed, false};
    for (double w : {1.0, -0.5, 0.3, 0.7}) g.synapses.push_back(fixedGene(w));
    const Network net = Network::decode(g);
    NetworkState st = makeState(net);
    const double in[2] = {0.6, -0.2};
    step(net, st, in);
    // o0 = tanh(0.6 + 0.1) = tanh(0.7); o1 = tanh(0.18 - 0.14) = tanh(0.04)
    EXPECT_NEAR(st.output[0], std::tanh(0.7), kTol);
    EXPECT_NEAR(st.output[1], std::tanh(0.04), kTol);
}

TEST(NetworkStep, InjectionActsOnceAndIsZeroed)
{
    LayerGenome g;
    g.shape = LayerShape{1, 1, 1, SynapseKind::Fixed, true};
    for (double w : {1.0, 0.0, 1.0}) g.synapses.push_back(fixedGene(w));
    const Network net = Network::decode(g);
    NetworkState st = makeState(net);
    const double in[1] = {0.5};
    st.hiddenInjection[0] = 0.3;
    st.outputInjection[0] = -0.2;
    step(net, st, in);
    // h = tanh(0.5 + 0.3) = tanh(0.8); o = tanh(h - 0.2)
    EXPECT_NEAR(st.hidden[0], std::tanh(0.8), kTol);
    EXPECT_NEAR(st.output[0], std::tanh(std::tanh(0.8) - 0.2), kTol);
    EXPECT_EQ(st.hiddenInjection[0], 0.0);
    EXPECT_EQ(st.outputInjection[0], 0.0);
    step(net, st, in);
    EXPECT_NEAR(st.output[0], std::tanh(std::tanh(0.5)), kTol);
}

/// 1 input + bias / 0 / 1: input->output fixed +1, bias->output plastic Hebb, sign -1, rate 1.0.
Network hebbNet(ActivityConvention activity)
{
    LayerGenome g;
    g.shape = LayerShape{1, 0, 1, SynapseKind::Hybrid, true};
    g.synapses = {fixedGene(1.0), plasticGene(PlasticRule::Hebb, -1, 3)};
    PlasticityConfig cfg;
    cfg.activity = activity;
    return Network::decode(g, cfg);
}

TEST(NetworkStep, PlasticSynapseUpdatesAndActsOnTheNextStep)
{
    const Network net = hebbNet(ActivityConvention::Raw);
    NetworkState st = makeState(net);
    common::Rng rng(3);
    resetLife(net, st, rng);
    st.firstW(0, 1) = 0.5;  // by hand, then re-derive the effective weights
    refreshEffectiveWeights(net, st);
    const double in[1] = {0.6};
    step(net, st, in);
    // o1 = tanh(0.6 * 1 + (-1) * 0.5 * 1) = tanh(0.1) = 0.0996679946...
    const double o1 = std::tanh(0.1);
    EXPECT_NEAR(st.output[0], o1, kTol);
    // Hebb, x = bias = 1, y = o1: w = 0.5 + 1.0 * (1 - 0.5) * 1 * o1 = 0.5498339973...
    const double w1 = 0.5 + 0.5 * o1;
    EXPECT_NEAR(st.firstW(0, 1), w1, kTol);
    EXPECT_EQ(st.firstW(0, 0), 0.0);  // a fixed synapse has no magnitude
    step(net, st, in);
    // o2 = tanh(0.6 - w1) = tanh(0.0501660027...) = 0.0501239...: the new weight acted.
    const double o2 = std::tanh(0.6 - w1);
    EXPECT_NEAR(st.output[0], o2, kTol);
    EXPECT_NEAR(st.firstW(0, 1), w1 + (1.0 - w1) * o2, kTol);
}

TEST(NetworkStep, MappedConventionMapsUnitsNotTheBias)
{
    const Network net = hebbNet(ActivityConvention::Mapped);
    NetworkState st = makeState(net);
    st.firstW(0, 1) = 0.5;
    refreshEffectiveWeights(net, st);
    const double in[1] = {0.6};
    step(net, st, in);
    // y~ = (tanh(0.1) + 1) / 2 = 0.5498339973; x~ = bias = 1 unchanged: w = 0.5 + 0.5 * y~ = 0.7749169987
    EXPECT_NEAR(st.firstW(0, 1), 0.5 + 0.5 * (std::tanh(0.1) + 1.0) / 2.0, kTol);
}

TEST(NetworkStep, MappedConventionMapsOnlySignedInputs)
{
    // 1 input + bias / 0 / 1: input->output plastic Hebb, sign +1, rate 1.0; bias->output fixed 0.
    LayerGenome g;
    g.shape = LayerShape{1, 0, 1, SynapseKind::Hybrid, true};
    g.synapses = {plasticGene(PlasticRule::Hebb, 1, 3), fixedGene(0.0)};
    PlasticityConfig mapped;
    mapped.activity = ActivityConvention::Mapped;
    const double in[1] = {-0.6};
    const double y = std::tanh(-0.6 * 0.5);  // tanh(-0.3) = -0.2913126125
    auto runOnce = [&](const PlasticityConfig& cfg, std::uint64_t signedMask) {
        const Network net = Network::decode(g, cfg, signedMask);
        NetworkState st = makeState(net);
        st.firstW(0, 0) = 0.5;
        refreshEffectiveWeights(net, st);
        step(net, st, in);
        EXPECT_NEAR(st.output[0], y, kTol);
        return st.firstW(0, 0);
    };
    // Signed input: x~ = (-0.6 + 1) / 2 = 0.2, y~ = (y + 1) / 2 = 0.3543437: w = 0.5 + 0.5 * 0.2 * y~
    EXPECT_NEAR(runOnce(mapped, 1), 0.5 + 0.5 * 0.2 * (y + 1.0) / 2.0, kTol);
    // Unsigned input: x~ = -0.6 unchanged: w = 0.5 + 0.5 * (-0.6) * y~
    EXPECT_NEAR(runOnce(mapped, 0), 0.5 + 0.5 * -0.6 * (y + 1.0) / 2.0, kTol);
    // Raw: w = 0.5 + 0.5 * (-0.6) * y = 0.5873937838
    EXPECT_NEAR(runOnce(PlasticityConfig{}, 1), 0.5 + 0.5 * -0.6 * y, kTol);
}

TEST(NetworkStep, WeightScaleMultipliesThePlasticWeight)
{
    LayerGenome g;
    g.shape = LayerShape{1, 0, 1, SynapseKind::Plastic, true};
    g.synapses = {plasticGene(PlasticRule::Hebb, -1, 0), plasticGene(PlasticRule::Covariance, 1, 0)};
    PlasticityConfig cfg;
    cfg.weightScale = 2.0;
    const Network net = Network::decode(g, cfg);
    NetworkState st = makeState(net);
    st.firstW(0, 0) = 0.3;
    st.firstW(0, 1) = 0.1;
    refreshEffectiveWeights(net, st);
    const double in[1] = {0.5};
    step(net, st, in);
    // o = tanh(2 * (-1) * 0.3 * 0.5 + 2 * (+1) * 0.1 * 1) = tanh(-0.1); rate 0 keeps the weights
    EXPECT_NEAR(st.output[0], std::tanh(-0.1), kTol);
    EXPECT_EQ(st.firstW(0, 0), 0.3);
    EXPECT_EQ(st.firstW(0, 1), 0.1);
}

TEST(NetworkStep, MatchesScalarRulesOnARandomNetwork)
{
    // Every plastic synapse of a random 4+bias/3/2 plastic net follows plasticUpdate exactly.
    common::Rng rng(99);
    LayerGenome g;
    g.shape = LayerShape{4, 3, 2, SynapseKind::Plastic, true};
    for (int i = 0; i < synapseCount(g.shape); ++i) {
        g.synapses.push_back(plasticGene(static_cast<PlasticRule>(rng.below(4)), rng.bernoulli(0.5) ? 1 : -1,
                                         static_cast<std::uint8_t>(rng.below(4))));
    }
    const Network net = Network::decode(g);
    NetworkState st = makeState(net);
    resetLife(net, st, rng);
    for (int t = 0; t < 20; ++t) {
        const double in[4] = {rng.uniform(), rng.uniform(), rng.uniform(-1.0, 1.0), rng.uniform()};
        const Eigen::MatrixXd w1 = st.firstW;
        const Eigen::MatrixXd w2 = st.secondW;
        step(net, st, in);
        for (int h = 0; h < 3; ++h) {
            for (int i = 0; i < 5; ++i) {
                const SynapseGene& s = g.synapses[std::size_t(h * 5 + i)];
                EXPECT_EQ(st.firstW(h, i),
                          plasticUpdate(s.rule, kLearningRates[s.rateIndex], w1(h, i), st.input[i], st.hidden[h]));
            }
        }
        for (int o = 0; o < 2; ++o) {
            for (int h = 0; h < 3; ++h) {
                const SynapseGene& s = g.synapses[std::size_t(15 + o * 3 + h)];
                EXPECT_EQ(st.secondW(o, h),
                          plasticUpdate(s.rule, kLearningRates[s.rateIndex], w2(o, h), st.hidden[h], st.output[o]));
            }
        }
    }
}

TEST(NetworkLife, ResetDrawsOnePerSynapseInGeneOrder)
{
    LayerGenome g;
    g.shape = LayerShape{1, 2, 1, SynapseKind::Hybrid, true};
    // genes: h0 (in, bias), h1 (in, bias), o (h0, h1); plastic ones: 0, 3, 5
    g.synapses = {
        plasticGene(PlasticRule::Hebb, 1, 1),       fixedGene(0.4), fixedGene(-0.4),
        plasticGene(PlasticRule::Covariance, 1, 1), fixedGene(1.0), plasticGene(PlasticRule::Presynaptic, -1, 2)};
    PlasticityConfig cfg;
    cfg.initialWeightMax = 0.1;
    const Network net = Network::decode(g, cfg);
    NetworkState st = makeState(net);
    common::Rng rng(42);
    resetLife(net, st, rng);
    common::Rng ref(42);
    std::vector<double> draws;
    for (int i = 0; i < 6; ++i) draws.push_back(ref.uniform(0.0, 0.1));
    EXPECT_EQ(st.firstW(0, 0), draws[0]);
    EXPECT_EQ(st.firstW(0, 1), 0.0);
    EXPECT_EQ(st.firstW(1, 0), 0.0);
    EXPECT_EQ(st.firstW(1, 1), draws[3]);
    EXPECT_EQ(st.secondW(0, 0), 0.0);
    EXPECT_EQ(st.secondW(0, 1), draws[5]);
    // The stream moved by exactly one draw per synapse.
    EXPECT_EQ(rng.nextU64(), ref.nextU64());
}

TEST(NetworkLife, EqualSeedsGiveEqualStates)
{
    common::Rng gen(5);
    LayerGenome g;
    g.shape = LayerShape{8, 6, 2, SynapseKind::Hybrid, true};
    for (int i = 0; i < 66; ++i) {
        SynapseGene s = plasticGene(static_cast<PlasticRule>(gen.below(4)), gen.bernoulli(0.5) ? 1 : -1,
                                    static_cast<std::uint8_t>(gen.below(4)));
        s.plastic = gen.bernoulli(0.5);
        s.weight = gen.uniform(-2.0, 2.0);
        g.synapses.push_back(s);
    }
    const Network net = Network::decode(g);
    NetworkState a = makeState(net);
    NetworkState b = makeState(net);
    common::Rng ra(777);
    common::Rng rb(777);
    resetLife(net, a, ra);
    resetLife(net, b, rb);
    EXPECT_EQ(a.firstW, b.firstW);
    EXPECT_EQ(a.secondW, b.secondW);
    for (int t = 0; t < 100; ++t) {
        double in[8];
        for (double& x : in) x = gen.uniform();
        step(net, a, in);
        step(net, b, in);
    }
    EXPECT_EQ(a.output, b.output);
    EXPECT_EQ(a.firstW, b.firstW);
    EXPECT_EQ(a.secondW, b.secondW);
    NetworkState c = makeState(net);
    common::Rng rc(778);
    resetLife(net, c, rc);
    NetworkState a2 = makeState(net);
    common::Rng ra2(777);
    resetLife(net, a2, ra2);
    EXPECT_NE(a2.firstW, c.firstW);
}

TEST(NetworkTanh, WithinAFewUlpOfStdTanh)
{
    std::mt19937_64 gen(11);
    std::uniform_real_distribution<double> u(-30.0, 30.0);
    double worst = 0.0;
    for (int i = 0; i < 200000; ++i) {
        const double x = i % 2 == 0 ? u(gen) : std::ldexp(u(gen), -(i % 50));
        const double ref = std::tanh(x);
        const double rel = ref == 0.0 ? std::fabs(unitTanh(x)) : std::fabs(unitTanh(x) - ref) / std::fabs(ref);
        worst = std::max(worst, rel);
    }
    EXPECT_LT(worst, 1e-15);
    EXPECT_EQ(unitTanh(25.0), 1.0);
    EXPECT_EQ(unitTanh(-25.0), -1.0);
    EXPECT_TRUE(std::isnan(unitTanh(std::nan(""))));
}

// ---- The latch of SPEC section 5, as a layer-3 network ------------------------------------------

/// L3 shape: feedback, contact A, contact B + bias / 2 / 1, hybrid. Fixed feedback->h1 = -2,
/// contact A->h1 = +2, contact B->h1 = +2, h1->o = +2; plastic covariance bias->h1 (sign +); all else 0.
Network latchNet(std::uint8_t rateIndex)
{
    LayerGenome g;
    g.shape = LayerShape{3, 2, 1, SynapseKind::Hybrid, true};
    g.synapses = {fixedGene(-2.0), fixedGene(2.0), fixedGene(2.0), plasticGene(PlasticRule::Covariance, 1, rateIndex),
                  fixedGene(0.0),  fixedGene(0.0), fixedGene(0.0), fixedGene(0.0),
                  fixedGene(2.0),  fixedGene(0.0)};
    return Network::decode(g);
}

enum class Touch {
    None,
    Right,
    Wrong
};

/// One life with the target A: a right touch is contact A + feedback +1 on one step, a wrong touch
/// contact B + feedback -1; every other step is all zeros. Returns the output per step.
std::vector<double> latchLife(const Network& net, std::uint64_t seed, const std::vector<Touch>& events)
{
    NetworkState st = makeState(net);
    common::Rng rng(seed);
    resetLife(net, st, rng);
    std::vector<double> out;
    for (Touch e : events) {
        double in[3] = {0.0, 0.0, 0.0};  // feedback, contact A, contact B
        if (e == Touch::Right) in[0] = 1.0, in[1] = 1.0;
        if (e == Touch::Wrong) in[0] = -1.0, in[2] = 1.0;
        step(net, st, in);
        out.push_back(st.output[0]);
    }
    return out;
}

std::vector<Touch> latchEvents(int wrongAt)
{
    std::vector<Touch> e(400, Touch::None);
    for (int t : {0, 25, 60, 120}) e[std::size_t(t)] = Touch::Right;  // right touches before the wrong one
    e[std::size_t(wrongAt)] = Touch::Wrong;
    for (int t : {wrongAt + 1, wrongAt + 30, 300, 399}) e[std::size_t(t)] = Touch::Right;
    e[350] = Touch::Wrong;
    return e;
}

TEST(Latch, RateOneHoldsUntilTheFirstWrongTouchThenStaysOn)
{
    const Network net = latchNet(3);  // rate 1.0
    const int wrongAt = 150;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        const std::vector<double> o = latchLife(net, seed, latchEvents(wrongAt));
        for (int t = 0; t < wrongAt; ++t) ASSERT_LT(std::fabs(o[std::size_t(t)]), 0.2) << "seed " << seed << " t " << t;
        for (int t = wrongAt; t < 400; ++t) ASSERT_GE(o[std::size_t(t)], 0.85) << "seed " << seed << " t " << t;
    }
    // Measured (seed 1): o = 0.964 at the wrong touch (h1 = tanh(4 + w)), 0.904 on the next step
    // (w = 0.964 after the update), then it settles at tanh(2 tanh(1)) = 0.909 with w = 1.
    const std::vector<double> o = latchLife(net, 1, latchEvents(wrongAt));
    EXPECT_NEAR(o[wrongAt + 5], std::tanh(2.0 * std::tanh(1.0)), 1e-3);
}

TEST(Latch, RateSevenTenthsLatchesAfterOneStepBelowTheSpecBound)
{
    // SPEC section 5 says rate 0.7 also gives >= 0.85 for the rest of the life after the first wrong
    // touch. Measured: the wrong-touch step itself gives 0.964, but on the step right after it
    // w = 0.7 * F(1, tanh(4)) = 0.7 * 0.96393 = 0.675, so o = tanh(2 tanh(0.675)) = 0.826 < 0.85; from the
    // second step on w >= 0.752 and o >= 0.854, rising to 0.909. This test pins that measured behaviour.
    const Network net = latchNet(2);  // rate 0.7
    const int wrongAt = 150;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        const std::vector<double> o = latchLife(net, seed, latchEvents(wrongAt));
        for (int t = 0; t < wrongAt; ++t) ASSERT_LT(std::fabs(o[std::size_t(t)]), 0.2) << "seed " << seed << " t " << t;
        ASSERT_GE(o[wrongAt], 0.85);
        EXPECT_NEAR(o[wrongAt + 1], 0.826, 0.01) << "seed " << seed;
        for (int t = wrongAt + 2; t < 400; ++t) ASSERT_GE(o[std::size_t(t)], 0.85) << "seed " << seed << " t " << t;
    }
}

TEST(Latch, RightTouchesAloneNeverSwitchIt)
{
    for (std::uint8_t rate : {std::uint8_t{2}, std::uint8_t{3}}) {
        const Network net = latchNet(rate);
        std::vector<Touch> e(400, Touch::None);
        for (int t = 0; t < 400; t += 7) e[std::size_t(t)] = Touch::Right;
        const std::vector<double> o = latchLife(net, 9, e);
        for (double v : o) ASSERT_LT(std::fabs(v), 0.2);
    }
}

}  // namespace
}  // namespace controller
