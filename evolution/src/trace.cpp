// evolution/src/trace.cpp: recording a trial step by step (the observer copies what it sees; it changes nothing).
#include "evolution/trace.h"

#include "sim/world.h"

namespace evolution {

namespace {

/// External input names, in controller::ExternalInput order.
constexpr std::array<const char*, controller::kExternalInputCount> kExternalNames{
    "light_a", "light_b", "ir_left", "ir_centre", "ir_right", "contact_a", "contact_b", "feedback", "conditional"};

}  // namespace

const char* externalInputName(int index)
{
    if (index < 0 || index >= controller::kExternalInputCount) return "?";
    return kExternalNames[static_cast<std::size_t>(index)];
}

TraceRecorder::TraceRecorder(const controller::Controller& ctrl) : m_controller(&ctrl)
{
    for (const controller::LayerSpec& spec : ctrl.layout().layers) {
        m_recording.layerNames.push_back(spec.name);
        m_recording.layerOutputCounts.push_back(spec.shape.outputs);
    }
}

void TraceRecorder::onStart(const sim::World& world)
{
    m_recording.world = world.config();
    m_recording.obstacles = world.obstacles();
    m_recording.target = world.setup().target;
    m_recording.start = world.pose();
    m_recording.startLights = {world.light(sim::LightId::A), world.light(sim::LightId::B)};
    m_recording.steps.clear();
    m_recording.weights.clear();
}

void TraceRecorder::onStep(const StepView& view)
{
    const sim::World& world = *view.world;
    TraceStep step;
    step.step = view.step;
    step.pose = world.pose();
    step.left = view.output.left;
    step.right = view.output.right;
    step.drivingLayer = view.output.drivingLayer;
    for (int i = 0; i < controller::kExternalInputCount; ++i)
        step.external[static_cast<std::size_t>(i)] = view.external[i];
    const std::vector<controller::Network>& networks = m_controller->networks();
    for (std::size_t k = 0; k < networks.size(); ++k) {
        const controller::NetworkState& state = view.state->layers[k];
        const int inputs = networks[k].shape().inputs;
        step.layerInputs.emplace_back(state.input.data(), state.input.data() + inputs);
        step.layerHidden.emplace_back(state.hidden.data(), state.hidden.data() + state.hidden.size());
        step.layerOutputs.emplace_back(state.output.data(), state.output.data() + state.output.size());
        std::vector<double> plastic;
        for (int i : controller::plasticSynapseOffsets(networks[k], 0)) plastic.push_back(state.firstEff(i));
        for (int i : controller::plasticSynapseOffsets(networks[k], 1)) plastic.push_back(state.secondEff(i));
        step.plasticWeights.push_back(std::move(plastic));
        if (m_recording.weights.size() == k) {
            m_recording.weights.push_back(
                {std::vector<double>(state.firstEff.data(), state.firstEff.data() + state.firstEff.size()),
                 std::vector<double>(state.secondEff.data(), state.secondEff.data() + state.secondEff.size())});
        }
        step.meanPlasticWeight.push_back(controller::meanPlasticWeight(networks[k], state));
    }
    step.rightTouches = world.rightTouches();
    step.wrongTouches = world.wrongTouches();
    step.collisions = world.collisions();
    step.lights = {world.light(sim::LightId::A), world.light(sim::LightId::B)};
    step.events = view.events;
    m_recording.steps.push_back(std::move(step));
}

}  // namespace evolution
