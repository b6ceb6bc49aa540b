// tests/sim/placement_stress_test.cpp: placement never ends a job: layouts without room are redrawn,
// relocations without room are retried, counted by sim::placementStress at the positions robots reach.
#include "sim/placement_stress.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/world.h"

namespace {

/// No obstacles, lights 60 cm apart in the 70 x 70 cm region 15 cm from the walls, and relocated at least
/// 49.4 cm from the robot: around the arena's centre only slivers in the corners qualify, so a relocation
/// there fails its first draw, as the rare real failures did.
sim::WorldConfig cramped()
{
    sim::WorldConfig c;
    c.obstacleCount = 0;
    c.lightSeparation = 60.0;
    c.relocationDistance = 49.4;
    return c;
}

TEST(PlacementStress, TheSpecV2WorldPlacesEveryLayoutAndRelocationAtTheFirstDraw)
{
    const sim::PlacementStress s = sim::placementStress(sim::WorldConfig{}, 2000, 1);
    EXPECT_EQ(s.layouts, 2000);
    EXPECT_EQ(s.relocations, 2000 * (5 + 10 + 2 + 8));  // corners and centre, obstacles, both lights, the chain
    EXPECT_EQ(s.failures, 0);
    EXPECT_EQ(s.firstDrawFailures(), 0);
}

TEST(PlacementStress, RelocationsWithoutRoomAreRetriedNotFatal)
{
    const sim::PlacementStress s = sim::placementStress(cramped(), 200, 1);
    EXPECT_EQ(s.failures, 0);
    EXPECT_GT(s.relocationRetries, 0);
    EXPECT_EQ(s.relocationFallbacks, 0);
}

TEST(PlacementStress, ARelocationAtTheCentreOfACrampedWorldMovesTheLightsAndCountsTheRetry)
{
    // The robot stands within touch reach of light A in the arena's centre: the touch relocates both lights,
    // which used to throw "could not place light B" here and now places them with a relaxed distance.
    sim::TrialSetup setup;
    setup.lightMode = sim::LightMode::RelocateOnTouch;
    setup.obstacles = std::vector<sim::Obstacle>{};
    setup.lights = std::array<sim::Vec2, 2>{sim::Vec2{50.0, 53.0}, sim::Vec2{15.0, 15.0}};
    setup.robotStart = sim::Pose{50.0, 50.0, 0.0};
    int retried = 0;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
        sim::World world(cramped(), seed, setup);
        const sim::StepEvents events = world.step({0.0, 0.0});
        ASSERT_TRUE(events.touched);
        EXPECT_EQ(world.lightMoves(), 1);
        const double reach = cramped().robotRadius + cramped().touchMargin;
        EXPECT_GT(world.distanceToLight(sim::LightId::A), reach);
        EXPECT_GT(world.distanceToLight(sim::LightId::B), reach);
        const sim::Vec2 a = world.light(sim::LightId::A);
        const sim::Vec2 b = world.light(sim::LightId::B);
        EXPECT_GE(std::hypot(a.x - b.x, a.y - b.y), 60.0);
        retried += world.placementRetries() > 0 ? 1 : 0;
    }
    EXPECT_GT(retried, 0);
}

TEST(PlacementStress, IsDeterministic)
{
    const sim::PlacementStress a = sim::placementStress(cramped(), 50, 7);
    const sim::PlacementStress b = sim::placementStress(cramped(), 50, 7);
    EXPECT_EQ(a.relocationRetries, b.relocationRetries);
    EXPECT_EQ(a.layoutRetries, b.layoutRetries);
}

}  // namespace
