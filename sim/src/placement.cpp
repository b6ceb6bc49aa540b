// sim/src/placement.cpp: rejection sampling of obstacles, lights and the robot's start (SPEC section 4).
#include "placement.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "common/error.h"
#include "geometry.h"

namespace sim::detail {

namespace {

std::string num(double value)
{
    std::ostringstream out;
    out << value;
    return out.str();
}

[[noreturn]] void fail(const std::string& what, const WorldConfig& config, const std::string& advice)
{
    throw common::Error("world placement: could not place " + what + " within world.placementAttempts = " +
                        std::to_string(config.placementAttempts) + " tries; " + advice);
}

const char* lightName(int index) { return index == 0 ? "light A" : "light B"; }

/// An obstacle with its rotation precomputed, for the many distance checks of rejection sampling
/// (placement is dominated by them: most light draws fall within 15 cm of some obstacle).
struct PreparedRect {
    double cx, cy, c, s, hw, hh;
};

std::vector<PreparedRect> prepare(const std::vector<Obstacle>& obstacles)
{
    std::vector<PreparedRect> out;
    out.reserve(obstacles.size());
    for (const Obstacle& o : obstacles) {
        out.push_back({o.centre.x, o.centre.y, std::cos(o.angle), std::sin(o.angle), o.halfWidth, o.halfHeight});
    }
    return out;
}

/// True if p is at least `clearance` from every rectangle (squared distances: no square roots).
bool clearOf(Vec2 p, const std::vector<PreparedRect>& rects, double clearance)
{
    const double c2 = clearance * clearance;
    for (const PreparedRect& r : rects) {
        const double dx = p.x - r.cx;
        const double dy = p.y - r.cy;
        const double ox = std::max(std::abs(r.c * dx + r.s * dy) - r.hw, 0.0);
        const double oy = std::max(std::abs(-r.s * dx + r.c * dy) - r.hh, 0.0);
        if (ox * ox + oy * oy < c2) return false;
    }
    return true;
}

bool farFrom(Vec2 p, Vec2 q, double d)
{
    const double dx = p.x - q.x;
    const double dy = p.y - q.y;
    return dx * dx + dy * dy >= d * d;
}

} // namespace

std::vector<Obstacle> placeObstacles(const WorldConfig& config, common::Rng& rng)
{
    std::vector<Obstacle> placed;
    placed.reserve(static_cast<std::size_t>(config.obstacleCount));
    for (int i = 0; i < config.obstacleCount; ++i) {
        bool ok = false;
        for (int attempt = 0; attempt < config.placementAttempts && !ok; ++attempt) {
            Obstacle o;
            o.halfWidth = 0.5 * rng.uniform(config.obstacleMinSide, config.obstacleMaxSide);
            o.halfHeight = 0.5 * rng.uniform(config.obstacleMinSide, config.obstacleMaxSide);
            o.angle = rng.uniform(0.0, std::numbers::pi);
            const Vec2 e = boundingHalfExtents(o);
            // The centre range keeps the whole rotated rectangle inside the arena; the draws are made
            // even when it is empty, so the stream does not depend on which attempts fit.
            const double ux = rng.uniform();
            const double uy = rng.uniform();
            if (2.0 * e.x > config.arenaWidth || 2.0 * e.y > config.arenaHeight) continue;
            o.centre = {e.x + ux * (config.arenaWidth - 2.0 * e.x), e.y + uy * (config.arenaHeight - 2.0 * e.y)};
            ok = true;
            for (const Obstacle& other : placed) {
                if (rectanglesOverlap(o, other)) {
                    ok = false;
                    break;
                }
            }
            if (ok) placed.push_back(o);
        }
        if (!ok) {
            fail("obstacle " + std::to_string(i + 1) + " of world.obstacleCount = " +
                     std::to_string(config.obstacleCount) + " inside the arena without overlapping the others",
                 config, "lower world.obstacleCount or world.obstacleMaxSide, or enlarge world.arenaWidth/arenaHeight");
        }
    }
    return placed;
}

std::array<Vec2, 2> placeLights(const WorldConfig& config, const std::vector<Obstacle>& obstacles,
                                const std::optional<Vec2>& robot, common::Rng& rng)
{
    // Light A is drawn first and B around it. The region 15 cm clear of every obstacle can be a few small
    // patches, so an A can leave no spot for B 30 cm away (and 15 cm from the robot): then every try of B fails
    // although the pair can be placed. Such a pair is redrawn, A too, up to kPairRounds rounds. The first
    // round's draws are exactly those of a single round, so every layout that placed before is unchanged;
    // only what used to be an error (seen once in 10 runs of E1, in a relocation) now places.
    constexpr int kPairRounds = 100;
    std::array<Vec2, 2> lights{};
    const double c = config.lightClearance;
    const std::vector<PreparedRect> rects = prepare(obstacles);
    for (int round = 0;; ++round) {
        bool placed = true;
        for (int i = 0; i < 2 && placed; ++i) {
            bool ok = false;
            for (int attempt = 0; attempt < config.placementAttempts && !ok; ++attempt) {
                const Vec2 p{rng.uniform(c, config.arenaWidth - c), rng.uniform(c, config.arenaHeight - c)};
                ok = 2.0 * c < config.arenaWidth && 2.0 * c < config.arenaHeight &&
                     (i == 0 || farFrom(p, lights[0], config.lightSeparation)) &&
                     (!robot || farFrom(p, *robot, config.robotLightDistance)) && clearOf(p, rects, c);
                if (ok) lights[static_cast<std::size_t>(i)] = p;
            }
            if (ok) continue;
            if (i == 1 && round + 1 < kPairRounds) {
                placed = false;  // B found no spot around this A: redraw the pair
                continue;
            }
            std::string what = std::string(lightName(i)) + " at least world.lightClearance = " + num(c) +
                               " cm from walls and obstacles";
            if (i == 1) what += ", world.lightSeparation = " + num(config.lightSeparation) + " cm from light A";
            if (robot) what += " and world.robotLightDistance = " + num(config.robotLightDistance) + " cm from the robot";
            if (i == 1) what += " (light A redrawn " + std::to_string(kPairRounds) + " times)";
            fail(what, config,
                 "lower world.lightClearance, world.lightSeparation, world.robotLightDistance or world.obstacleCount");
        }
        if (placed) return lights;
    }
}

Pose placeRobot(const WorldConfig& config, const std::vector<Obstacle>& obstacles,
                const std::array<Vec2, 2>& lights, common::Rng& rng)
{
    const double rim = config.robotRadius + config.robotClearance;  // centre's distance from walls and obstacles
    const std::vector<PreparedRect> rects = prepare(obstacles);
    for (int attempt = 0; attempt < config.placementAttempts; ++attempt) {
        const Vec2 p{rng.uniform(rim, config.arenaWidth - rim), rng.uniform(rim, config.arenaHeight - rim)};
        const bool ok = 2.0 * rim < config.arenaWidth && 2.0 * rim < config.arenaHeight &&
                        farFrom(p, lights[0], config.robotLightDistance) &&
                        farFrom(p, lights[1], config.robotLightDistance) && clearOf(p, rects, rim);
        if (ok) return {p.x, p.y, wrapAngle(rng.uniform(0.0, 2.0 * std::numbers::pi))};
    }
    fail("the robot with world.robotClearance = " + num(config.robotClearance) +
             " cm from walls and obstacles and world.robotLightDistance = " + num(config.robotLightDistance) +
             " cm from both lights",
         config, "lower world.robotClearance, world.robotLightDistance or world.obstacleCount");
}

} // namespace sim::detail
