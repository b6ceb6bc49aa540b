// evolution/trace.h: a step-by-step recording of one trial through runTrial's observer hook (replay --trace and
// --render, the report's replays). A recording is an exact re-run: the observer only reads.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "controller/layered_controller.h"
#include "controller/paper_layouts.h"
#include "evolution/task.h"
#include "sim/types.h"
#include "sim/world_config.h"

namespace evolution {

/// One control step as recorded (after the step).
struct TraceStep {
    int step = 0;  ///< 1-based
    sim::Pose pose;
    double left = 0.0;  ///< wheel commands, [-1, 1]
    double right = 0.0;
    int drivingLayer = 0;
    std::array<double, controller::kExternalInputCount> external{};  ///< the inputs the controller read
    std::vector<std::vector<double>> layerInputs;   ///< per layer, its inputs (no bias) as it read them
    std::vector<std::vector<double>> layerHidden;   ///< per layer, its hidden activations (may be empty)
    std::vector<std::vector<double>> layerOutputs;  ///< per layer, its output activations
    /// Per layer, the effective weight (fixed part + sign * scale * w) of every plastic synapse after the step, in
    /// the order of controller::plasticSynapseOffsets(net, 0) then (net, 1).
    std::vector<std::vector<double>> plasticWeights;
    std::vector<std::optional<double>> meanPlasticWeight;  ///< per layer; empty if it has no plastic synapse
    int rightTouches = 0;
    int wrongTouches = 0;
    int collisions = 0;
    std::array<sim::Vec2, 2> lights{};  ///< light A and B after the step (LEARN relocates them on a touch)
    sim::StepEvents events;
};

/// A whole trial: the scene and every step.
struct TraceRecording {
    sim::WorldConfig world;
    std::vector<sim::Obstacle> obstacles;
    sim::LightId target = sim::LightId::A;
    sim::Pose start;
    std::array<sim::Vec2, 2> startLights{};
    std::vector<std::string> layerNames;
    std::vector<int> layerOutputCounts;
    std::vector<TraceStep> steps;
    /// Per layer, the effective weight matrices {first, second} after step 1 (column-major, rows = target units;
    /// `second` empty without a hidden layer): the fixed synapses' weights, which never change.
    std::vector<std::array<std::vector<double>, 2>> weights;
};

/// Records a trial through runTrial's observer hook. `ctrl` must outlive the recorder; it tells which synapses
/// are plastic (the masks of each network).
class TraceRecorder : public StepObserver {
public:
    explicit TraceRecorder(const controller::Controller& ctrl);
    void onStart(const sim::World& world) override;
    void onStep(const StepView& view) override;
    const TraceRecording& recording() const { return m_recording; }

private:
    const controller::Controller* m_controller;
    TraceRecording m_recording;
};

/// External input names, in controller::ExternalInput order: light_a, light_b, ir_left, ir_centre, ir_right,
/// contact_a, contact_b, feedback, conditional ("?" out of range).
const char* externalInputName(int index);

}  // namespace evolution
