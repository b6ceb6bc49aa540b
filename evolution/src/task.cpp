// evolution/src/task.cpp: one trial of a task: the sense-think-act loop and its score (SPEC 4.1, 4.2).
#include "evolution/task.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "common/rng.h"
#include "controller/paper_layouts.h"
#include "sim/world.h"

namespace evolution {

namespace {

// Stream tags: each draw of a trial comes from its own stream, so adding one never shifts another.
constexpr std::uint64_t kTargetStream = 1;
constexpr std::uint64_t kWorldStream = 2;
constexpr std::uint64_t kLifeStream = 3;

}  // namespace

void TaskConfig::validate() const
{
    std::ostringstream message;
    if (steps < 1 || steps > 1000000) {
        message << "task.steps = " << steps << ": expected 1..1000000";
    } else if (obstacles < 0 || obstacles > 1000) {
        message << "task.obstacles = " << obstacles << ": expected 0..1000";
    } else if (!(targetAProbability >= 0.0 && targetAProbability <= 1.0)) {
        message << "task.targetAProbability = " << targetAProbability << ": expected [0, 1]";
    } else {
        return;
    }
    throw common::Error(message.str());
}

TaskKind parseTaskKind(const std::string& text)
{
    if (text == "phototaxis") return TaskKind::Phototaxis;
    if (text == "learning") return TaskKind::Learning;
    throw common::Error("expected \"phototaxis\" or \"learning\", got \"" + text + "\"");
}

const char* toString(TaskKind kind) { return kind == TaskKind::Phototaxis ? "phototaxis" : "learning"; }

TaskConfig defaultTask(TaskKind kind, int obstacles)
{
    TaskConfig task;
    task.kind = kind;
    task.steps = kind == TaskKind::Phototaxis ? 200 : 400;
    task.obstacles = obstacles;
    return task;
}

void externalInputs(const sim::Readings& readings, TaskKind kind, sim::LightId target, double* out)
{
    using namespace controller;
    out[kLightA] = readings.light[0];
    out[kLightB] = readings.light[1];
    out[kIrLeft] = readings.ir[0];
    out[kIrCentre] = readings.ir[1];
    out[kIrRight] = readings.ir[2];
    out[kContactA] = readings.contact[0];
    out[kContactB] = readings.contact[1];
    out[kFeedback] = kind == TaskKind::Learning ? readings.feedback : 0.0;
    // [C] 0 means target A, 1 means B; in LEARN the target is not given to the robot.
    out[kConditional] = (kind == TaskKind::Phototaxis && target == sim::LightId::B) ? 1.0 : 0.0;
}

double lastTouchConditional(const double* external, double held)
{
    using namespace controller;
    const double feedback = external[kFeedback];
    if (feedback == 0.0) return held;  // no touch this step (a touch always comes with feedback +1 or -1)
    const bool right = feedback > 0.0;
    if (external[kContactA] > 0.5) return right ? 0.0 : 1.0;  // touched A: A if right, else B
    if (external[kContactB] > 0.5) return right ? 1.0 : 0.0;  // touched B: B if right, else A
    return held;
}

void checkTrialPlacement(const sim::WorldConfig& world, const TaskConfig& task, std::uint64_t trialSeed)
{
    sim::WorldConfig worldConfig = world;
    worldConfig.obstacleCount = task.obstacles;
    sim::checkPlacement(worldConfig, common::deriveSeed({trialSeed, kWorldStream}));
}

TrialResult runTrial(const controller::Controller& ctrl, const TrialContext& context, std::uint64_t trialSeed,
                     StepObserver* observer)
{
    const TaskConfig& task = context.task;
    TrialResult result;
    common::Rng targetRng(common::deriveSeed({trialSeed, kTargetStream}));
    result.target = targetRng.uniform() < task.targetAProbability ? sim::LightId::A : sim::LightId::B;

    sim::WorldConfig worldConfig = context.world;
    worldConfig.obstacleCount = task.obstacles;
    sim::TrialSetup setup;
    setup.target = result.target;
    setup.lightMode = task.kind == TaskKind::Learning ? sim::LightMode::RelocateOnTouch : sim::LightMode::Static;
    sim::World world(worldConfig, common::deriveSeed({trialSeed, kWorldStream}), setup);

    controller::ControllerState state = controller::makeState(ctrl);
    common::Rng lifeRng(common::deriveSeed({trialSeed, kLifeStream}));
    controller::resetLife(ctrl, state, lifeRng);

    std::array<double, controller::kExternalInputCount> external{};
    if (observer) observer->onStart(world);
    double distanceSum = 0.0;
    double held = 0.0;  // ConditionalSource::LastTouch: light A until the first touch says otherwise
    for (int t = 1; t <= task.steps; ++t) {
        externalInputs(world.sense(), task.kind, result.target, external.data());
        if (context.conditional == ConditionalSource::LastTouch) {
            held = lastTouchConditional(external.data(), held);
            external[controller::kConditional] = held;
        } else if (context.conditional == ConditionalSource::TrueTarget) {
            external[controller::kConditional] = result.target == sim::LightId::B ? 1.0 : 0.0;
        }
        const controller::ControlOutput output = controller::step(ctrl, state, external);
        // Branch-free: one shift and add a step, the same whether or not anything is counted.
        if (output.drivingLayer < 64)
            result.countedDriverSteps += static_cast<int>((context.countedDrivers >> output.drivingLayer) & 1U);
        const sim::StepEvents events = world.step({output.left, output.right});
        distanceSum += world.distanceToTarget();
        if (observer) {
            StepView view;
            view.step = t;
            view.world = &world;
            view.external = external.data();
            view.state = &state;
            view.output = output;
            view.events = events;
            observer->onStep(view);
        }
    }
    result.meanDistance = distanceSum / task.steps;
    result.rightTouches = world.rightTouches();
    result.wrongTouches = world.wrongTouches();
    result.collisions = world.collisions();
    if (task.kind == TaskKind::Phototaxis) {
        const double diagonal = std::hypot(worldConfig.arenaWidth, worldConfig.arenaHeight);
        result.fitness = 1.0 - result.meanDistance / diagonal;
    } else {
        result.fitness = static_cast<double>(result.rightTouches - result.wrongTouches);
    }
    return result;
}

}  // namespace evolution
