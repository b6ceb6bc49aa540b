// tests/sim/world_slow_test.cpp: long invariant sweeps (label "slow"): the robot never ends a step inside
// an obstacle or outside the arena, and the measurement behind continuousPhysics = true.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "common/rng.h"
#include "sim/world.h"
#include "world_test_util.h"

namespace {

/// Same tolerance as world_test.cpp: Box2D's slop and skin with room for rounding.
constexpr double kPenetrationTolerance = 0.05;

struct SweepResult {
    double maxPenetration = -1e9;
    long contactSteps = 0;
    long steps = 0;
};

/// 100 seeds x 1000 steps of random commands, held for 1-20 steps and biased forward (so walls and
/// obstacles are met often), checking every step's end pose and readings.
SweepResult sweep(const sim::WorldConfig& config, bool assertInvariants)
{
    SweepResult result;
    for (std::uint64_t seed = 0; seed < 100; ++seed) {
        sim::World world(config, seed, {sim::LightId::A, sim::LightMode::RelocateOnTouch, {}, {}, {}});
        common::Rng rng(common::deriveSeed({seed, 0xc0ffee}));
        sim::WheelCommand command;
        int hold = 0;
        for (int k = 0; k < 1000; ++k) {
            if (hold-- <= 0) {
                command = {rng.uniform(-0.6, 1.0), rng.uniform(-0.6, 1.0)};
                if (rng.bernoulli(0.3)) command = {1.0, 1.0};  // full speed, head-on into whatever is there
                hold = static_cast<int>(rng.below(20));
            }
            const sim::StepEvents e = world.step(command);
            const double depth = simtest::penetration(world);
            result.maxPenetration = std::max(result.maxPenetration, depth);
            result.contactSteps += e.collided ? 1 : 0;
            ++result.steps;
            if (assertInvariants) {
                if (depth > kPenetrationTolerance) {
                    ADD_FAILURE() << "seed " << seed << " step " << k << ": penetration " << depth << " cm at ("
                                  << world.pose().x << ", " << world.pose().y << ")";
                    return result;
                }
                const sim::Readings r = world.sense();
                for (double v : r.ir) EXPECT_TRUE(v >= 0.0 && v <= 1.0);
                for (double v : r.light) EXPECT_TRUE(v >= 0.0 && v <= 1.0);
            }
        }
    }
    return result;
}

TEST(WorldInvariants, StopModeNeverEndsAStepInsideAnything)
{
    const SweepResult r = sweep(sim::WorldConfig{}, true);
    std::printf("stop: max penetration %.4f cm, in contact %.1f%% of %ld steps\n", r.maxPenetration,
                100.0 * static_cast<double>(r.contactSteps) / static_cast<double>(r.steps), r.steps);
    EXPECT_LE(r.maxPenetration, kPenetrationTolerance);
    EXPECT_GT(r.contactSteps, r.steps / 50);  // the sweep does exercise contacts
}

TEST(WorldInvariants, SlideModeNeverEndsAStepInsideAnything)
{
    sim::WorldConfig config;
    config.collisionMode = sim::CollisionMode::Slide;
    const SweepResult r = sweep(config, true);
    std::printf("slide: max penetration %.4f cm, in contact %.1f%% of %ld steps\n", r.maxPenetration,
                100.0 * static_cast<double>(r.contactSteps) / static_cast<double>(r.steps), r.steps);
    EXPECT_LE(r.maxPenetration, kPenetrationTolerance);
}

TEST(WorldInvariants, WithoutContinuousPhysicsTheRobotSinksIn)
{
    // The measurement behind the default continuousPhysics = true: discrete steps of 2 cm let the robot
    // end a step well inside a wall or obstacle, even with two substeps.
    for (int substeps : {1, 2}) {
        sim::WorldConfig config;
        config.continuousPhysics = false;
        config.physicsSubsteps = substeps;
        const SweepResult r = sweep(config, false);
        std::printf("TOI off, %d substep(s): max penetration %.4f cm\n", substeps, r.maxPenetration);
        EXPECT_GT(r.maxPenetration, 0.2);
    }
}

}  // namespace
