// tests/sim/world_sensor_test.cpp: IR and light readings against analytic geometry (SPEC section 4).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/world.h"
#include "world_test_util.h"

namespace {

using simtest::emptyArena;
using simtest::scene;

constexpr double kPi = std::numbers::pi;
/// Box2D works in float: a ray's hit point is good to about 1e-5 cm at these coordinates.
constexpr double kRayTolerance = 1e-4;

/// The analytic reading of a ray from the rim at `angle` towards the right wall x = W, or 0 if out of range.
double rightWallReading(const sim::WorldConfig& c, const sim::Pose& p, double angle)
{
    const double sx = p.x + c.robotRadius * std::cos(angle);
    const double dx = std::cos(angle);
    if (dx <= 0.0) return 0.0;
    const double t = (c.arenaWidth - sx) / dx;
    return t <= c.irRange ? 1.0 - t / c.irRange : 0.0;
}

TEST(WorldSenseIr, WallStraightAheadAtKnownDistance)
{
    const sim::WorldConfig config = emptyArena();
    // Rim 1.5 cm from the right wall.
    sim::World world(config, 1, scene({100.0 - config.robotRadius - 1.5, 50.0, 0.0}));
    const sim::Readings r = world.sense();
    EXPECT_NEAR(r.ir[1], 1.0 - 1.5 / config.irRange, kRayTolerance);
    // The side rays at +-1 rad reach x = W only after (W - sx) / cos(1) > 4 cm: nothing seen.
    EXPECT_EQ(r.ir[0], 0.0);
    EXPECT_EQ(r.ir[2], 0.0);
}

TEST(WorldSenseIr, AngledRaysToAWall)
{
    const sim::WorldConfig config = emptyArena();
    const sim::Pose p{96.0, 50.0, 0.3};
    sim::World world(config, 1, scene(p));
    const sim::Readings r = world.sense();
    const double expected[3] = {rightWallReading(config, p, p.heading + config.irAngle),
                                rightWallReading(config, p, p.heading),
                                rightWallReading(config, p, p.heading - config.irAngle)};
    EXPECT_EQ(expected[0], 0.0);  // the left ray points nearly along the wall
    EXPECT_GT(expected[1], 0.5);
    EXPECT_GT(expected[2], 0.3);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.ir[i], expected[i], kRayTolerance) << "sensor " << i;
}

TEST(WorldSenseIr, LeftAndRightAreInTheDocumentedOrder)
{
    const sim::WorldConfig config = emptyArena();
    // Facing +y along the right wall (x = W on the robot's right): only the right sensor (index 2) sees it.
    const sim::Pose p{100.0 - config.robotRadius - 0.5, 50.0, kPi / 2.0};
    sim::World world(config, 1, scene(p));
    const sim::Readings r = world.sense();
    EXPECT_EQ(r.ir[0], 0.0);
    EXPECT_EQ(r.ir[1], 0.0);
    EXPECT_NEAR(r.ir[2], rightWallReading(config, p, p.heading - config.irAngle), kRayTolerance);
    EXPECT_GT(r.ir[2], 0.0);
}

TEST(WorldSenseIr, NearestOfTwoObstaclesAndRotatedFace)
{
    const sim::WorldConfig config = emptyArena();
    // Two boxes on the centre ray: the nearer face at x = 55, the farther at x = 57. Fixtures are not
    // reported in order, so a reading of the far one would mean the clip is wrong.
    const sim::Obstacle nearBox{{56.0, 50.0}, 1.0, 1.0, 0.0};
    const sim::Obstacle farBox{{59.0, 50.0}, 2.0, 3.0, 0.0};
    sim::World world(config, 1, scene({50.0, 50.0, 0.0}, {80, 80}, {80, 20}, {farBox, nearBox}));
    EXPECT_NEAR(world.sense().ir[1], 1.0 - (55.0 - 52.75) / config.irRange, kRayTolerance);

    // A box turned 45 degrees with a vertex towards the robot: the vertex is at x = c - h*sqrt(2).
    const sim::Obstacle diamond{{57.0, 50.0}, 1.5, 1.5, kPi / 4.0};
    sim::World turned(config, 1, scene({50.0, 50.0, 0.0}, {80, 80}, {80, 20}, {diamond}));
    EXPECT_NEAR(turned.sense().ir[1], 1.0 - (57.0 - 1.5 * std::sqrt(2.0) - 52.75) / config.irRange, kRayTolerance);
}

