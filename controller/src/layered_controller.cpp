// controller/src/layered_controller.cpp: layout validation, building, and the top-down controller step.
#include "controller/layered_controller.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "common/error.h"

namespace controller {

namespace {

std::string layerName(const ControllerLayout& layout, int i)
{
    return "layer " + std::to_string(i) + " '" + layout.layers[static_cast<std::size_t>(i)].name + "'";
}

int layerCount(const ControllerLayout& layout) { return static_cast<int>(layout.layers.size()); }

/// Activation of upper-net unit `unit` (inputs without bias, then hidden, then outputs).
double sourceActivation(const LayerShape& shape, const NetworkState& state, int unit)
{
    if (unit < shape.inputs) return state.input[unit];
    unit -= shape.inputs;
    if (unit < shape.hidden) return state.hidden[unit];
    return state.output[unit - shape.hidden];
}

}  // namespace

const char* toString(ConditionalReading reading) { return reading == ConditionalReading::Binary ? "binary" : "raw"; }

ConditionalReading parseConditionalReading(const std::string& text)
{
    if (text == "binary") return ConditionalReading::Binary;
    if (text == "raw") return ConditionalReading::Raw;
    throw common::Error("expected \"binary\" or \"raw\", got \"" + text + "\"");
}

void ControllerLayout::validate() const
{
    if (externalInputs < 0) throw common::Error("layout: externalInputs = " + std::to_string(externalInputs) + " < 0");
    if (layers.empty()) throw common::Error("layout: no layers");
    const int count = layerCount(*this);
    for (int i = 0; i < count; ++i) {
        const LayerSpec& spec = layers[static_cast<std::size_t>(i)];
        const std::string name = layerName(*this, i);
        try {
            validateShape(spec.shape);
        } catch (const std::exception& e) {
            common::rethrowWithContext(name, e);
        }
        if (static_cast<int>(spec.inputs.size()) != spec.shape.inputs) {
            throw common::Error(name + ": " + std::to_string(spec.inputs.size()) + " input sources for " +
                                std::to_string(spec.shape.inputs) + " inputs");
        }
        for (std::size_t k = 0; k < spec.inputs.size(); ++k) {
            const InputSource& src = spec.inputs[k];
            const std::string slot = name + " input " + std::to_string(k);
            if (src.kind == InputSource::Kind::External) {
                if (src.threshold)
                    throw common::Error(slot +
                                        ": a threshold on an external input; only a higher layer's output "
                                        "is read through one");
                if (src.index < 0 || src.index >= externalInputs) {
                    throw common::Error(slot + ": external index " + std::to_string(src.index) + " outside [0, " +
                                        std::to_string(externalInputs) + ")");
                }
            } else {
                if (src.layer <= i || src.layer >= count) {
                    throw common::Error(slot + ": source layer " + std::to_string(src.layer) +
                                        " is not a higher layer (" + std::to_string(i + 1) + ".." +
                                        std::to_string(count - 1) + ")");
                }
                const int outs = layers[static_cast<std::size_t>(src.layer)].shape.outputs;
                if (src.index < 0 || src.index >= outs) {
                    throw common::Error(slot + ": output index " + std::to_string(src.index) + " outside [0, " +
                                        std::to_string(outs) + ")");
                }
                if (src.threshold && !(*src.threshold > -1.0 && *src.threshold < 1.0))
                    throw common::Error(slot + ": threshold " + std::to_string(*src.threshold) +
                                        " outside (-1, 1), the range of a tanh unit");
            }
        }
    }
    auto needsWheels = [&](int layer, const std::string& what) {
        if (layer < 0 || layer >= count) {
            throw common::Error("layout: " + what + " layer " + std::to_string(layer) + " outside [0, " +
                                std::to_string(count) + ")");
        }
        if (layers[static_cast<std::size_t>(layer)].shape.outputs < 2) {
            throw common::Error("layout: " + what + " " + layerName(*this, layer) +
                                " has fewer than 2 outputs (the wheels)");
        }
    };
    needsWheels(motorLayer, "motorLayer");
    for (std::size_t k = 0; k < subsumptions.size(); ++k) {
        const Subsumption& s = subsumptions[k];
        const std::string what = "subsumption " + std::to_string(k);
        needsWheels(s.layer, what);
        const int outs = layers[static_cast<std::size_t>(s.layer)].shape.outputs;
        if (s.gateOutput < 0 || s.gateOutput >= outs) {
            throw common::Error("layout: " + what + " gateOutput " + std::to_string(s.gateOutput) + " outside [0, " +
                                std::to_string(outs) + ")");
        }
        if (!std::isfinite(s.threshold)) throw common::Error("layout: " + what + " threshold is not finite");
    }
    for (std::size_t k = 0; k < connectionPairs.size(); ++k) {
        const auto [from, to] = connectionPairs[k];
        const std::string what = "layout: connection pair (" + std::to_string(from) + ", " + std::to_string(to) + ")";
        if (from < 0 || from >= count || to < 0 || to >= count) throw common::Error(what + ": layer out of range");
        if (from <= to) throw common::Error(what + ": must go from a higher to a lower layer");
        if (std::count(connectionPairs.begin(), connectionPairs.end(), connectionPairs[k]) > 1) {
            throw common::Error(what + ": listed twice");
        }
    }
    for (int e : signedExternalInputs) {
        if (e < 0 || e >= externalInputs) {
            throw common::Error("layout: signedExternalInputs entry " + std::to_string(e) + " outside [0, " +
                                std::to_string(externalInputs) + ")");
        }
    }
}

ConnectionEndpoints connectionEndpoints(const ControllerLayout& layout, int fromLayer, int toLayer)
{
    const int count = layerCount(layout);
    if (fromLayer < 0 || fromLayer >= count || toLayer < 0 || toLayer >= count) {
        throw common::Error("connection layer " + std::to_string(fromLayer) + "->" + std::to_string(toLayer) +
                            ": layer out of range");
    }
    const LayerShape& up = layout.layers[static_cast<std::size_t>(fromLayer)].shape;
    const LayerShape& down = layout.layers[static_cast<std::size_t>(toLayer)].shape;
    return ConnectionEndpoints{up.inputs + up.hidden + up.outputs, down.hidden + down.outputs};
}

Controller Controller::build(const ControllerLayout& layout, const ControllerGenome& genome,
                             const PlasticityConfig& plasticity, std::vector<bool> lesioned)
{
    layout.validate();
    plasticity.validate();
    const int count = layerCount(layout);
    if (static_cast<int>(genome.layers.size()) != count) {
        throw common::Error("controller genome: expected " + std::to_string(count) + " layers, got " +
                            std::to_string(genome.layers.size()));
    }
    if (!lesioned.empty() && static_cast<int>(lesioned.size()) != count) {
        throw common::Error("lesioned: expected " + std::to_string(count) + " entries, got " +
                            std::to_string(lesioned.size()));
    }

    Controller c;
    c.m_layout = layout;
    c.m_lesioned = std::move(lesioned);
    for (int i = 0; i < count; ++i) {
        const LayerSpec& spec = layout.layers[static_cast<std::size_t>(i)];
        const LayerGenome& g = genome.layers[static_cast<std::size_t>(i)];
        const std::string name = "layer '" + spec.name + "'";
        if (!(g.shape == spec.shape)) throw common::Error(name + ": genome shape differs from the layout's shape");
        // Which inputs the Mapped convention treats as signed: tanh outputs of higher layers read raw, and the
        // external inputs the layout lists as signed. A binary reading is 0 or 1, like the external conditional.
        std::uint64_t signedInputs = 0;
        for (std::size_t k = 0; k < spec.inputs.size(); ++k) {
            const InputSource& src = spec.inputs[k];
            const bool isSigned = src.kind == InputSource::Kind::LayerOutput
                ? !src.threshold
                : std::find(layout.signedExternalInputs.begin(), layout.signedExternalInputs.end(), src.index) !=
                    layout.signedExternalInputs.end();
            if (isSigned) signedInputs |= std::uint64_t{1} << k;
        }
        try {
            c.m_networks.push_back(Network::decode(g, plasticity, signedInputs));
        } catch (const std::exception& e) {
            common::rethrowWithContext(name, e);
        }
    }

    c.m_incoming.assign(static_cast<std::size_t>(count), {});
    for (std::size_t k = 0; k < genome.connectionLayers.size(); ++k) {
        const ConnectionLayer& cl = genome.connectionLayers[k];
        const std::string what = "connection layer " + std::to_string(cl.fromLayer) + "->" + std::to_string(cl.toLayer);
        const std::pair<int, int> pair{cl.fromLayer, cl.toLayer};
        if (std::find(layout.connectionPairs.begin(), layout.connectionPairs.end(), pair) ==
            layout.connectionPairs.end()) {
            throw common::Error(what + ": pair not allowed by the layout's connectionPairs");
        }
        for (std::size_t j = 0; j < k; ++j) {
            if (genome.connectionLayers[j].fromLayer == cl.fromLayer &&
                genome.connectionLayers[j].toLayer == cl.toLayer) {
                throw common::Error(what + ": listed twice");
            }
        }
        const ConnectionEndpoints ends = connectionEndpoints(layout, cl.fromLayer, cl.toLayer);
        for (std::size_t j = 0; j < cl.connections.size(); ++j) {
            const Connection& conn = cl.connections[j];
            const std::string where = what + " connection " + std::to_string(j);
            if (conn.source < 0 || conn.source >= ends.sourceUnits) {
                throw common::Error(where + ": source " + std::to_string(conn.source) + " outside [0, " +
                                    std::to_string(ends.sourceUnits) + ")");
            }
            if (conn.target < 0 || conn.target >= ends.targetUnits) {
                throw common::Error(where + ": target " + std::to_string(conn.target) + " outside [0, " +
                                    std::to_string(ends.targetUnits) + ")");
            }
            if (!std::isfinite(conn.weight) || std::fabs(conn.weight) > kMaxWeight) {
                throw common::Error(where + ": weight " + std::to_string(conn.weight) + " outside [-2, 2]");
            }
        }
        c.m_connections.push_back(cl);
        c.m_incoming[static_cast<std::size_t>(cl.toLayer)].push_back(static_cast<int>(k));
    }
    return c;
}

ControllerState makeState(const Controller& controller)
{
    ControllerState st;
    std::size_t maxInputs = 0;
    for (const Network& net : controller.networks()) {
        st.layers.push_back(makeState(net));
        maxInputs = std::max(maxInputs, static_cast<std::size_t>(net.shape().inputs));
    }
    st.scratch.assign(maxInputs, 0.0);
    return st;
}

void resetLife(const Controller& controller, ControllerState& state, common::Rng& rng)
{
    for (std::size_t i = 0; i < controller.networks().size(); ++i)
        resetLife(controller.networks()[i], state.layers[i], rng);
    std::fill(state.scratch.begin(), state.scratch.end(), 0.0);
}

ControlOutput step(const Controller& controller, ControllerState& state, std::span<const double> external)
{
    assert(external.size() == static_cast<std::size_t>(controller.layout().externalInputs));
    const ControllerLayout& layout = controller.layout();
    const int count = layerCount(layout);
    assert(static_cast<int>(state.layers.size()) == count);
    for (int i = count - 1; i >= 0; --i) {
        const Network& net = controller.networks()[static_cast<std::size_t>(i)];
        NetworkState& ns = state.layers[static_cast<std::size_t>(i)];
        if (controller.lesioned(i)) {
            // Silent: every unit reads 0 (the bias stays 1), and nothing injected into it carries over.
            for (Eigen::Index k = 0; k < net.shape().inputs; ++k) ns.input[k] = 0.0;
            ns.hidden.setZero();
            ns.output.setZero();
            ns.hiddenInjection.setZero();
            ns.outputInjection.setZero();
            continue;
        }
        // Connection layers from higher layers (already run this step) into this one.
        const int lowerHidden = net.shape().hidden;
        for (int k : controller.incomingConnections(i)) {
            const ConnectionLayer& cl = controller.connectionLayers()[static_cast<std::size_t>(k)];
            const LayerShape& upShape = controller.networks()[static_cast<std::size_t>(cl.fromLayer)].shape();
            const NetworkState& up = state.layers[static_cast<std::size_t>(cl.fromLayer)];
            for (const Connection& conn : cl.connections) {
                const double v = conn.weight * sourceActivation(upShape, up, conn.source);
                if (conn.target < lowerHidden)
                    ns.hiddenInjection[conn.target] += v;
                else
                    ns.outputInjection[conn.target - lowerHidden] += v;
            }
        }
        // Gather the inputs: external values, or outputs of higher layers computed earlier this step.
        const std::vector<InputSource>& sources = layout.layers[static_cast<std::size_t>(i)].inputs;
        for (std::size_t k = 0; k < sources.size(); ++k) {
            const InputSource& src = sources[k];
            state.scratch[k] = src.kind == InputSource::Kind::External
                ? external[src.index]
                : readLayerOutput(state.layers[static_cast<std::size_t>(src.layer)].output[src.index], src.threshold);
        }
        step(net, ns, std::span<const double>(state.scratch.data(), sources.size()));
    }
    ControlOutput out;
    out.drivingLayer = switchDrivingLayer(layout.subsumptions, layout.motorLayer, [&](int layer) {
        return state.layers[static_cast<std::size_t>(layer)].output.data();
    });
    const Eigen::VectorXd& wheels = state.layers[static_cast<std::size_t>(out.drivingLayer)].output;
    out.left = wheels[0];
    out.right = wheels[1];
    return out;
}

}  // namespace controller
