// sim/src/placement.h: rejection sampling of obstacles, lights and the robot's start (SPEC section 4).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "common/rng.h"
#include "sim/types.h"
#include "sim/world_config.h"

namespace sim::detail {

/// Draws config.obstacleCount rectangles, each fully inside the arena and not overlapping the earlier ones.
/// Per attempt the draws are: width, height, angle, centre x, centre y. Throws common::Error naming the
/// obstacle that could not be placed within config.placementAttempts tries and the values to change.
std::vector<Obstacle> placeObstacles(const WorldConfig& config, common::Rng& rng);

/// Draws light A, then light B (per attempt: x, y), each at least lightClearance from walls and obstacles,
/// B at least lightSeparation from A, and both at least robotLightDistance from `robot` if given
/// (relocation). Throws common::Error if a light cannot be placed within placementAttempts tries.
std::array<Vec2, 2> placeLights(const WorldConfig& config, const std::vector<Obstacle>& obstacles,
                                const std::optional<Vec2>& robot, common::Rng& rng);

/// Draws the robot's start (per attempt: x, y; then one heading draw): rim at least robotClearance from
/// walls and obstacles, centre at least robotLightDistance from both lights. Throws common::Error on failure.
Pose placeRobot(const WorldConfig& config, const std::vector<Obstacle>& obstacles,
                const std::array<Vec2, 2>& lights, common::Rng& rng);

} // namespace sim::detail
