// tests/sim/world_test.cpp: World stepping: kinematics, the collision rules, touches, determinism.
#include "sim/world.h"

#include <cmath>
#include <cstdint>
#include <numbers>

#include <gtest/gtest.h>

#include "common/rng.h"
#include "world_test_util.h"

namespace {

using simtest::emptyArena;
using simtest::scene;

constexpr double kPi = std::numbers::pi;

/// Largest penetration a step may end with, cm. Box2D keeps resting contacts within b2_linearSlop
/// (0.005 cm) of the polygon skin (0.01 cm); a time-of-impact event stops 0.015 cm inside the skin. 0.05 cm
/// leaves room for those plus float rounding and is still well below anything a sensor would notice.
constexpr double kPenetrationTolerance = 0.05;

TEST(WorldStep, EqualWheelSpeedsDriveStraight)
{
    const sim::WorldConfig config = emptyArena();
    const double heading = 0.7;
    sim::World world(config, 1, scene({30.0, 30.0, heading}));
    const double v = 0.6 * config.maxWheelSpeed;
    for (int k = 0; k < 10; ++k) {
        const sim::Pose before = world.pose();
        world.step({0.6, 0.6});
        const sim::Pose after = world.pose();
        EXPECT_NEAR(std::hypot(after.x - before.x, after.y - before.y), v * config.controlPeriod, 1e-6);
        EXPECT_NEAR(after.x - before.x, v * config.controlPeriod * std::cos(heading), 1e-6);
        EXPECT_NEAR(after.y - before.y, v * config.controlPeriod * std::sin(heading), 1e-6);
        EXPECT_DOUBLE_EQ(after.heading, heading);
    }
    EXPECT_EQ(world.stepCount(), 10);
}

TEST(WorldStep, OppositeSpeedsTurnOnTheSpot)
{
    const sim::WorldConfig config = emptyArena();
    sim::World world(config, 1, scene({40.0, 60.0, 0.0}));
    world.step({-0.5, 0.5});
    const sim::Pose p = world.pose();
    EXPECT_DOUBLE_EQ(p.x, 40.0);
    EXPECT_DOUBLE_EQ(p.y, 60.0);
    const double omega = 2.0 * 0.5 * config.maxWheelSpeed / config.wheelBase;  // (vr - vl) / b
    EXPECT_NEAR(p.heading, omega * config.controlPeriod, 1e-12);
}

TEST(WorldStep, ArcEndsOnTheCircleOfTheKinematics)
{
    const sim::WorldConfig config = emptyArena();
    sim::World world(config, 1, scene({50.0, 40.0, 0.0}));
    const double vl = 0.2 * config.maxWheelSpeed;
    const double vr = 0.8 * config.maxWheelSpeed;
    const double v = 0.5 * (vl + vr);
    const double w = (vr - vl) / config.wheelBase;
    const double radius = v / w;  // the centre of the turn is at (50, 40 + radius)
    for (int k = 1; k <= 5; ++k) {
        world.step({0.2, 0.8});
        const double theta = w * config.controlPeriod * k;
        EXPECT_NEAR(world.pose().x, 50.0 + radius * std::sin(theta), 1e-9);
        EXPECT_NEAR(world.pose().y, 40.0 + radius * (1.0 - std::cos(theta)), 1e-9);
    }
}

TEST(WorldStep, CommandsAreClampedToMaxSpeed)
{
    const sim::WorldConfig config = emptyArena();
    sim::World world(config, 1, scene({20.0, 50.0, 0.0}));
    world.step({3.0, 7.0});
    EXPECT_NEAR(world.pose().x - 20.0, config.maxWheelSpeed * config.controlPeriod, 1e-9);
}

TEST(WorldStep, SubstepsGiveTheSameFreeMotion)
{
    sim::WorldConfig config = emptyArena();
    sim::World one(config, 1, scene({50.0, 50.0, 0.3}));
    config.physicsSubsteps = 4;
    sim::World four(config, 1, scene({50.0, 50.0, 0.3}));
    for (int k = 0; k < 8; ++k) {
        one.step({0.3, 0.9});
        four.step({0.3, 0.9});
    }
    EXPECT_NEAR(one.pose().x, four.pose().x, 1e-9);
    EXPECT_NEAR(one.pose().y, four.pose().y, 1e-9);
    EXPECT_NEAR(one.pose().heading, four.pose().heading, 1e-12);
}

/// Drives full speed into the left wall (normal +x) at `angle` from the normal.
class WallApproach : public ::testing::TestWithParam<double> {};

TEST_P(WallApproach, StopsWithoutSlidingThenTurnsAndLeaves)
{
    const double angleDeg = GetParam();
    const double alpha = angleDeg * kPi / 180.0;
    const sim::WorldConfig config = emptyArena();
    const double x0 = 10.0;
    const double y0 = 30.0;
    // Heading pi - alpha points into the wall, alpha away from its inward normal, drifting towards +y.
    sim::World world(config, 1, scene({x0, y0, kPi - alpha}));
    const double r = config.robotRadius;

    int contactStep = -1;
    for (int k = 0; k < 20; ++k) {
        const sim::Pose before = world.pose();
        const bool wasTouching = k > 0 && contactStep >= 0;
        const sim::StepEvents e = world.step({1.0, 1.0});
        const sim::Pose after = world.pose();
        if (wasTouching) {
            EXPECT_LT(std::abs(after.y - before.y), 0.1) << "slid along the wall at step " << k;
            EXPECT_FALSE(e.newCollision);
        }
        if (e.collided && contactStep < 0) {
            contactStep = k;
            EXPECT_TRUE(e.newCollision);
        }
        EXPECT_LE(simtest::penetration(world), kPenetrationTolerance);
    }
    ASSERT_GE(contactStep, 0) << "never reached the wall";
    EXPECT_EQ(world.collisions(), 1);
    // Where it stopped: the point of first contact, (x0 - r) * tan(alpha) along the wall from the start.
    EXPECT_NEAR(world.pose().x, r, kPenetrationTolerance);
    EXPECT_NEAR(world.pose().y, y0 + (x0 - r) * std::tan(alpha), 0.1);

    // Turn on the spot until it faces away from the wall (heading within 0.2 rad of 0).
    int turns = 0;
    while (std::abs(world.pose().heading) > 0.2 && turns < 100) {
        const sim::Pose before = world.pose();
        world.step({0.5, -0.5});  // 0.377 rad per step, so some step lands within 0.2 of 0
        EXPECT_NEAR(world.pose().x, before.x, 0.01);
        EXPECT_NEAR(world.pose().y, before.y, 0.01);
        ++turns;
    }
    ASSERT_LT(turns, 100);
    // And drive away: free of the wall, at full speed again.
    for (int k = 0; k < 5; ++k) world.step({1.0, 1.0});
    EXPECT_GT(world.pose().x, r + 9.0);
    const sim::Pose before = world.pose();
    const sim::StepEvents e = world.step({1.0, 1.0});
    EXPECT_FALSE(e.collided);
    EXPECT_NEAR(std::hypot(world.pose().x - before.x, world.pose().y - before.y), 2.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(FromNormal, WallApproach, ::testing::Values(0.0, 30.0, 60.0));

TEST(WorldCollision, StopModeHoldsAgainstAnObstacleCorner)
{
    // A box turned 45 degrees presents a corner; the robot drives at it slightly off-centre.
    const sim::WorldConfig config = emptyArena();
    const sim::Obstacle diamond{{50.0, 50.0}, 2.0, 2.0, kPi / 4.0};
    sim::World world(config, 1, scene({40.0, 50.3, 0.0}, {80, 80}, {80, 20}, {diamond}));
    for (int k = 0; k < 15; ++k) {
        world.step({1.0, 1.0});
        EXPECT_LE(simtest::penetration(world), kPenetrationTolerance);
    }
    const sim::Pose p1 = world.pose();
    world.step({1.0, 1.0});
    EXPECT_LT(std::hypot(world.pose().x - p1.x, world.pose().y - p1.y), 0.1);
    EXPECT_GE(world.collisions(), 1);
}

TEST(WorldCollision, SlideModeSlidesAlongTheWall)
{
    sim::WorldConfig config = emptyArena();
    config.collisionMode = sim::CollisionMode::Slide;
    const double alpha = 60.0 * kPi / 180.0;
    sim::World world(config, 1, scene({10.0, 30.0, kPi - alpha}));
    for (int k = 0; k < 8; ++k) world.step({1.0, 1.0});  // reaches the wall after about 5 steps
    const sim::Pose before = world.pose();
    const sim::StepEvents e = world.step({1.0, 1.0});
    EXPECT_TRUE(e.collided);
    // Frictionless: the tangential part of the 2 cm step survives, 2 sin 60 = 1.73 cm.
    EXPECT_NEAR(world.pose().y - before.y, 2.0 * std::sin(alpha), 0.05);
    EXPECT_LE(simtest::penetration(world), kPenetrationTolerance);
}

TEST(WorldCollision, HaltStepsBlockTranslationAfterANewCollision)
{
    sim::WorldConfig config = emptyArena();
    config.haltSteps = 3;
    sim::World world(config, 1, scene({4.0, 50.0, kPi}));  // rim 1.25 cm from the left wall, facing it
    sim::StepEvents e = world.step({1.0, 1.0});
    ASSERT_TRUE(e.newCollision);
    // Turn to face away: the halt does not stop rotation.
    while (std::abs(world.pose().heading) > 0.12) world.step({0.3, -0.3});  // 0.226 rad per step
    const int turned = world.stepCount() - 1;
    ASSERT_GE(turned, 3);  // the halt (3 steps) has run out while turning
    const sim::Pose start = world.pose();
    world.step({1.0, 1.0});
    EXPECT_GT(world.pose().x, start.x + 1.5);

    // Now with an immediate attempt to leave: it stays put for exactly 3 steps.
    sim::World again(config, 1, scene({4.0, 50.0, kPi}));
    again.step({1.0, 1.0});
    const double xHit = again.pose().x;
    int still = 0;
    for (int k = 0; k < 6; ++k) {
        again.step({-1.0, -1.0});                             // reverse: away from the wall, allowed by the `stop` rule
        if (std::abs(again.pose().x - xHit) < 0.01) ++still;  // the solver may still ease it out of its slop
    }
    EXPECT_EQ(still, 3);
    EXPECT_GT(again.pose().x, xHit + 5.0);
}

TEST(WorldCollision, CountsEachNewContact)
{
    const sim::WorldConfig config = emptyArena();
    sim::World world(config, 1, scene({6.0, 50.0, kPi}));
    for (int k = 0; k < 5; ++k) world.step({1.0, 1.0});
    EXPECT_EQ(world.collisions(), 1);
    for (int k = 0; k < 5; ++k) world.step({-1.0, -1.0});  // back off
    EXPECT_EQ(world.collisions(), 1);
    for (int k = 0; k < 8; ++k) world.step({1.0, 1.0});  // and hit it again
    EXPECT_EQ(world.collisions(), 2);
}

TEST(WorldTouch, LearnCountsRightTouchPulsesAndRelocates)
{
    const sim::WorldConfig config = emptyArena();
    const sim::Vec2 a{56.0, 50.0};
    const sim::Vec2 b{50.0, 85.0};
    sim::World world(config, 3, scene({50.0, 50.0, 0.0}, a, b, {}, sim::LightMode::RelocateOnTouch, sim::LightId::A));
    EXPECT_EQ(world.sense().contact[0], 0.0);
    const sim::StepEvents e = world.step({1.0, 1.0});  // 6 cm -> 4 cm <= 4.75 cm: a touch of A
    ASSERT_TRUE(e.touched);
    EXPECT_EQ(e.touchedLight, sim::LightId::A);
    EXPECT_TRUE(e.correct);
    EXPECT_EQ(world.rightTouches(), 1);
    EXPECT_EQ(world.wrongTouches(), 0);
    EXPECT_EQ(world.lightMoves(), 1);

    const sim::Readings r = world.sense();
    EXPECT_EQ(r.contact[0], 1.0);
    EXPECT_EQ(r.contact[1], 0.0);
    EXPECT_EQ(r.feedback, 1.0);

    // Both lights moved, under the placement rule, and away from the robot.
    const sim::Vec2 newA = world.light(sim::LightId::A);
    const sim::Vec2 newB = world.light(sim::LightId::B);
    EXPECT_FALSE(newA.x == a.x && newA.y == a.y);
    EXPECT_FALSE(newB.x == b.x && newB.y == b.y);
    EXPECT_GE(world.distanceToLight(sim::LightId::A), config.relocationDistance);
    EXPECT_GE(world.distanceToLight(sim::LightId::B), config.relocationDistance);
    EXPECT_GE(std::hypot(newA.x - newB.x, newA.y - newB.y), config.lightSeparation);
    for (const sim::Vec2 l : {newA, newB}) {
        EXPECT_GE(l.x, config.lightClearance);
        EXPECT_LE(l.x, config.arenaWidth - config.lightClearance);
        EXPECT_GE(l.y, config.lightClearance);
        EXPECT_LE(l.y, config.arenaHeight - config.lightClearance);
    }

    // The pulse lasts one step.
    const sim::StepEvents next = world.step({0.0, 0.0});
    EXPECT_FALSE(next.touched);
    const sim::Readings later = world.sense();
    EXPECT_EQ(later.contact[0], 0.0);
    EXPECT_EQ(later.feedback, 0.0);
    EXPECT_EQ(world.rightTouches(), 1);
}

TEST(WorldTouch, LearnWrongTouchGivesNegativeFeedback)
{
    const sim::WorldConfig config = emptyArena();
    sim::World world(
        config, 3,
        scene({50.0, 50.0, 0.0}, {56.0, 50.0}, {50.0, 85.0}, {}, sim::LightMode::RelocateOnTouch, sim::LightId::B));
    const sim::StepEvents e = world.step({1.0, 1.0});
    ASSERT_TRUE(e.touched);
    EXPECT_FALSE(e.correct);
    EXPECT_EQ(world.wrongTouches(), 1);
    EXPECT_EQ(world.rightTouches(), 0);
    EXPECT_EQ(world.sense().feedback, -1.0);
    EXPECT_EQ(world.sense().contact[0], 1.0);
    world.step({0.0, 0.0});
    EXPECT_EQ(world.sense().feedback, 0.0);
}

TEST(WorldTouch, NearerLightCountsWhenBothInReach)
{
    const sim::WorldConfig config = emptyArena();
    sim::World world(config, 3,
                     scene({50.0, 50.0, 0.0}, {54.0, 50.0}, {50.0, 53.0}, {}, sim::LightMode::RelocateOnTouch));
    const sim::StepEvents e = world.step({0.0, 0.0});
    ASSERT_TRUE(e.touched);
    EXPECT_EQ(e.touchedLight, sim::LightId::B);
    EXPECT_EQ(world.sense().contact[1], 1.0);
    EXPECT_EQ(world.sense().contact[0], 0.0);
}

TEST(WorldTouch, PhotoContactWhileWithinReachAndLightsStay)
{
    const sim::WorldConfig config = emptyArena();
    const sim::Vec2 a{54.5, 50.0};  // 4.5 cm <= 4.75 cm
    sim::World world(config, 3, scene({50.0, 50.0, kPi}, a, {50.0, 90.0}));
    EXPECT_EQ(world.sense().contact[0], 1.0);  // already at the start
    EXPECT_EQ(world.sense().contact[1], 0.0);
    for (int k = 0; k < 3; ++k) {
        world.step({0.0, 0.0});
        EXPECT_EQ(world.sense().contact[0], 1.0);
        EXPECT_EQ(world.sense().feedback, 0.0);
    }
    EXPECT_EQ(world.rightTouches(), 0);
    EXPECT_EQ(world.lightMoves(), 0);
    EXPECT_EQ(world.light(sim::LightId::A).x, a.x);
    world.step({1.0, 1.0});  // heading pi: away from A, to 6.5 cm
    EXPECT_EQ(world.sense().contact[0], 0.0);
}

TEST(WorldTouch, DistanceToTargetFollowsTheSetup)
{
    const sim::WorldConfig config = emptyArena();
    sim::World world(config, 3,
                     scene({50.0, 50.0, 0.0}, {80.0, 50.0}, {50.0, 90.0}, {}, sim::LightMode::Static, sim::LightId::B));
    EXPECT_DOUBLE_EQ(world.distanceToTarget(), 40.0);
    EXPECT_DOUBLE_EQ(world.distanceToLight(sim::LightId::A), 30.0);
}

/// A fixed random command sequence: held for a few steps each, biased forward so the robot meets things.
std::vector<sim::WheelCommand> commandSequence(std::uint64_t seed, int steps)
{
    common::Rng rng(seed);
    std::vector<sim::WheelCommand> commands;
    sim::WheelCommand current;
    while (static_cast<int>(commands.size()) < steps) {
        current = {rng.uniform(-0.5, 1.0), rng.uniform(-0.5, 1.0)};
        const int hold = 1 + static_cast<int>(rng.below(10));
        for (int k = 0; k < hold && static_cast<int>(commands.size()) < steps; ++k) commands.push_back(current);
    }
    return commands;
}

TEST(WorldDeterminism, SameSeedSameCommandsGiveBitIdenticalPoses)
{
    sim::WorldConfig config;
    config.sensorNoise = 0.05;
    config.motorNoise = 0.1;
    const sim::TrialSetup setup{sim::LightId::A, sim::LightMode::RelocateOnTouch, {}, {}, {}};
    sim::World a(config, 99, setup);
    sim::World b(config, 99, setup);
    for (const sim::WheelCommand& c : commandSequence(5, 400)) {
        a.step(c);
        b.step(c);
        ASSERT_EQ(a.pose().x, b.pose().x);
        ASSERT_EQ(a.pose().y, b.pose().y);
        ASSERT_EQ(a.pose().heading, b.pose().heading);
        ASSERT_EQ(a.sense().ir, b.sense().ir);
        ASSERT_EQ(a.sense().light, b.sense().light);
    }
    EXPECT_EQ(a.collisions(), b.collisions());
    sim::World other(config, 100, setup);
    EXPECT_NE(other.pose().x, a.pose().x);
}

TEST(WorldNoise, MotorNoisePerturbsButNeverExceedsMaxSpeed)
{
    sim::WorldConfig noisy = emptyArena();
    noisy.motorNoise = 0.3;
    sim::World clean(emptyArena(), 6, scene({30.0, 50.0, 0.0}));
    sim::World world(noisy, 6, scene({30.0, 50.0, 0.0}));
    for (int k = 0; k < 10; ++k) {
        const sim::Pose before = world.pose();
        world.step({1.0, 1.0});
        clean.step({1.0, 1.0});
        EXPECT_LE(std::hypot(world.pose().x - before.x, world.pose().y - before.y), 2.0 + 1e-9);
    }
    EXPECT_NE(world.pose().heading, clean.pose().heading);
    EXPECT_LT(world.pose().x, clean.pose().x);  // noise on a full command can only slow a wheel
}

TEST(WorldNoise, NoiseStreamsDoNotMoveTheLayout)
{
    sim::WorldConfig noisy;
    noisy.sensorNoise = 0.1;
    noisy.motorNoise = 0.1;
    const sim::TrialSetup setup{sim::LightId::A, sim::LightMode::RelocateOnTouch, {}, {}, {}};
    sim::World a(sim::WorldConfig{}, 21, setup);
    sim::World b(noisy, 21, setup);
    EXPECT_EQ(a.pose().x, b.pose().x);
    EXPECT_EQ(a.light(sim::LightId::B).x, b.light(sim::LightId::B).x);
    EXPECT_EQ(a.obstacles().back().angle, b.obstacles().back().angle);
}

TEST(WorldDeterminism, MovedWorldContinuesIdentically)
{
    const sim::WorldConfig config;
    sim::World a(config, 4, {});
    sim::World b(config, 4, {});
    for (int k = 0; k < 10; ++k) {
        a.step({0.8, 0.7});
        b.step({0.8, 0.7});
    }
    sim::World moved = std::move(b);
    for (int k = 0; k < 50; ++k) {
        a.step({0.8, 0.7});
        moved.step({0.8, 0.7});
    }
    EXPECT_EQ(a.pose().x, moved.pose().x);
    EXPECT_EQ(a.pose().y, moved.pose().y);
}

TEST(WorldDeterminism, GoldenTrajectoryHash)
{
    // 200 steps of the default world (10 obstacles, LEARN) from seed 2024 under a fixed command sequence.
    // If the physics or the placement changes on purpose, regenerate: run this test, copy the "actual"
    // hash from the failure message into kGolden, and say why in the commit message.
    constexpr std::uint64_t kGolden = 0x8a3139b31152f531ULL;
    const sim::WorldConfig config;
    sim::World world(config, 2024, {sim::LightId::B, sim::LightMode::RelocateOnTouch, {}, {}, {}});
    std::uint64_t hash = 0xcbf29ce484222325ULL;
    for (const sim::WheelCommand& c : commandSequence(77, 200)) {
        world.step(c);
        simtest::hashPose(hash, world.pose());
    }
    EXPECT_EQ(hash, kGolden) << std::hex << "actual 0x" << hash << " (collisions " << std::dec << world.collisions()
                             << ", touches " << world.rightTouches() + world.wrongTouches() << ")";
    EXPECT_GT(world.collisions(), 0);  // the trajectory exercises the contact path, not only free motion
}

}  // namespace
