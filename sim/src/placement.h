// sim/src/placement.h: rejection sampling of obstacles, lights and the robot's start, and light relocation
// (SPEC section 4), with redraws instead of errors for the rare layouts that leave no room.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/rng.h"
#include "sim/types.h"
#include "sim/world_config.h"

namespace sim::detail {

/// Seed-stream tags for common::deriveSeed({seed, tag}): placement, light relocation and noise draw from
/// independent streams, so switching noise on does not move the lights, and relocations do not depend on noise.
inline constexpr std::uint64_t kPlacementStream = 1;
inline constexpr std::uint64_t kRelocationStream = 2;
inline constexpr std::uint64_t kNoiseStream = 3;

/// Rounds of a light pair (A redrawn when B finds no spot) before a pair placement gives up.
inline constexpr int kPairRounds = 100;
/// Whole layouts drawn (round 0 from the placement stream, round k from deriveSeed({seed, 1, k})) before a
/// world is declared unplaceable: only a config without room fails them all.
inline constexpr int kLayoutRounds = 20;
/// Relocation retries with the robot distance halved (the last at the touch reach) before the first pair is kept.
inline constexpr int kRelocationLevels = 4;

/// Draws config.obstacleCount rectangles, each fully inside the arena and not overlapping the earlier ones.
/// Per attempt the draws are: width, height, angle, centre x, centre y. Empty if one found no place within
/// config.placementAttempts tries.
std::optional<std::vector<Obstacle>> tryPlaceObstacles(const WorldConfig& config, common::Rng& rng);

/// Draws light A, then light B (per attempt: x, y), each at least lightClearance from walls and obstacles,
/// B at least lightSeparation from A, and both at least `robotDistance` from `robot` if given (relocation);
/// the pair is redrawn up to kPairRounds times when B finds no spot. Empty if no pair was found.
std::optional<std::array<Vec2, 2>> tryPlaceLights(const WorldConfig& config, const std::vector<Obstacle>& obstacles,
                                                  const std::optional<Vec2>& robot, double robotDistance,
                                                  common::Rng& rng);

/// Draws the robot's start (per attempt: x, y; then one heading draw): rim at least robotClearance from
/// walls and obstacles, centre at least robotLightDistance from both lights. Empty on failure.
std::optional<Pose> tryPlaceRobot(const WorldConfig& config, const std::vector<Obstacle>& obstacles,
                                  const std::array<Vec2, 2>& lights, common::Rng& rng);

/// A trial's starting layout.
struct Layout {
    std::vector<Obstacle> obstacles;
    std::array<Vec2, 2> lights{};
    Pose robot;
    int redraws = 0;  ///< layouts drawn before this one (0: the placement stream's first draw, as always)
};

/// Obstacles, lights (A, B) and the robot, drawn in that order from the placement stream of `seed`; the given
/// parts replace their draws. A layout with no room for a later part is redrawn whole from a derived seed.
/// Throws common::Error naming the part and the fields to change if kLayoutRounds layouts all fail.
Layout placeLayout(const WorldConfig& config, std::uint64_t seed, const std::optional<std::vector<Obstacle>>& obstacles,
                   const std::optional<std::array<Vec2, 2>>& lights, const std::optional<Pose>& robot);

/// A relocation's outcome.
struct Relocation {
    std::array<Vec2, 2> lights{};
    int retries = 0;  ///< 0: placed at the first try; 1..kRelocationLevels: a relaxed retry; more: `fallback` kept
};

/// New positions for both lights after a touch, at least relocationDistance from `robot`. Never fails: when no
/// pair fits around the robot it retries with that distance halved, down to the touch reach, and at last keeps
/// `fallback` (the trial's first pair, valid against walls, obstacles and each other).
Relocation relocateLights(const WorldConfig& config, const std::vector<Obstacle>& obstacles, Vec2 robot,
                          const std::array<Vec2, 2>& fallback, common::Rng& rng);

}  // namespace sim::detail
