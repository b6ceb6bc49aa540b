// sim/world_config.h: every number of the world, with the SPEC's defaults (SPEC sections 4 and 9).
#pragma once

#include <cstdint>
#include <string>

namespace sim {

/// How contact with an obstacle or wall is resolved (SPEC section 4, "Collision").
enum class CollisionMode {
    Stop,   ///< the robot does not slide along what it hit; it can always turn on the spot and leave
    Slide,  ///< frictionless contact: the robot slides along the surface
};

/// How the lights behave in a trial.
enum class LightMode {
    Static,           ///< PHOTO: lights stay put; contact is 1 while within touch distance; no feedback
    RelocateOnTouch,  ///< LEARN: a touch is counted, flagged for one step, and both lights move
};

/// The physical ranges WorldConfig::validate() accepts (docs/WORLDS.md, "Ranges", lists them). A length in Box2D
/// units is a cm here; Box2D stores positions as floats and resolves contacts to b2_linearSlop (0.005 cm), so an
/// arena side of 10^4 cm still has positions to 0.001 cm (1e39 asserted inside Box2D). Everything else is bounded so
/// a typo fails with a message instead of hanging a job (iterations and substeps run every control step).
inline constexpr double kMinLength = 0.1;           ///< cm: 20 linear slops, the smallest shape Box2D resolves well
inline constexpr double kMaxLength = 10000.0;       ///< cm: the largest arena side, and so any distance in it
inline constexpr double kMaxSpeed = 10000.0;        ///< cm/s at a command of 1
inline constexpr double kMinControlPeriod = 0.001;  ///< s
inline constexpr double kMaxControlPeriod = 10.0;   ///< s
inline constexpr int kMaxSolverIterations = 1000;   ///< physicsSubsteps, velocityIterations, positionIterations
/// The solver work of one control step, physicsSubsteps × (velocityIterations + positionIterations), at most: the
/// defaults give 11, the presets 22, the largest any committed world or test uses 44 (4 substeps). Each field
/// alone up to 1000 made a control step 10^6 times the default's, a job that never ended (docs/DECISIONS.md).
inline constexpr int kMaxSolverWork = 2000;
inline constexpr int kMaxHaltSteps = 1000000;  ///< task.steps' bound: 10^6 halts for the whole trial
inline constexpr int kMaxObstacles = 1000;     ///< task.obstacles' bound
/// Per object: the default, and the most any committed world uses. A light pair is redrawn up to 100 times in each of
/// up to 20 layouts, so a light that cannot be placed costs 4000 × placementAttempts draws before the error: 10^6
/// took 24.6 s, 10^5 28 s (a separation 1 cm short of the lights' region's diagonal), 10^4 about 1.5 s. A
/// separation no two points of the region allow fails at once, without a draw.
inline constexpr int kMaxPlacementAttempts = 10000;
inline constexpr double kMaxLightFalloff = 1000000.0;  ///< cm: beyond it the light is flat over any arena
inline constexpr double kMaxSensorNoise = 1.0;         ///< a reading's whole range [0, 1]
inline constexpr double kMaxMotorNoise = 2.0;          ///< a wheel command's whole range [-1, 1]

/// The world's parameters. Lengths in cm, times in s. Defaults are the SPEC's; each field's range is in
/// brackets after its unit (the constants above).
struct WorldConfig {
    double arenaWidth = 100.0;    ///< cm [kMinLength, kMaxLength] [C]
    double arenaHeight = 100.0;   ///< cm [kMinLength, kMaxLength] [C]
    double robotRadius = 2.75;    ///< cm [kMinLength, kMaxLength] [S] Khepera diameter 55 mm
    double wheelBase = 5.3;       ///< cm [kMinLength, kMaxLength] [S]
    double maxWheelSpeed = 20.0;  ///< cm/s at a command of 1, (0, kMaxSpeed] and <= 2 cm per substep [C]
    double controlPeriod = 0.1;   ///< s per control step [kMinControlPeriod, kMaxControlPeriod] [C]
    int physicsSubsteps = 1;      ///< b2World::Step calls per control step, each controlPeriod/substeps; 1..1000,
        ///< and physicsSubsteps × (velocityIterations + positionIterations) <= kMaxSolverWork
    int velocityIterations = 8;     ///< Box2D solver iterations, 1..1000
    int positionIterations = 3;     ///< Box2D solver iterations, 1..1000
    bool continuousPhysics = true;  ///< Box2D TOI; off, a robot at 2 cm/step sinks up to ~2 cm into a wall (measured)
    CollisionMode collisionMode = CollisionMode::Stop;
    int haltSteps = 0;  ///< after a new collision the robot cannot translate for this many steps; 0..10^6

    int obstacleCount = 10;         ///< [P] 0..kMaxObstacles; ten rectangles; 0 gives the obstacle-free world.
                                    ///< Set from the stage's task.obstacles by evolution::runTrial; no world
                                    ///< file holds it
    double obstacleMinSide = 2.0;   ///< cm [kMinLength, kMaxLength] [C]
    double obstacleMaxSide = 6.0;   ///< cm [obstacleMinSide, kMaxLength] [C]
    int placementAttempts = 10000;  ///< rejection-sampling bound per object before a clear error; 1..10^4

    double irRange = 4.0;               ///< cm from the rim [kMinLength, kMaxLength] [C]
    double irAngle = 1.0;               ///< rad, left/right sensor offset from the heading, [0, pi] [P]
    double lightFalloff = 100.0;        ///< d0 in s = max(0, cos θ) / (1 + (d/d0)^2), cm [kMinLength,
                                        ///< kMaxLightFalloff] [C]
    double lightSensorOffsetDeg = 0.0;  ///< deg, sensors turned ±offset from the heading (A left, B right), [0, 90]
    bool lightOcclusion = true;         ///< a ray from sensor to light blocked by an obstacle or wall gives 0

    // Distances in [0, kMaxLength] cm.
    double lightClearance = 15.0;      ///< cm a light keeps from walls and obstacles [C]
    double lightSeparation = 30.0;     ///< cm between the two lights [C]
    double robotClearance = 1.0;       ///< cm between the robot's rim and walls/obstacles at the start [C]
    double robotLightDistance = 15.0;  ///< cm from the robot's centre to each light at the start [C]
    double relocationDistance = 15.0;  ///< cm from the robot's centre to each light after a relocation (LEARN) [C]
    double touchMargin = 2.0;          ///< touch when centre-to-light distance <= robotRadius + touchMargin [C]

    double sensorNoise = 0.0;  ///< [0, kMaxSensorNoise] uniform noise amplitude added to every sensor
                               ///< reading (clamped to its range)
    double motorNoise = 0.0;   ///< [0, kMaxMotorNoise] uniform noise amplitude added to each wheel command

    /// Throws common::Error naming the first invalid field and its allowed range:
    /// "world.arenaWidth: expected a number in [0.1, 10000] cm, got 1e+39".
    void validate() const;
};

/// Parses "stop" / "slide"; throws common::Error otherwise.
CollisionMode parseCollisionMode(const std::string& text);
/// "stop" / "slide".
const char* toString(CollisionMode mode);

}  // namespace sim
