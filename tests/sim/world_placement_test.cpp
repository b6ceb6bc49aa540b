// tests/sim/world_placement_test.cpp: the placement rules of SPEC section 4 over many seeds, and failures.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "common/error.h"
#include "sim/world.h"
#include "world_test_util.h"

namespace {

/// The corners of a rotated rectangle.
std::array<sim::Vec2, 4> corners(const sim::Obstacle& o)
{
    std::array<sim::Vec2, 4> out{};
    const double c = std::cos(o.angle);
    const double s = std::sin(o.angle);
    const double sx[4] = {1, -1, -1, 1};
    const double sy[4] = {1, 1, -1, -1};
    for (int i = 0; i < 4; ++i) {
        const double lx = sx[i] * o.halfWidth;
        const double ly = sy[i] * o.halfHeight;
        out[static_cast<std::size_t>(i)] = {o.centre.x + c * lx - s * ly, o.centre.y + s * lx + c * ly};
    }
    return out;
}

/// Two convex rectangles intersect iff a corner of one lies in the other or their edges cross; for
/// rectangles that is iff some corner is inside or some edge pair intersects. Written independently of
/// the library's separating-axis test.
bool segmentsCross(sim::Vec2 a, sim::Vec2 b, sim::Vec2 c, sim::Vec2 d)
{
    const auto cross = [](sim::Vec2 o, sim::Vec2 p, sim::Vec2 q) {
        return (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x);
    };
    const double d1 = cross(c, d, a);
    const double d2 = cross(c, d, b);
    const double d3 = cross(a, b, c);
    const double d4 = cross(a, b, d);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

bool intersect(const sim::Obstacle& a, const sim::Obstacle& b)
{
    const auto ca = corners(a);
    const auto cb = corners(b);
    for (const auto& p : ca)
        if (simtest::distanceToRect(p, b) == 0.0) return true;
    for (const auto& p : cb)
        if (simtest::distanceToRect(p, a) == 0.0) return true;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            if (segmentsCross(ca[i], ca[(i + 1) % 4], cb[j], cb[(j + 1) % 4])) return true;
    return false;
}

TEST(WorldPlacement, ConstraintsHoldForAThousandSeeds)
{
    const sim::WorldConfig c;
    for (std::uint64_t seed = 0; seed < 1000; ++seed) {
        sim::World world(c, seed, {});
        const auto& obstacles = world.obstacles();
        ASSERT_EQ(obstacles.size(), 10u);
        for (std::size_t i = 0; i < obstacles.size(); ++i) {
            const sim::Obstacle& o = obstacles[i];
            ASSERT_GE(2.0 * o.halfWidth, c.obstacleMinSide);
            ASSERT_LE(2.0 * o.halfWidth, c.obstacleMaxSide);
            ASSERT_GE(2.0 * o.halfHeight, c.obstacleMinSide);
            ASSERT_LE(2.0 * o.halfHeight, c.obstacleMaxSide);
            ASSERT_GE(o.angle, 0.0);
            ASSERT_LT(o.angle, std::numbers::pi);
            for (const sim::Vec2 p : corners(o)) {
                ASSERT_GE(p.x, -1e-9) << "seed " << seed;
                ASSERT_LE(p.x, c.arenaWidth + 1e-9) << "seed " << seed;
                ASSERT_GE(p.y, -1e-9) << "seed " << seed;
                ASSERT_LE(p.y, c.arenaHeight + 1e-9) << "seed " << seed;
            }
            for (std::size_t j = 0; j < i; ++j) ASSERT_FALSE(intersect(o, obstacles[j])) << "seed " << seed;
        }
        const sim::Vec2 lights[2] = {world.light(sim::LightId::A), world.light(sim::LightId::B)};
        for (const sim::Vec2 l : lights) {
            ASSERT_GE(l.x, c.lightClearance);
            ASSERT_LE(l.x, c.arenaWidth - c.lightClearance);
            ASSERT_GE(l.y, c.lightClearance);
            ASSERT_LE(l.y, c.arenaHeight - c.lightClearance);
            for (const auto& o : obstacles)
                ASSERT_GE(simtest::distanceToRect(l, o), c.lightClearance) << "seed " << seed;
        }
        ASSERT_GE(std::hypot(lights[0].x - lights[1].x, lights[0].y - lights[1].y), c.lightSeparation);
        const sim::Pose p = world.pose();
        const double rim = c.robotRadius + c.robotClearance;
        ASSERT_GE(p.x, rim);
        ASSERT_LE(p.x, c.arenaWidth - rim);
        ASSERT_GE(p.y, rim);
        ASSERT_LE(p.y, c.arenaHeight - rim);
        for (const auto& o : obstacles) ASSERT_GE(simtest::distanceToRect({p.x, p.y}, o), rim) << "seed " << seed;
        ASSERT_GE(world.distanceToLight(sim::LightId::A), c.robotLightDistance);
        ASSERT_GE(world.distanceToLight(sim::LightId::B), c.robotLightDistance);
        ASSERT_GT(p.heading, -std::numbers::pi);
        ASSERT_LE(p.heading, std::numbers::pi);
        // Nothing touches at the start, so the first sense has no wall or obstacle in contact range.
        ASSERT_LT(simtest::penetration(world), -c.robotClearance + 1e-9);
    }
}

TEST(WorldPlacement, SeedsGiveDifferentLayoutsAndTheSameSeedTheSame)
{
    const sim::WorldConfig c;
    sim::World a(c, 11, {});
    sim::World b(c, 11, {});
    sim::World other(c, 12, {});
    EXPECT_EQ(a.obstacles()[3].centre.x, b.obstacles()[3].centre.x);
    EXPECT_EQ(a.light(sim::LightId::B).y, b.light(sim::LightId::B).y);
    EXPECT_NE(a.obstacles()[3].centre.x, other.obstacles()[3].centre.x);
}

TEST(WorldPlacement, ObstacleFreeWorld)
{
    sim::WorldConfig c;
    c.obstacleCount = 0;
    sim::World world(c, 5, {});
    EXPECT_TRUE(world.obstacles().empty());
    EXPECT_GE(world.distanceToLight(sim::LightId::A), c.robotLightDistance);
}

TEST(WorldPlacement, GivenPartsAreKeptAndTheRestDrawnAroundThem)
{
    const sim::WorldConfig c;
    sim::TrialSetup setup;
    setup.lights = std::array<sim::Vec2, 2>{sim::Vec2{20.0, 20.0}, sim::Vec2{80.0, 80.0}};
    sim::World world(c, 8, setup);
    EXPECT_EQ(world.light(sim::LightId::A).x, 20.0);
    EXPECT_EQ(world.obstacles().size(), 10u);
    EXPECT_GE(world.distanceToLight(sim::LightId::A), c.robotLightDistance);
    EXPECT_GE(world.distanceToLight(sim::LightId::B), c.robotLightDistance);
}

std::string placementError(const sim::WorldConfig& c)
{
    try {
        sim::World world(c, 1, {});
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(WorldPlacement, TooManyObstaclesFailsClearly)
{
    sim::WorldConfig c;
    c.obstacleCount = 500;
    c.placementAttempts = 2000;  // keeps the test quick; the message reports the bound it used
    const std::string message = placementError(c);
    EXPECT_NE(message.find("obstacle"), std::string::npos) << message;
    // The count is named as a user sets it: a stage's task.obstacles (world files no longer hold it).
    EXPECT_NE(message.find("could not place 500 obstacles (task.obstacles)"), std::string::npos) << message;
    EXPECT_NE(message.find("world.placementAttempts = 2000"), std::string::npos) << message;
}

TEST(WorldPlacement, UnsatisfiableLightSeparationFailsClearly)
{
    sim::WorldConfig c;
    c.lightSeparation = 200.0;
    const std::string message = placementError(c);
    EXPECT_NE(message.find("light B"), std::string::npos) << message;
    EXPECT_NE(message.find("world.lightSeparation = 200"), std::string::npos) << message;
}

// A separation no two points of the lights' region allow (70 x 70 cm: at most 99 cm) fails without a draw, even
// at the most attempts: before, placementAttempts = 10^6 drew 4·10^9 points over 24.6 s before the same error.
TEST(WorldPlacement, AnImpossibleLightSeparationFailsAtOnceAtTheMostAttempts)
{
    sim::WorldConfig c;
    c.lightSeparation = 200.0;
    c.placementAttempts = sim::kMaxPlacementAttempts;
    const auto start = std::chrono::steady_clock::now();
    const std::string message = placementError(c);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(message.find("world.lightSeparation = 200"), std::string::npos) << message;
    EXPECT_LT(seconds, 0.5) << message;
}

// Possible but never drawn: 98.5 cm against the 70 x 70 cm region's 98.99 cm diagonal. Every attempt is spent
// (4000 × placementAttempts draws), and at the most attempts that still ends within seconds (10^6 took 24.6 s).
TEST(WorldPlacement, ANearlyImpossibleLightSeparationFailsWithinSecondsAtTheMostAttempts)
{
    sim::WorldConfig c;
    c.lightSeparation = 98.5;
    c.placementAttempts = sim::kMaxPlacementAttempts;
    const auto start = std::chrono::steady_clock::now();
    const std::string message = placementError(c);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("lightSeparation 98.5 cm, %d attempts: refused after %.2f s\n", c.placementAttempts, seconds);
    EXPECT_NE(message.find("world.lightSeparation = 98.5"), std::string::npos) << message;
    EXPECT_LT(seconds, 10.0) << "a loaded machine; about 1 s on an idle one";
}

TEST(WorldPlacement, ALightAThatLeavesNoRoomForBIsRedrawn)
{
    // With 60 cm between the lights, an A in the middle of the 70 x 70 cm region 15 cm from the walls leaves no
    // spot for B; a single round of draws failed for many seeds (an error that also hit E1, in a relocation).
    sim::WorldConfig c;
    c.obstacleCount = 0;
    c.lightSeparation = 60.0;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
        sim::World world(c, seed, {});
        const sim::Vec2 a = world.light(sim::LightId::A);
        const sim::Vec2 b = world.light(sim::LightId::B);
        EXPECT_GE(std::hypot(a.x - b.x, a.y - b.y), 60.0) << "seed " << seed;
    }
}

TEST(WorldPlacement, UnsatisfiableRobotDistanceFailsClearly)
{
    sim::WorldConfig c;
    c.robotLightDistance = 150.0;
    const std::string message = placementError(c);
    EXPECT_NE(message.find("the robot"), std::string::npos) << message;
    EXPECT_NE(message.find("world.robotLightDistance = 150"), std::string::npos) << message;
}

TEST(WorldPlacement, InvalidConfigIsRejectedBeforePlacement)
{
    sim::WorldConfig c;
    c.irRange = -1.0;
    EXPECT_EQ(placementError(c), "world.irRange: expected a number in [0.1, 10000] cm, got -1");
}

}  // namespace
