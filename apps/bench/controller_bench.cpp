// apps/bench/controller_bench.cpp: cost of one network / controller step (forward pass + plastic update).
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <vector>

#include "common/rng.h"
#include "controller/layered_controller.h"
#include "controller/network.h"
#include "controller/paper_layouts.h"

namespace {

/// A random layer genome: weight ~ U[-2, 2], sign/rule/rate uniform, type 50/50 in hybrid nets.
controller::LayerGenome randomGenome(const controller::LayerShape& shape, common::Rng& rng)
{
    controller::LayerGenome g;
    g.shape = shape;
    g.synapses.resize(static_cast<std::size_t>(controller::synapseCount(shape)));
    for (controller::SynapseGene& s : g.synapses) {
        s.weight = rng.uniform(-2.0, 2.0);
        s.sign = rng.bernoulli(0.5) ? std::int8_t{1} : std::int8_t{-1};
        s.rule = static_cast<controller::PlasticRule>(rng.below(4));
        s.rateIndex = static_cast<std::uint8_t>(rng.below(4));
        s.plastic = shape.kind == controller::SynapseKind::Plastic ||
            (shape.kind == controller::SynapseKind::Hybrid && rng.bernoulli(0.5));
    }
    return g;
}

/// A fixed pool of sensor-like input vectors in [0, 1], with a signed feedback pulse now and then.
std::vector<std::array<double, 9>> inputPool(common::Rng& rng)
{
    std::vector<std::array<double, 9>> pool(64);
    for (auto& v : pool) {
        for (double& x : v) x = rng.uniform();
        v[controller::kFeedback] = rng.bernoulli(0.1) ? (rng.bernoulli(0.5) ? 1.0 : -1.0) : 0.0;
    }
    return pool;
}

void runNetwork(benchmark::State& bench, const controller::LayerShape& shape)
{
    common::Rng rng(12345);
    const controller::Network net = controller::Network::decode(randomGenome(shape, rng));
    controller::NetworkState state = controller::makeState(net);
    controller::resetLife(net, state, rng);
    const auto pool = inputPool(rng);
    std::size_t t = 0;
    for (auto _ : bench) {
        controller::step(net, state,
                         std::span<const double>(pool[t++ & 63].data(), static_cast<std::size_t>(shape.inputs)));
        benchmark::DoNotOptimize(state.output.data());
        benchmark::ClobberMemory();
    }
}

}  // namespace

/// Mono-9: 8 inputs + bias / 6 / 2, hybrid (about half the 66 synapses plastic).
static void BM_Mono9HybridStep(benchmark::State& bench)
{
    runNetwork(bench, controller::LayerShape{8, 6, 2, controller::SynapseKind::Hybrid, true});
}
BENCHMARK(BM_Mono9HybridStep);

/// L1: 3 inputs + bias / 3 / 2, 18 fixed synapses.
static void BM_L1Step(benchmark::State& bench)
{
    runNetwork(bench, controller::LayerShape{3, 3, 2, controller::SynapseKind::Fixed, true});
}
BENCHMARK(BM_L1Step);

/// The full L1 + L2 + L3 controller (L3 hybrid), with one connection in each connection layer.
static void BM_LayeredControllerStep(benchmark::State& bench)
{
    common::Rng rng(777);
    const controller::ControllerLayout layout = controller::l1l2l3Layout();
    controller::ControllerGenome genome;
    for (const controller::LayerSpec& spec : layout.layers) genome.layers.push_back(randomGenome(spec.shape, rng));
    genome.connectionLayers = {controller::ConnectionLayer{2, 1, {{0, 1, 0.5}}},
                               controller::ConnectionLayer{1, 0, {{3, 2, -0.5}}}};
    const controller::Controller ctrl = controller::Controller::build(layout, genome);
    controller::ControllerState state = controller::makeState(ctrl);
    controller::resetLife(ctrl, state, rng);
    const auto pool = inputPool(rng);
    std::size_t t = 0;
    for (auto _ : bench) {
        const controller::ControlOutput out = controller::step(ctrl, state, pool[t++ & 63]);
        benchmark::DoNotOptimize(out);
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_LayeredControllerStep);
/// Mono-9 with every synapse fixed: the forward pass alone, for comparison with the hybrid step.
static void BM_Mono9FixedStep(benchmark::State& bench)
{
    runNetwork(bench, controller::LayerShape{8, 6, 2, controller::SynapseKind::Fixed, true});
}
BENCHMARK(BM_Mono9FixedStep);
