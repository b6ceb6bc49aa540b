// sim/world.h: one trial's world: arena, obstacles, lights and the robot, stepped by Box2D.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "sim/types.h"
#include "sim/world_config.h"

namespace sim {

/// The set-up of one trial besides the seed.
struct TrialSetup {
    LightId target = LightId::A;  ///< the light the robot should reach or touch
    LightMode lightMode = LightMode::Static;
    /// Hand-made scenes (tests, replays of drawn layouts): each given part replaces its random draw and is
    /// taken as given, not checked against the placement rule. Parts left empty are drawn as usual, in the
    /// usual order, so they still satisfy their constraints against the given parts.
    std::optional<std::vector<Obstacle>> obstacles;  ///< replaces the obstacleCount random rectangles
    std::optional<std::array<Vec2, 2>> lights;       ///< positions of lights A and B, cm
    std::optional<Pose> robotStart;                  ///< the robot's start pose
};

/// A fresh world per trial, built from (config, seed, setup): the same inputs give a bit-identical
/// trajectory for the same wheel commands. Owns its Box2D world privately. Not copyable; movable.
/// Randomness: three streams derived from `seed` with common::deriveSeed: placement (obstacles, then
/// lights A and B, then the robot's position and heading), light relocation, and noise; so turning noise
/// on does not move obstacles or lights. The pose is kept in double: free motion is exact, and Box2D's
/// float position is taken over only on substeps where a contact acted.
class World {
public:
    /// Builds the arena, places obstacles, lights and robot by rejection sampling from `seed`.
    /// A layout with no room for the lights or the robot is redrawn whole from a derived seed; throws
    /// common::Error if the config is invalid or no layout places (a world without room, not bad luck).
    World(const WorldConfig& config, std::uint64_t seed, const TrialSetup& setup);
    ~World();
    World(World&&) noexcept;
    World& operator=(World&&) noexcept;
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    /// Reads every sensor for the current state (including contact/feedback flagged by the last step).
    /// The readings (noise included) are computed at the end of construction and of every step() and
    /// cached, so sense() is const and repeatable.
    Readings sense() const;

    /// One control step: sets the robot's velocity from `command`, steps the physics, detects touches,
    /// counts collisions and, in LEARN, relocates the lights after a touch. Commands are clamped to
    /// [-1, 1]; NaN is a programmer error. A relocation never fails (detail::relocateLights).
    StepEvents step(WheelCommand command);

    Pose pose() const;                         ///< robot pose after the last step
    double distanceToTarget() const;           ///< cm, robot centre to the target light
    double distanceToLight(LightId id) const;  ///< cm, robot centre to a light
    Vec2 light(LightId id) const;              ///< light position, cm
    const std::vector<Obstacle>& obstacles() const;
    const TrialSetup& setup() const;
    const WorldConfig& config() const;
    int stepCount() const;     ///< control steps taken
    int rightTouches() const;  ///< LEARN: touches of the target
    int wrongTouches() const;  ///< LEARN: touches of the other light
    int collisions() const;    ///< contacts begun with obstacles or walls
    int lightMoves() const;    ///< LEARN: relocations so far
    /// Placements that needed more than one try: layouts redrawn from a derived seed at construction, plus
    /// relocation retries with a relaxed robot distance (see sim/placement_stress.h). 0 in the usual case.
    int placementRetries() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// Draws the layout World(config, seed, {}) would place (obstacles, lights, robot start) without building the
/// Box2D world, so a job can refuse a world without room before it writes anything. Throws what the
/// constructor would: common::Error if the config is invalid or no layout places.
void checkPlacement(const WorldConfig& config, std::uint64_t seed);

}  // namespace sim
