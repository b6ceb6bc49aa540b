// controller/genome.h: the genes of one layer (one feed-forward network) and their layout.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace controller {

/// Which synapse types a network may use (SPEC section 5).
enum class SynapseKind {
    Fixed,    ///< every synapse is a genetically fixed weight in [-2, 2]
    Plastic,  ///< every synapse is Floreano-Mondada plastic
    Hybrid,   ///< a per-synapse `plastic` gene picks fixed or plastic
};

/// The four Floreano-Mondada rules (SPEC section 5 table).
enum class PlasticRule : std::uint8_t {
    Hebb = 0,
    Postsynaptic = 1,
    Presynaptic = 2,
    Covariance = 3
};

/// Learning rates, indexed by the 2-bit rate gene.
inline constexpr std::array<double, 4> kLearningRates{0.0, 0.3, 0.7, 1.0};
/// Fixed weights live in [-kMaxWeight, kMaxWeight].
inline constexpr double kMaxWeight = 2.0;

/// One synapse's genes: every field is always present, so a type switch loses nothing (SPEC section 3).
struct SynapseGene {
    bool plastic = false;                  ///< the type gene (pinned by Fixed / Plastic nets)
    double weight = 0.0;                   ///< fixed weight, [-2, 2]
    std::int8_t sign = 1;                  ///< plastic sign, -1 or +1
    PlasticRule rule = PlasticRule::Hebb;  ///< plastic rule
    std::uint8_t rateIndex = 0;            ///< index into kLearningRates, 0..3

    bool operator==(const SynapseGene&) const = default;
};

/// Largest unit count per layer of units (inputs with the bias, hidden, outputs); keeps bit masks over inputs in 64 bits.
inline constexpr int kMaxUnits = 64;

/// A layer's shape. The bias (constant 1) is appended to the inputs and is not counted in `inputs`.
struct LayerShape {
    int inputs = 0;  ///< external inputs, bias excluded
    int hidden = 0;  ///< 0: inputs connect straight to outputs
    int outputs = 0;
    SynapseKind kind = SynapseKind::Fixed;
    bool bias = true;  ///< append the constant-1 input (SPEC A2's `l2_bias`)

    bool operator==(const LayerShape&) const = default;
};

/// Number of synapses, hence genes, of a shape. With n = inputs + bias:
///   hidden > 0: n * hidden + hidden * outputs   (Mono-9: 9*6 + 6*2 = 66; L1: 4*3 + 3*2 = 18; L3: 4*2 + 2*1 = 10)
///   hidden = 0: n * outputs                     (L2: 4*3 = 12)
/// Synapses are ordered input->hidden (row-major by hidden unit, then input), then hidden->output
/// (row-major by output unit, then hidden unit); with no hidden layer, input->output by output unit.
int synapseCount(const LayerShape& shape);

/// Throws common::Error naming the field if a shape is unusable (negative sizes, no outputs, > 64 units).
void validateShape(const LayerShape& shape);

/// One layer's genome: its shape and one gene per synapse.
struct LayerGenome {
    LayerShape shape;
    std::vector<SynapseGene> synapses;

    bool operator==(const LayerGenome&) const = default;
};

/// Throws common::Error "expected N, got M" if the gene count does not fit the shape, or naming the
/// synapse index and field if a gene is out of range (weight outside [-2, 2] or not finite, sign not
/// ±1, rate index > 3, a plastic gene in a Fixed net or a fixed one in a Plastic net).
void validateGenome(const LayerGenome& genome);

/// Parses "fixed" / "plastic" / "hybrid" (throws common::Error otherwise), and back.
SynapseKind parseSynapseKind(const std::string& text);
const char* toString(SynapseKind kind);
/// Parses "hebb" / "post" / "pre" / "cov", and back.
PlasticRule parsePlasticRule(const std::string& text);
const char* toString(PlasticRule rule);

}  // namespace controller