TEST(WorldSenseIr, NothingInRangeReadsZeroAndNeverTheRobotItself)
{
    const sim::WorldConfig config = emptyArena();
    sim::World world(config, 1, scene({50.0, 50.0, 1.0}));
    const sim::Readings r = world.sense();
    for (double v : r.ir) EXPECT_EQ(v, 0.0);
}

TEST(WorldSenseIr, RobotPressedAgainstAnObstacleReadsOne)
{
    const sim::WorldConfig config = emptyArena();
    const sim::Obstacle box{{60.0, 50.0}, 2.0, 2.0, 0.0};  // face at x = 58
    // Rim 0.004 cm inside the face, as Box2D leaves a robot that stopped on it (within its slop): the
    // ray's start lies inside the box, which Box2D's RayCast would not report (box2d_facts_test.cpp).
    sim::World inside(config, 1, scene({58.0 - config.robotRadius + 0.004, 50.0, 0.0}, {80, 80}, {80, 20}, {box}));
    EXPECT_EQ(inside.sense().ir[1], 1.0);

    // Driven into it: whatever gap the solver leaves (a few thousandths of a cm), the reading is 1 - gap/4.
    sim::World driven(config, 1, scene({50.0, 50.0, 0.0}, {80, 80}, {80, 20}, {box}));
    for (int k = 0; k < 6; ++k) driven.step({1.0, 1.0});
    const double gap = 58.0 - (driven.pose().x + config.robotRadius);
    EXPECT_LT(std::abs(gap), 0.02);
    EXPECT_NEAR(driven.sense().ir[1], gap > 0.0 ? 1.0 - gap / config.irRange : 1.0, kRayTolerance);
    EXPECT_GT(driven.sense().ir[1], 0.99);
}

/// The SPEC's formula for a sensor at `sensor` facing `facing`.
double lightFormula(const sim::WorldConfig& c, sim::Vec2 sensor, double facing, sim::Vec2 light)
{
    const double dx = light.x - sensor.x;
    const double dy = light.y - sensor.y;
    const double d = std::hypot(dx, dy);
    const double cosTheta = (dx * std::cos(facing) + dy * std::sin(facing)) / d;
    return std::max(0.0, cosTheta) / (1.0 + (d / c.lightFalloff) * (d / c.lightFalloff));
}

TEST(WorldSenseLight, StraightAheadFollowsTheFormula)
{
    const sim::WorldConfig config = emptyArena();
    sim::World world(config, 1, scene({50.0, 50.0, 0.0}, {80.0, 50.0}, {50.0, 90.0}));
    const double d = 80.0 - (50.0 + config.robotRadius);
    EXPECT_NEAR(world.sense().light[0], 1.0 / (1.0 + (d / 100.0) * (d / 100.0)), 1e-12);
    // Light B is at 90 degrees from the heading (seen from the rim, slightly behind): cos <= 0.
    EXPECT_EQ(world.sense().light[1], 0.0);
}

TEST(WorldSenseLight, AngledLightFollowsTheFormula)
{
    const sim::WorldConfig config = emptyArena();
    const sim::Pose p{30.0, 40.0, 0.5};
    const sim::Vec2 sensor{p.x + config.robotRadius * std::cos(p.heading),
                           p.y + config.robotRadius * std::sin(p.heading)};
    const double theta = 40.0 * kPi / 180.0;
    const sim::Vec2 a{sensor.x + 25.0 * std::cos(p.heading + theta), sensor.y + 25.0 * std::sin(p.heading + theta)};
    const sim::Vec2 b{sensor.x + 60.0 * std::cos(p.heading - 1.2), sensor.y + 60.0 * std::sin(p.heading - 1.2)};
    sim::World world(config, 1, scene(p, a, b));
    EXPECT_NEAR(world.sense().light[0], std::cos(theta) / (1.0 + 0.25 * 0.25), 1e-9);
    EXPECT_NEAR(world.sense().light[1], std::cos(1.2) / (1.0 + 0.6 * 0.6), 1e-9);
}

