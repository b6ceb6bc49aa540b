// controller/layered_controller.h: one to K networks, wired as data, their outputs chosen by the subsumption switch.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "common/rng.h"
#include "controller/connection_layer.h"
#include "controller/genome.h"
#include "controller/network.h"
#include "controller/subsumption_switch.h"

namespace controller {

/// How a lower layer's input reads a higher layer's output (SPEC §8 A5): "binary" (v3, the experiment files'
/// default) is 1 above kBinaryReadingThreshold and 0 otherwise, as the external conditional signal; "raw" (v2) is
/// the tanh value itself, what every file written before the option means.
enum class ConditionalReading {
    Raw,
    Binary
};
/// SPEC A5 v3: the 0.5 the subsumption gate reads its output at (A25).
inline constexpr double kBinaryReadingThreshold = 0.5;
/// "raw" or "binary".
const char* toString(ConditionalReading reading);
/// Throws common::Error "expected \"binary\" or \"raw\", got \"TEXT\"".
ConditionalReading parseConditionalReading(const std::string& text);

/// Where one input slot of a layer takes its value from.
struct InputSource {
    enum class Kind {
        External,
        LayerOutput
    };
    Kind kind = Kind::External;
    int index = 0;  ///< External: index into the external input vector; LayerOutput: output unit index
    int layer = 0;  ///< LayerOutput: the (higher) layer whose output feeds this slot
    /// LayerOutput only: the slot reads 1 when the output is above it, else 0 (the binary reading); unset, the
    /// output itself (the raw reading). In (-1, 1), the range of a tanh unit.
    std::optional<double> threshold;

    bool operator==(const InputSource&) const = default;
};

/// What a slot fed by a higher layer's `output` reads: 1 if output > *threshold, else 0; `output` itself without a
/// threshold. Pure: the controller step calls it for every such slot.
inline double readLayerOutput(double output, const std::optional<double>& threshold)
{
    if (!threshold) return output;
    return output > *threshold ? 1.0 : 0.0;
}

/// One layer of the controller: its name, its shape and what feeds each of its inputs.
struct LayerSpec {
    std::string name;  ///< e.g. "phototaxis", "avoidance", "learning"
    LayerShape shape;
    std::vector<InputSource> inputs;  ///< one per shape.inputs, in order

    bool operator==(const LayerSpec&) const = default;
};

/// The whole wiring as data. Layers are indexed bottom-up (0 = lowest); they run top-down so a higher
/// layer's output can feed a lower layer's input in the same step.
struct ControllerLayout {
    int externalInputs = 9;  ///< size of the external input vector
    std::vector<LayerSpec> layers;
    int motorLayer = 0;                     ///< default wheel driver: its outputs 0 and 1
    std::vector<Subsumption> subsumptions;  ///< in priority order
    /// Allowed connection layers (from, to) for merging; the genome holds the connections.
    std::vector<std::pair<int, int>> connectionPairs;
    /// External inputs that are signed, in [-1, 1]; read only by the Mapped activity convention, which maps
    /// them (and every LayerOutput source, a tanh unit) by (v + 1) / 2. Default: the feedback (kFeedback = 7).
    std::vector<int> signedExternalInputs{7};

    bool operator==(const ControllerLayout&) const = default;

    /// Throws common::Error naming the layer/slot if an index is out of range, a LayerOutput source is
    /// not a higher layer, a threshold is on an external input or outside (-1, 1), a motor/subsumption layer has fewer outputs than it needs, or a connection pair
    /// does not go from a higher to a lower layer.
    void validate() const;
};

/// A controller's genome: one LayerGenome per layout layer plus the connection layers.
struct ControllerGenome {
    std::vector<LayerGenome> layers;
    std::vector<ConnectionLayer> connectionLayers;

    bool operator==(const ControllerGenome&) const = default;
};

/// End-point ranges of a connection layer between two layers of a layout.
ConnectionEndpoints connectionEndpoints(const ControllerLayout& layout, int fromLayer, int toLayer);

/// The result of one controller step.
struct ControlOutput {
    double left = 0.0;  ///< wheel command [-1, 1]
    double right = 0.0;
    int drivingLayer = 0;  ///< which layer's outputs drove the wheels
};

/// A decoded controller: constant. `lesioned[i]` makes layer i output zeros (its net is not run; all its
/// units read 0 this step, also as connection-layer sources; injections into it are dropped).
class Controller {
public:
    /// Validates layout and genome (gene counts per layer: "layer 'name': expected N, got M"; one genome
    /// layer per layout layer, shapes equal to the layout's; connection layers only on the layout's
    /// connectionPairs, at most one per pair, end-points in range, weights in [-2, 2]) and decodes.
    /// `lesioned` is empty or has one entry per layer.
    static Controller build(const ControllerLayout& layout, const ControllerGenome& genome,
                            const PlasticityConfig& plasticity = {}, std::vector<bool> lesioned = {});

    const ControllerLayout& layout() const { return m_layout; }
    const std::vector<Network>& networks() const { return m_networks; }
    const std::vector<ConnectionLayer>& connectionLayers() const { return m_connections; }
    bool lesioned(int layer) const { return !m_lesioned.empty() && m_lesioned[layer]; }
    /// Indices into connectionLayers() of the layers whose toLayer is `layer`.
    const std::vector<int>& incomingConnections(int layer) const { return m_incoming[layer]; }

private:
    ControllerLayout m_layout;
    std::vector<std::vector<int>> m_incoming;
    std::vector<Network> m_networks;
    std::vector<ConnectionLayer> m_connections;
    std::vector<bool> m_lesioned;
};

/// Per-life state of every network, plus scratch for gathering inputs (allocated once).
struct ControllerState {
    std::vector<NetworkState> layers;
    std::vector<double> scratch;
};

/// Allocates every layer's state and the input scratch (the largest layer's input count).
ControllerState makeState(const Controller& controller);

/// Start of a life: every plastic weight re-drawn, layers in index order (0 first), each as network.h says.
void resetLife(const Controller& controller, ControllerState& state, common::Rng& rng);

/// One step: layers top-down (highest first), connection layers injected into the lower layer before
/// it runs, then the subsumption switch (subsumption_switch.h). `external` has layout().externalInputs entries.
ControlOutput step(const Controller& controller, ControllerState& state, std::span<const double> external);

}  // namespace controller
