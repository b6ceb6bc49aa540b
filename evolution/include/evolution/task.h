// evolution/task.h: the tasks and one trial, where sim and controller meet (SPEC sections 2 and 4.2).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "controller/layered_controller.h"
#include "evolution/ga_config.h"
#include "sim/types.h"
#include "sim/world_config.h"

namespace sim {
class World;
}  // namespace sim

namespace evolution {

/// The two task families of the paper.
enum class TaskKind {
    Phototaxis,  ///< PHOTO: reach the light named by the conditional input; f = 1 - mean distance / diagonal
    Learning,    ///< LEARN: touch the unnamed target; f = right touches - wrong touches
};

/// One task: its kind, length, obstacles and how the target is drawn.
struct TaskConfig {
    TaskKind kind = TaskKind::Phototaxis;
    int steps = 200;                  ///< [P] 200 for PHOTO, 400 for LEARN
    int obstacles = 10;               ///< the world's obstacle count (0: PHOTO-free); runTrial puts it into
                                      ///< WorldConfig::obstacleCount, which no world file holds
    double targetAProbability = 0.5;  ///< [P] 0.5; 2/3 in E1b

    /// Throws common::Error naming the field.
    void validate() const;
};

TaskKind parseTaskKind(const std::string& text);  ///< "phototaxis" / "learning"
const char* toString(TaskKind kind);
/// The paper's defaults for a kind: PHOTO 200 steps, LEARN 400 steps.
TaskConfig defaultTask(TaskKind kind, int obstacles);

/// The outcome of one trial: the fitness and the raw figures behind it.
struct TrialResult {
    double fitness = 0.0;       ///< higher is better
    double meanDistance = 0.0;  ///< cm, mean over steps 1..T of the robot-to-target distance
    int rightTouches = 0;
    int wrongTouches = 0;
    int collisions = 0;
    sim::LightId target = sim::LightId::A;
    /// Control steps in which a layer of TrialContext::countedDrivers drove the wheels (0 when none is counted): a
    /// diagnostic only, never part of the fitness, the files of a trial or its equality with another.
    int countedDriverSteps = 0;
};

/// What one step looked like, for traces (replay --trace) and diagnostics.
struct StepView {
    int step = 0;                                        ///< 1-based control step just taken
    const sim::World* world = nullptr;                   ///< after the step
    const double* external = nullptr;                    ///< the controller's external inputs this step
    const controller::ControllerState* state = nullptr;  ///< every layer's activations and plastic weights
    controller::ControlOutput output;                    ///< wheel command and driving layer
    sim::StepEvents events;
};

/// Receives every step of a trial; the default does nothing.
class StepObserver {
public:
    virtual ~StepObserver() = default;
    /// Called once before the first step with the fresh world.
    virtual void onStart(const sim::World& world) { (void)world; }
    virtual void onStep(const StepView& view) = 0;
};

/// Where the controller's external conditional input (controller::kConditional) comes from.
enum class ConditionalSource {
    Task,        ///< the task's rule (externalInputs): PHOTO gives the target, LEARN gives 0
    LastTouch,   ///< SPEC section 7's ideal learner: 0 (light A) until a touch, then the target that touch and
                 ///< its feedback imply (touched light if +1, the other if -1), held until the next touch
    TrueTarget,  ///< SPEC section 7's oracle: the trial's target (0 = A, 1 = B) on every step, also in LEARN
};

/// Everything a trial needs besides the controller and the seed.
struct TrialContext {
    sim::WorldConfig world;
    TaskConfig task;
    ConditionalSource conditional = ConditionalSource::Task;  ///< others only for reference controllers
    /// Bit i set: the steps layer i drives are counted in TrialResult::countedDriverSteps (layers 0..63; the run loop's
    /// per-generation census of a stage's new layers). 0: nothing counted. Never changes a trial's other results.
    std::uint64_t countedDrivers = 0;
};

/// The last-touch rule of ConditionalSource::LastTouch, one step: given this step's external inputs (contact
/// and feedback pulses) and the conditional held so far (0 = A, 1 = B), the conditional to use from now on.
double lastTouchConditional(const double* external, double held);

/// Builds the controller's external input vector (controller::ExternalInput order) from the readings.
/// PHOTO: feedback 0 and the conditional input = 1 if the target is B; LEARN: conditional 0 (not given).
void externalInputs(const sim::Readings& readings, TaskKind kind, sim::LightId target, double* out);

/// Runs one trial from `trialSeed`: the target, the world and the plastic weights all derive from it,
/// so the result depends only on (controller, context, trialSeed).
TrialResult runTrial(const controller::Controller& ctrl, const TrialContext& context, std::uint64_t trialSeed,
                     StepObserver* observer = nullptr);

/// Places the world of the trial `trialSeed` of `task` (obstacles, lights, robot start) as runTrial would,
/// without running it; throws runTrial's common::Error ("world placement: could not place ...") if the world
/// has no room for them.
void checkTrialPlacement(const sim::WorldConfig& world, const TaskConfig& task, std::uint64_t trialSeed);

}  // namespace evolution
