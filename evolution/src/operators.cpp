// evolution/src/operators.cpp: random layers and the per-field mutation operator (SPEC section 3).
#include "evolution/operators.h"

#include <algorithm>
#include <cassert>
#include <string>

#include "common/error.h"

namespace evolution {

namespace {

using controller::LayerGenome;
using controller::PlasticRule;
using controller::SynapseGene;
using controller::SynapseKind;

// Redraws uniformly from the 3 values of {0,1,2,3} other than `current`.
std::uint8_t redrawOther(std::uint8_t current, common::Rng& rng)
{
    const auto offset = static_cast<std::uint8_t>(1 + rng.below(3));
    return static_cast<std::uint8_t>((current + offset) % 4);
}

}  // namespace

LayerGenome randomLayer(const controller::LayerShape& shape, common::Rng& rng)
{
    LayerGenome layer;
    layer.shape = shape;
    const int count = controller::synapseCount(shape);
    layer.synapses.resize(static_cast<std::size_t>(count));
    for (SynapseGene& gene : layer.synapses) {
        gene.weight = rng.uniform(-controller::kMaxWeight, controller::kMaxWeight);
        gene.sign = rng.bernoulli(0.5) ? 1 : -1;
        gene.rule = static_cast<PlasticRule>(rng.below(4));
        gene.rateIndex = static_cast<std::uint8_t>(rng.below(4));
        const bool coin = rng.bernoulli(0.5);  // always drawn, so the kind does not shift later draws
        gene.plastic = shape.kind == SynapseKind::Plastic || (shape.kind == SynapseKind::Hybrid && coin);
    }
    return layer;
}

void setGateBias(LayerGenome& layer, int gateOutput, double bias)
{
    const controller::LayerShape& shape = layer.shape;
    if (shape.hidden != 0 || !shape.bias || shape.kind != SynapseKind::Fixed)
        throw common::Error("a gate bias needs a fixed layer with a bias input and no hidden units");
    if (gateOutput < 0 || gateOutput >= shape.outputs)
        throw common::Error("gate output " + std::to_string(gateOutput) + ": the layer has " +
                            std::to_string(shape.outputs) + " outputs");
    // Synapses are row-major by output, then input, the bias input last (controller/genome.h).
    const int n = shape.inputs + 1;
    layer.synapses[static_cast<std::size_t>(gateOutput * n + shape.inputs)].weight = bias;
}

int mutateLayer(LayerGenome& layer, const GaConfig& ga, common::Rng& rng)
{
    const double p = ga.mutationRate;
    int changed = 0;
    for (SynapseGene& gene : layer.synapses) {
        if (rng.bernoulli(p)) {
            gene.weight = std::clamp(gene.weight + rng.normal(0.0, ga.weightSigma), -controller::kMaxWeight,
                                     controller::kMaxWeight);
            ++changed;
        }
        if (rng.bernoulli(p)) {
            gene.sign = static_cast<std::int8_t>(-gene.sign);
            ++changed;
        }
        if (rng.bernoulli(p)) {
            gene.rule = static_cast<PlasticRule>(redrawOther(static_cast<std::uint8_t>(gene.rule), rng));
            ++changed;
        }
        if (rng.bernoulli(p)) {
            gene.rateIndex = redrawOther(gene.rateIndex, rng);
            ++changed;
        }
        // The type gene exists only in hybrid nets; fixed and plastic nets pin it.
        if (rng.bernoulli(p) && layer.shape.kind == SynapseKind::Hybrid) {
            gene.plastic = !gene.plastic;
            ++changed;
        }
    }
    return changed;
}

void mutateGenome(controller::ControllerGenome& genome, const controller::ControllerLayout& layout,
                  const std::vector<bool>& mutableLayers, bool mutateConnections, const GaConfig& ga, common::Rng& rng)
{
    assert(genome.layers.size() == layout.layers.size());
    for (std::size_t i = 0; i < genome.layers.size(); ++i) {
        if (i < mutableLayers.size() && mutableLayers[i]) mutateLayer(genome.layers[i], ga, rng);
    }
    if (!mutateConnections) return;
    controller::ConnectionMutation mutation;
    mutation.probability = ga.mutationRate;
    mutation.addFactor = ga.connectionAddFactor;
    mutation.weightSigma = ga.weightSigma;
    for (controller::ConnectionLayer& connections : genome.connectionLayers) {
        const controller::ConnectionEndpoints endpoints =
            controller::connectionEndpoints(layout, connections.fromLayer, connections.toLayer);
        controller::mutateConnections(connections, endpoints, mutation, rng);
    }
}

}  // namespace evolution
