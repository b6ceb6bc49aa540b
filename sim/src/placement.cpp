// sim/src/placement.cpp: rejection sampling of obstacles, lights and the robot's start (SPEC section 4).
#include "placement.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "common/error.h"
#include "common/number_text.h"
#include "common/rng.h"
#include "geometry.h"

namespace sim::detail {

namespace {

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

}  // namespace

std::optional<std::vector<Obstacle>> tryPlaceObstacles(const WorldConfig& config, common::Rng& rng)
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
        if (!ok) return std::nullopt;
    }
    return placed;
}

std::optional<std::array<Vec2, 2>> tryPlaceLights(const WorldConfig& config, const std::vector<Obstacle>& obstacles,
                                                  const std::optional<Vec2>& robot, double robotDistance,
                                                  common::Rng& rng)
{
    // Light A is drawn first and B around it. The region 15 cm clear of every obstacle can be a few small
    // patches, so an A can leave no spot for B 30 cm away (and 15 cm from the robot): then every try of B fails
    // although the pair can be placed. Such a pair is redrawn, A too, up to kPairRounds rounds. The first
    // round's draws are exactly those of a single round, so every layout that placed before is unchanged.
    std::array<Vec2, 2> lights{};
    const double c = config.lightClearance;
    if (!(2.0 * c < config.arenaWidth && 2.0 * c < config.arenaHeight)) return std::nullopt;  // no light fits
    // No two points of the lights' region are that far apart: failed at once, not after 4000 × placementAttempts
    // draws (a layout that can place draws exactly as before).
    if (config.lightSeparation > std::hypot(config.arenaWidth - 2.0 * c, config.arenaHeight - 2.0 * c))
        return std::nullopt;
    const std::vector<PreparedRect> rects = prepare(obstacles);
    for (int round = 0; round < kPairRounds; ++round) {
        bool placed = true;
        for (int i = 0; i < 2 && placed; ++i) {
            bool ok = false;
            for (int attempt = 0; attempt < config.placementAttempts && !ok; ++attempt) {
                const Vec2 p{rng.uniform(c, config.arenaWidth - c), rng.uniform(c, config.arenaHeight - c)};
                ok = (i == 0 || farFrom(p, lights[0], config.lightSeparation)) &&
                    (!robot || farFrom(p, *robot, robotDistance)) && clearOf(p, rects, c);
                if (ok) lights[static_cast<std::size_t>(i)] = p;
            }
            if (ok) continue;
            if (i == 0) return std::nullopt;  // no spot for A at all: another round would see the same region
            placed = false;                   // B found no spot around this A: redraw the pair
        }
        if (placed) return lights;
    }
    return std::nullopt;
}

std::optional<Pose> tryPlaceRobot(const WorldConfig& config, const std::vector<Obstacle>& obstacles,
                                  const std::array<Vec2, 2>& lights, common::Rng& rng)
{
    const double rim = config.robotRadius + config.robotClearance;  // centre's distance from walls and obstacles
    const std::vector<PreparedRect> rects = prepare(obstacles);
    for (int attempt = 0; attempt < config.placementAttempts; ++attempt) {
        const Vec2 p{rng.uniform(rim, config.arenaWidth - rim), rng.uniform(rim, config.arenaHeight - rim)};
        const bool ok = 2.0 * rim < config.arenaWidth && 2.0 * rim < config.arenaHeight &&
            farFrom(p, lights[0], config.robotLightDistance) && farFrom(p, lights[1], config.robotLightDistance) &&
            clearOf(p, rects, rim);
        if (ok) return Pose{p.x, p.y, wrapAngle(rng.uniform(0.0, 2.0 * std::numbers::pi))};
    }
    return std::nullopt;
}

