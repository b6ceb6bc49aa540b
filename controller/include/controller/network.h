// controller/network.h: a decoded feed-forward tanh network (constant) and its per-life state.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "common/rng.h"
#include "controller/genome.h"
#include "controller/plasticity.h"

namespace controller {

namespace detail {

/// One plastic synapse in the compact update list (a derived view of the matrices below).
struct PlasticSynapse {
    int index = 0;           ///< column-major offset into the matrices: col * rows + row
    int row = 0;             ///< target unit
    int col = 0;             ///< source unit
    double rate = 0.0;       ///< learning rate
    double signScale = 0.0;  ///< sign * weightScale: effective weight = signScale * w
};

/// The kernel's view of one layer of synapses (input->hidden, hidden->output, or input->output): internal to
/// network.cpp, reached only through the free functions below. Rows are target units, columns source units.
struct SynapseMatrix {
    Eigen::MatrixXd fixedWeight;  ///< fixed weights (0 where plastic)
    Eigen::MatrixXd plasticMask;  ///< 1 where the synapse is plastic, else 0
    bool anyPlastic = false;
    /// Plastic synapses with a non-zero rate, grouped by rule: rule r owns [ruleBegin[r], ruleBegin[r + 1]).
    /// Rate-0 synapses are left out (their w never changes). Built by decode; used by step.
    std::vector<PlasticSynapse> updates;
    std::array<int, 5> ruleBegin{};
    /// Every plastic synapse (any rate), in gene order: step refreshes their effective weights from w.
    std::vector<PlasticSynapse> plastic;
};

}  // namespace detail

struct NetworkState;

/// A decoded network: constant after decode, shared by every life that runs it.
class Network {
public:
    /// Builds the network from a genome. Throws common::Error via validateGenome / PlasticityConfig::validate.
    /// `signedInputs` bit i: input i is signed, in [-1, 1] (the feedback, a tanh output feeding this layer);
    /// only the Mapped convention reads it, mapping such inputs by (v + 1) / 2 (SPEC section 5).
    static Network decode(const LayerGenome& genome, const PlasticityConfig& plasticity = {},
                          std::uint64_t signedInputs = 0);

    const LayerShape& shape() const { return m_shape; }
    const PlasticityConfig& plasticity() const { return m_plasticity; }
    int inputSize() const;  ///< inputs + bias
    bool hasHidden() const { return m_shape.hidden > 0; }
    bool anyPlastic() const { return m_first.anyPlastic || m_second.anyPlastic; }
    /// Bit i set: input i is signed (see decode).
    std::uint64_t signedInputs() const { return m_signedInputs; }

private:
    // The kernel (network.cpp) reads the matrices; everyone else goes through these functions.
    friend NetworkState makeState(const Network& net);
    friend void resetLife(const Network& net, NetworkState& state, common::Rng& rng);
    friend void refreshEffectiveWeights(const Network& net, NetworkState& state);
    friend void step(const Network& net, NetworkState& state, std::span<const double> inputs);
    friend std::optional<double> meanPlasticWeight(const Network& net, const NetworkState& state);
    friend std::vector<int> plasticSynapseOffsets(const Network& net, int layer);

    std::uint64_t m_signedInputs = 0;
    LayerShape m_shape;
    PlasticityConfig m_plasticity;
    detail::SynapseMatrix m_first;   ///< input->hidden, or input->output with no hidden layer
    detail::SynapseMatrix m_second;  ///< hidden->output (empty with no hidden layer)
};

/// A network's mutable state for one life: activations and plastic weight magnitudes. Allocated once
/// by `makeState`; `step` never allocates.
struct NetworkState {
    Eigen::VectorXd input;            ///< inputs with the bias appended
    Eigen::VectorXd hidden;           ///< hidden activations
    Eigen::VectorXd output;           ///< output activations
    Eigen::MatrixXd firstW;           ///< plastic magnitudes w in [0, 1] of the first synapse layer
    Eigen::MatrixXd secondW;          ///< ... of the second
    Eigen::VectorXd hiddenInjection;  ///< added to hidden net inputs this step (connection layers); zeroed after use
    Eigen::VectorXd outputInjection;  ///< added to output net inputs this step; zeroed after use
    /// Effective weights fixed + signScale * w of the first layer, kept in step with firstW by resetLife and
    /// step (one write per update is cheaper than a refresh pass). After editing firstW / secondW by hand,
    /// call refreshEffectiveWeights.
    Eigen::MatrixXd firstEff;
    Eigen::MatrixXd secondEff;   ///< ... of the second layer
    Eigen::VectorXd rulePre;     ///< scratch: the first layer's presynaptic activities as the rules read them
    Eigen::VectorXd ruleMid;     ///< scratch: hidden activities as the rules read them
    Eigen::VectorXd rulePost;    ///< scratch: output activities as the rules read them
    Eigen::VectorXd covScratch;  ///< scratch: covariance terms of one synapse layer
};

/// The tanh every unit and the covariance term use: plain arithmetic (libm-independent, so results are
/// reproducible across libm versions), within about 5e-16 relative of std::tanh, and 3-5x faster.
double unitTanh(double z);

/// Allocates a state of the right sizes (weights zero).
NetworkState makeState(const Network& net);

/// Start of a life: plastic magnitudes drawn from U[0, initialWeightMax], activations and injections zeroed.
/// Draw order (fixed by the shape alone, so a type mutation never shifts the other synapses' draws): one
/// draw per synapse in gene order (first layer by target then source, then the second layer); the draw
/// is kept where the synapse is plastic and discarded (w = 0) where it is fixed.
void resetLife(const Network& net, NetworkState& state, common::Rng& rng);

/// Recomputes firstEff / secondEff from firstW / secondW (after setting plastic magnitudes by hand).
void refreshEffectiveWeights(const Network& net, NetworkState& state);

/// Forward pass: y = tanh(W x + injection) layer by layer, then the plastic update of SPEC section 5
/// (the new weights act on the next step). `inputs` has exactly shape().inputs entries (no bias).
void step(const Network& net, NetworkState& state, std::span<const double> inputs);

/// The mean plastic magnitude w over every plastic synapse (first layer, then second, each column-major), or
/// nullopt if the network has none: replay's per-layer trace of what was learned.
std::optional<double> meanPlasticWeight(const Network& net, const NetworkState& state);

/// The column-major offsets (col * rows + row) of the plastic synapses of synapse layer `layer` (0: the first,
/// 1: the second; empty for any other), ascending: where a trace finds each plastic synapse in firstEff /
/// secondEff (the report's live network diagrams).
std::vector<int> plasticSynapseOffsets(const Network& net, int layer);

}  // namespace controller
