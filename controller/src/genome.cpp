// controller/src/genome.cpp: gene counts, genome validation and the names of kinds and rules.
#include "controller/genome.h"

#include <cmath>
#include <string>

#include "common/error.h"

namespace controller {

namespace {

void checkUnitCount(const char* field, int value, int minimum)
{
    if (value < minimum || value > kMaxUnits) {
        throw common::Error("layer shape: " + std::string(field) + " = " + std::to_string(value) + " outside [" +
                            std::to_string(minimum) + ", " + std::to_string(kMaxUnits) + "]");
    }
}

std::string shapeText(const LayerShape& shape)
{
    return std::to_string(shape.inputs) + (shape.bias ? "+bias" : "") + "/" + std::to_string(shape.hidden) + "/" +
        std::to_string(shape.outputs);
}

}  // namespace

int synapseCount(const LayerShape& shape)
{
    const int n = shape.inputs + (shape.bias ? 1 : 0);
    if (shape.hidden > 0) return n * shape.hidden + shape.hidden * shape.outputs;
    return n * shape.outputs;
}

void validateShape(const LayerShape& shape)
{
    checkUnitCount("inputs", shape.inputs, 0);
    checkUnitCount("hidden", shape.hidden, 0);
    checkUnitCount("outputs", shape.outputs, 1);
    const int n = shape.inputs + (shape.bias ? 1 : 0);
    if (n < 1) throw common::Error("layer shape: needs at least one input (inputs + bias >= 1)");
    if (n > kMaxUnits) {
        throw common::Error("layer shape: inputs + bias = " + std::to_string(n) + " exceeds " +
                            std::to_string(kMaxUnits));
    }
}

void validateGenome(const LayerGenome& genome)
{
    validateShape(genome.shape);
    const int expected = synapseCount(genome.shape);
    const auto got = static_cast<long long>(genome.synapses.size());
    if (got != expected) {
        throw common::Error("expected " + std::to_string(expected) + ", got " + std::to_string(got) +
                            " synapse genes (shape " + shapeText(genome.shape) + ")");
    }
    for (std::size_t i = 0; i < genome.synapses.size(); ++i) {
        const SynapseGene& g = genome.synapses[i];
        const std::string where = "synapse " + std::to_string(i) + ": ";
        if (!std::isfinite(g.weight) || g.weight < -kMaxWeight || g.weight > kMaxWeight) {
            throw common::Error(where + "weight " + std::to_string(g.weight) + " outside [-2, 2]");
        }
        if (g.sign != 1 && g.sign != -1) {
            throw common::Error(where + "sign " + std::to_string(static_cast<int>(g.sign)) + " is not -1 or +1");
        }
        if (static_cast<int>(g.rule) > 3) {
            throw common::Error(where + "rule " + std::to_string(static_cast<int>(g.rule)) + " outside 0..3");
        }
        if (g.rateIndex > 3) {
            throw common::Error(where + "rateIndex " + std::to_string(static_cast<int>(g.rateIndex)) + " outside 0..3");
        }
        if (g.plastic && genome.shape.kind == SynapseKind::Fixed) {
            throw common::Error(where + "type is plastic in a fixed net");
        }
        if (!g.plastic && genome.shape.kind == SynapseKind::Plastic) {
            throw common::Error(where + "type is fixed in a plastic net");
        }
    }
}

SynapseKind parseSynapseKind(const std::string& text)
{
    if (text == "fixed") return SynapseKind::Fixed;
    if (text == "plastic") return SynapseKind::Plastic;
    if (text == "hybrid") return SynapseKind::Hybrid;
    throw common::Error("synapse kind '" + text + "': expected one of fixed, plastic, hybrid");
}

const char* toString(SynapseKind kind)
{
    switch (kind) {
    case SynapseKind::Fixed: return "fixed";
    case SynapseKind::Plastic: return "plastic";
    case SynapseKind::Hybrid: return "hybrid";
    }
    return "?";
}

PlasticRule parsePlasticRule(const std::string& text)
{
    if (text == "hebb") return PlasticRule::Hebb;
    if (text == "post") return PlasticRule::Postsynaptic;
    if (text == "pre") return PlasticRule::Presynaptic;
    if (text == "cov") return PlasticRule::Covariance;
    throw common::Error("plastic rule '" + text + "': expected one of hebb, post, pre, cov");
}

const char* toString(PlasticRule rule)
{
    switch (rule) {
    case PlasticRule::Hebb: return "hebb";
    case PlasticRule::Postsynaptic: return "post";
    case PlasticRule::Presynaptic: return "pre";
    case PlasticRule::Covariance: return "cov";
    }
    return "?";
}

}  // namespace controller
