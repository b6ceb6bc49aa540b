// apps/replay/trace.cpp: recording a trial step by step and writing it as CSV.
#include "trace.h"

#include <cstdio>

#include "sim/world.h"

namespace replay {

namespace {

/// External input names, in controller::ExternalInput order.
constexpr std::array<const char*, controller::kExternalInputCount> kExternalNames{
    "light_a", "light_b", "ir_left", "ir_centre", "ir_right", "contact_a", "contact_b", "feedback", "conditional"};

/// Sum and count of the plastic magnitudes w of one synapse matrix (where the mask is 1).
void addPlastic(const controller::SynapseMatrix& matrix, const Eigen::MatrixXd& w, double& sum, int& count)
{
    if (!matrix.anyPlastic) return;
    for (Eigen::Index i = 0; i < matrix.plasticMask.size(); ++i) {
        if (matrix.plasticMask(i) != 0.0) {
            sum += w(i);
            ++count;
        }
    }
}

std::string number(double value)
{
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", value);
    return text;
}

} // namespace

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

void TraceRecorder::onStep(const evolution::StepView& view)
{
    const sim::World& world = *view.world;
    TraceStep step;
    step.step = view.step;
    step.pose = world.pose();
    step.left = view.output.left;
    step.right = view.output.right;
    step.drivingLayer = view.output.drivingLayer;
    for (int i = 0; i < controller::kExternalInputCount; ++i) step.external[static_cast<std::size_t>(i)] = view.external[i];
    const std::vector<controller::Network>& networks = m_controller->networks();
    for (std::size_t k = 0; k < networks.size(); ++k) {
        const controller::NetworkState& state = view.state->layers[k];
        const int inputs = networks[k].shape().inputs;
        step.layerInputs.emplace_back(state.input.data(), state.input.data() + inputs);
        step.layerHidden.emplace_back(state.hidden.data(), state.hidden.data() + state.hidden.size());
        step.layerOutputs.emplace_back(state.output.data(), state.output.data() + state.output.size());
        std::vector<double> plastic;
        for (const controller::PlasticSynapse& p : networks[k].first().plastic) plastic.push_back(state.firstEff(p.index));
        for (const controller::PlasticSynapse& p : networks[k].second().plastic) plastic.push_back(state.secondEff(p.index));
        step.plasticWeights.push_back(std::move(plastic));
        if (m_recording.weights.size() == k) {
            m_recording.weights.push_back({std::vector<double>(state.firstEff.data(), state.firstEff.data() + state.firstEff.size()),
                                           std::vector<double>(state.secondEff.data(), state.secondEff.data() + state.secondEff.size())});
        }
        double sum = 0.0;
        int count = 0;
        addPlastic(networks[k].first(), state.firstW, sum, count);
        addPlastic(networks[k].second(), state.secondW, sum, count);
        step.meanPlasticWeight.push_back(count > 0 ? std::optional<double>(sum / count) : std::nullopt);
    }
    step.rightTouches = world.rightTouches();
    step.wrongTouches = world.wrongTouches();
    step.collisions = world.collisions();
    step.lights = {world.light(sim::LightId::A), world.light(sim::LightId::B)};
    step.events = view.events;
    m_recording.steps.push_back(std::move(step));
}

std::vector<std::string> traceColumns(const TraceRecording& recording)
{
    std::vector<std::string> columns{"time", "x", "y", "heading", "left", "right", "driving_layer"};
    for (const char* name : kExternalNames) columns.emplace_back(name);
    for (std::size_t k = 0; k < recording.layerNames.size(); ++k)
        for (int o = 0; o < recording.layerOutputCounts[k]; ++o)
            columns.push_back(recording.layerNames[k] + "_out" + std::to_string(o));
    for (const std::string& name : recording.layerNames) columns.push_back(name + "_mean_plastic_w");
    for (const char* name : {"right_touches", "wrong_touches", "collisions", "light_a_x", "light_a_y", "light_b_x",
                             "light_b_y"})
        columns.emplace_back(name);
    return columns;
}

std::string traceCsv(const TraceRecording& recording)
{
    std::string csv;
    const std::vector<std::string> columns = traceColumns(recording);
    for (std::size_t i = 0; i < columns.size(); ++i) csv += (i ? "," : "") + columns[i];
    csv += '\n';
    for (const TraceStep& s : recording.steps) {
        std::vector<std::string> cells{number(s.step * recording.world.controlPeriod), number(s.pose.x),
                                       number(s.pose.y), number(s.pose.heading), number(s.left), number(s.right),
                                       recording.layerNames[static_cast<std::size_t>(s.drivingLayer)]};
        for (double value : s.external) cells.push_back(number(value));
        for (const std::vector<double>& outputs : s.layerOutputs)
            for (double value : outputs) cells.push_back(number(value));
        for (const std::optional<double>& w : s.meanPlasticWeight) cells.push_back(w ? number(*w) : "");
        cells.push_back(std::to_string(s.rightTouches));
        cells.push_back(std::to_string(s.wrongTouches));
        cells.push_back(std::to_string(s.collisions));
        for (const sim::Vec2& light : s.lights) {
            cells.push_back(number(light.x));
            cells.push_back(number(light.y));
        }
        for (std::size_t i = 0; i < cells.size(); ++i) csv += (i ? "," : "") + cells[i];
        csv += '\n';
    }
    return csv;
}

} // namespace replay
