// tests/sim/world_test_util.h: scene builders and independent geometry checks shared by the sim tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "sim/world.h"

namespace simtest {

/// The default config without obstacles, for hand-made scenes.
inline sim::WorldConfig emptyArena()
{
    sim::WorldConfig config;
    config.obstacleCount = 0;
    return config;
}

/// A scene with the given robot pose, lights and obstacles (no random draws for them).
inline sim::TrialSetup scene(sim::Pose robot, sim::Vec2 lightA = {80.0, 80.0}, sim::Vec2 lightB = {80.0, 20.0},
                             std::vector<sim::Obstacle> obstacles = {}, sim::LightMode mode = sim::LightMode::Static,
                             sim::LightId target = sim::LightId::A)
{
    sim::TrialSetup setup;
    setup.target = target;
    setup.lightMode = mode;
    setup.robotStart = robot;
    setup.lights = std::array<sim::Vec2, 2>{lightA, lightB};
    setup.obstacles = std::move(obstacles);
    return setup;
}

/// Distance from a point to a filled rotated rectangle (written independently of the library's helper).
inline double distanceToRect(sim::Vec2 p, const sim::Obstacle& o)
{
    // Work in the rectangle's frame: rotate p - centre by -angle.
    const double dx = p.x - o.centre.x;
    const double dy = p.y - o.centre.y;
    const double lx = dx * std::cos(-o.angle) - dy * std::sin(-o.angle);
    const double ly = dx * std::sin(-o.angle) + dy * std::cos(-o.angle);
    const double qx = std::abs(lx) - o.halfWidth;
    const double qy = std::abs(ly) - o.halfHeight;
    if (qx <= 0.0 && qy <= 0.0) return 0.0;
    return std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
}

/// How deep the robot's disc reaches into any obstacle or past any wall, cm (negative: clear of all).
inline double penetration(const sim::World& world)
{
    const sim::Pose p = world.pose();
    const sim::WorldConfig& c = world.config();
    const double r = c.robotRadius;
    double depth = std::max({r - p.x, r - p.y, p.x - (c.arenaWidth - r), p.y - (c.arenaHeight - r)});
    for (const sim::Obstacle& o : world.obstacles()) {
        const double d = distanceToRect({p.x, p.y}, o);
        // A centre inside a rectangle is the worst case; count it as a full radius in.
        depth = std::max(depth, d == 0.0 ? r : r - d);
    }
    return depth;
}

/// FNV-1a over raw bytes, accumulated into `hash`.
inline void fnv1a(std::uint64_t& hash, const void* data, std::size_t size)
{
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
        hash ^= bytes[i];
        hash *= 0x100000001b3ULL;
    }
}

/// Hashes the three doubles of a pose.
inline void hashPose(std::uint64_t& hash, const sim::Pose& p)
{
    fnv1a(hash, &p.x, sizeof p.x);
    fnv1a(hash, &p.y, sizeof p.y);
    fnv1a(hash, &p.heading, sizeof p.heading);
}

}  // namespace simtest
