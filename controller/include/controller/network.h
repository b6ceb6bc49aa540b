// controller/network.h: a decoded feed-forward tanh network (constant) and its per-life state.
#pragma once

#include <Eigen/Core>

#include "common/rng.h"
#include "controller/genome.h"
#include "controller/plasticity.h"

namespace controller {

/// Weight-matrix view of one layer of synapses (input->hidden, hidden->output, or input->output).
/// Rows are target units, columns source units; the masks are 0/1.
struct SynapseMatrix {
    Eigen::MatrixXd fixedWeight;   ///< fixed weights (0 where plastic)
    Eigen::MatrixXd plasticMask;   ///< 1 where the synapse is plastic
    Eigen::MatrixXd sign;          ///< ±1 (times weightScale), used where plastic
    Eigen::MatrixXd rate;          ///< learning rate, used where plastic
    std::array<Eigen::MatrixXd, 4> ruleMask;  ///< ruleMask[r](i, j) = 1 where the rule is r and plastic
    bool anyPlastic = false;
};

/// A decoded network: constant after decode, shared by every life that runs it.
class Network {
public:
    /// Builds the network from a validated genome. Throws common::Error via validateGenome.
    static Network decode(const LayerGenome& genome, const PlasticityConfig& plasticity = {});

    const LayerShape& shape() const { return m_shape; }
    const PlasticityConfig& plasticity() const { return m_plasticity; }
    int inputSize() const;   ///< inputs + bias
    bool hasHidden() const { return m_shape.hidden > 0; }
    /// First synapse layer: input->hidden, or input->output with no hidden layer.
    const SynapseMatrix& first() const { return m_first; }
    /// Second synapse layer: hidden->output (empty with no hidden layer).
    const SynapseMatrix& second() const { return m_second; }
    bool anyPlastic() const { return m_first.anyPlastic || m_second.anyPlastic; }

private:
    LayerShape m_shape;
    PlasticityConfig m_plasticity;
    SynapseMatrix m_first;
    SynapseMatrix m_second;
};

/// A network's mutable state for one life: activations and plastic weight magnitudes. Allocated once
/// by `makeState`; `step` never allocates.
struct NetworkState {
    Eigen::VectorXd input;    ///< inputs with the bias appended
    Eigen::VectorXd hidden;   ///< hidden activations
    Eigen::VectorXd output;   ///< output activations
    Eigen::MatrixXd firstW;   ///< plastic magnitudes w in [0, 1] of the first synapse layer
    Eigen::MatrixXd secondW;  ///< ... of the second
    Eigen::VectorXd hiddenInjection;  ///< added to hidden net inputs this step (connection layers); zeroed after use
    Eigen::VectorXd outputInjection;  ///< added to output net inputs this step; zeroed after use
};

/// Allocates a state of the right sizes (weights zero).
NetworkState makeState(const Network& net);

/// Start of a life: plastic magnitudes drawn from U[0, initialWeightMax], activations and injections zeroed.
void resetLife(const Network& net, NetworkState& state, common::Rng& rng);

/// Forward pass: y = tanh(W x + injection) layer by layer, then the plastic update of SPEC section 5
/// (the new weights act on the next step). `inputs` has shape().inputs entries (no bias).
void step(const Network& net, NetworkState& state, const double* inputs);

} // namespace controller