TEST(WorldSenseLight, BehindTheRobotReadsZero)
{
    const sim::WorldConfig config = emptyArena();
    sim::World world(config, 1, scene({50.0, 50.0, 0.0}, {20.0, 50.0}, {30.0, 80.0}));
    EXPECT_EQ(world.sense().light[0], 0.0);
    EXPECT_EQ(world.sense().light[1], 0.0);
}

TEST(WorldSenseLight, OccludedByAnObstacleUnlessOcclusionIsOff)
{
    sim::WorldConfig config = emptyArena();
    const sim::Obstacle wall{{65.0, 50.0}, 1.0, 3.0, 0.0};
    const sim::Vec2 a{80.0, 50.0};
    const sim::Vec2 b{80.0, 70.0};  // the line to B passes above the box
    sim::World occluded(config, 1, scene({50.0, 50.0, 0.0}, a, b, {wall}));
    EXPECT_EQ(occluded.sense().light[0], 0.0);
    const sim::Vec2 sensor{50.0 + config.robotRadius, 50.0};
    EXPECT_NEAR(occluded.sense().light[1], lightFormula(config, sensor, 0.0, b), 1e-9);
    EXPECT_GT(occluded.sense().light[1], 0.0);

    config.lightOcclusion = false;
    sim::World seeThrough(config, 1, scene({50.0, 50.0, 0.0}, a, b, {wall}));
    EXPECT_NEAR(seeThrough.sense().light[0], lightFormula(config, sensor, 0.0, a), 1e-9);
    EXPECT_GT(seeThrough.sense().light[0], 0.5);
}

TEST(WorldSenseLight, SensorOffsetTurnsATheLeftAndBTheRight)
{
    sim::WorldConfig config = emptyArena();
    config.lightSensorOffsetDeg = 30.0;
    const double off = 30.0 * kPi / 180.0;
    const sim::Pose p{50.0, 50.0, 0.0};
    // Both lights straight ahead: each sensor sees it 30 degrees off its own axis (from its own rim point).
    const sim::Vec2 ahead{80.0, 50.0};
    sim::World world(config, 1, scene(p, ahead, {80.0, 50.1}));
    const sim::Vec2 sensorA{50.0 + config.robotRadius * std::cos(off), 50.0 + config.robotRadius * std::sin(off)};
    const sim::Vec2 sensorB{50.0 + config.robotRadius * std::cos(-off), 50.0 + config.robotRadius * std::sin(-off)};
    EXPECT_NEAR(world.sense().light[0], lightFormula(config, sensorA, off, ahead), 1e-9);
    EXPECT_NEAR(world.sense().light[1], lightFormula(config, sensorB, -off, {80.0, 50.1}), 1e-9);
    // A light on the left is brighter to A than the same light on the right.
    sim::World left(config, 1, scene(p, {70.0, 65.0}, {70.0, 35.0}));
    EXPECT_GT(left.sense().light[0], world.sense().light[0]);
    EXPECT_NEAR(left.sense().light[0], left.sense().light[1], 1e-9);  // mirror images
}

TEST(WorldSenseNoise, NoiseStaysInRangeAndIsSeeded)
{
    sim::WorldConfig config = emptyArena();
    config.sensorNoise = 0.2;
    sim::World world(config, 1, scene({50.0, 50.0, 0.0}, {80.0, 50.0}, {50.0, 90.0}));
    sim::World twin(config, 1, scene({50.0, 50.0, 0.0}, {80.0, 50.0}, {50.0, 90.0}));
    const double clean = 1.0 / (1.0 + std::pow((80.0 - 52.75) / 100.0, 2));
    double maxDiff = 0.0;
    for (int k = 0; k < 50; ++k) {
        world.step({0.0, 0.0});
        twin.step({0.0, 0.0});
        const sim::Readings r = world.sense();
        EXPECT_EQ(r.light[0], twin.sense().light[0]);
        EXPECT_LE(std::abs(r.light[0] - clean), 0.2 + 1e-12);
        maxDiff = std::max(maxDiff, std::abs(r.light[0] - clean));
        for (double v : r.ir) {
            EXPECT_GE(v, 0.0);
            EXPECT_LE(v, 0.2);
        }
        EXPECT_EQ(world.sense().light[0], r.light[0]);  // sense() is a cached, repeatable read
    }
    EXPECT_GT(maxDiff, 0.05);
}

}  // namespace