Layout placeLayout(const WorldConfig& config, std::uint64_t seed, const std::optional<std::vector<Obstacle>>& obstacles,
                   const std::optional<std::array<Vec2, 2>>& lights, const std::optional<Pose>& robot)
{
    // Round 0 draws from the placement stream exactly as a single draw always did, so every layout that placed
    // at the first try is unchanged; a layout with no room (an unlucky obstacle set) is redrawn whole from a
    // seed derived from (seed, stream, round) instead of ending the job.
    std::string failed;
    for (int round = 0; round < kLayoutRounds; ++round) {
        common::Rng rng(round == 0 ? common::deriveSeed({seed, kPlacementStream})
                                   : common::deriveSeed({seed, kPlacementStream, static_cast<std::uint64_t>(round)}));
        Layout layout;
        layout.redraws = round;
        if (obstacles) {
            layout.obstacles = *obstacles;
        } else if (auto drawn = tryPlaceObstacles(config, rng)) {
            layout.obstacles = std::move(*drawn);
        } else {
            // Obstacles come first and depend on nothing else: a failure is the config's, not the draw's luck.
            // The count is the task's: a stage's task.obstacles (replay's --obstacles).
            throw common::Error("world placement: could not place " + std::to_string(config.obstacleCount) +
                                " obstacles (task.obstacles) of sides up to world.obstacleMaxSide = " +
                                common::significantNumber(config.obstacleMaxSide, 6) +
                                " cm inside the arena without overlapping each other "
                                "within world.placementAttempts = " +
                                std::to_string(config.placementAttempts) +
                                " tries per obstacle; lower task.obstacles or world.obstacleMaxSide, or enlarge "
                                "world.arenaWidth/arenaHeight");
        }
        if (lights) {
            layout.lights = *lights;
        } else if (auto drawn = tryPlaceLights(config, layout.obstacles, std::nullopt, 0.0, rng)) {
            layout.lights = *drawn;
        } else {
            failed = "the lights: light A, then light B, both world.lightClearance = " +
                common::significantNumber(config.lightClearance, 6) +
                " cm from walls and obstacles, B world.lightSeparation = " +
                common::significantNumber(config.lightSeparation, 6) + " cm from A (A redrawn " +
                std::to_string(kPairRounds) +
                " times); lower world.lightClearance, world.lightSeparation or task.obstacles";
            continue;
        }
        if (robot) {
            layout.robot = *robot;
        } else if (auto drawn = tryPlaceRobot(config, layout.obstacles, layout.lights, rng)) {
            layout.robot = *drawn;
        } else {
            failed = "the robot: its centre world.robotRadius = " + common::significantNumber(config.robotRadius, 6) +
                " cm + world.robotClearance = " + common::significantNumber(config.robotClearance, 6) +
                " cm from walls and obstacles and world.robotLightDistance = " +
                common::significantNumber(config.robotLightDistance, 6) +
                " cm from both lights; lower world.robotRadius, world.robotClearance, "
                "world.robotLightDistance or task.obstacles";
            continue;
        }
        return layout;
    }
    throw common::Error("world placement: could not place " + failed + " (" + std::to_string(kLayoutRounds) +
                        " layouts drawn, world.placementAttempts = " + std::to_string(config.placementAttempts) +
                        " tries per object)");
}

Relocation relocateLights(const WorldConfig& config, const std::vector<Obstacle>& obstacles, Vec2 robot,
                          const std::array<Vec2, 2>& fallback, common::Rng& rng)
{
    Relocation out;
    if (auto lights = tryPlaceLights(config, obstacles, robot, config.relocationDistance, rng)) {
        out.lights = *lights;  // the usual case: the draws of a single try, exactly as always
        return out;
    }
    // The robot's disc of world.relocationDistance can cover the only places a pair fits. Retry from the
    // same stream (fresh draws) with that distance halved, down to the touch reach (so the new lights are
    // not touched at once); the obstacles allow a pair, since this layout placed one.
    const double reach = config.robotRadius + config.touchMargin;
    double distance = config.relocationDistance;
    for (int level = 1; level <= kRelocationLevels; ++level) {
        distance = level == kRelocationLevels ? reach * (1.0 + 1e-9) : std::max(0.5 * distance, reach * (1.0 + 1e-9));
        out.retries = level;
        if (auto lights = tryPlaceLights(config, obstacles, robot, distance, rng)) {
            out.lights = *lights;
            return out;
        }
    }
    // Last resort, so that a relocation can never end a job: the trial's first pair, which is valid against
    // walls, obstacles and each other. Counted apart (retries = kRelocationLevels + 1); none was seen in the
    // stress counts of docs/WORLDS.md.
    out.lights = fallback;
    out.retries = kRelocationLevels + 1;
    return out;
}

}  // namespace sim::detail
