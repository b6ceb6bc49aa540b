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

/// The world's parameters. Lengths in cm, times in s. Defaults are the SPEC's.
struct WorldConfig {
    double arenaWidth = 100.0;        ///< cm [C]
    double arenaHeight = 100.0;       ///< cm [C]
    double robotRadius = 2.75;        ///< cm [S] Khepera diameter 55 mm
    double wheelBase = 5.3;           ///< cm [S]
    double maxWheelSpeed = 20.0;      ///< cm/s at a command of 1 [C]
    double controlPeriod = 0.1;       ///< s per control step [C]
    int physicsSubsteps = 1;          ///< b2World::Step calls per control step, each controlPeriod/substeps
    int velocityIterations = 8;       ///< Box2D solver iterations
    int positionIterations = 3;       ///< Box2D solver iterations
    bool continuousPhysics = true;    ///< Box2D TOI; off, a robot at 2 cm/step sinks up to ~2 cm into a wall (measured)
    CollisionMode collisionMode = CollisionMode::Stop;
    int haltSteps = 0;                ///< after a new collision the robot cannot translate for this many steps

    int obstacleCount = 10;           ///< [P] ten rectangles; 0 gives the obstacle-free world. Set from the
                                      ///< stage's task.obstacles by evolution::runTrial; no world file holds it
    double obstacleMinSide = 2.0;     ///< cm [C]
    double obstacleMaxSide = 6.0;     ///< cm [C]
    int placementAttempts = 10000;    ///< rejection-sampling bound per object before a clear error

    double irRange = 4.0;             ///< cm from the rim [C]
    double irAngle = 1.0;             ///< rad, left/right sensor offset from the heading [P]
    double lightFalloff = 100.0;      ///< d0 in s = max(0, cos θ) / (1 + (d/d0)^2), cm [C]
    double lightSensorOffsetDeg = 0.0;///< deg, sensors turned ±offset from the heading (A left, B right)
    bool lightOcclusion = true;       ///< a ray from sensor to light blocked by an obstacle or wall gives 0

    double lightClearance = 15.0;     ///< cm a light keeps from walls and obstacles [C]
    double lightSeparation = 30.0;    ///< cm between the two lights [C]
    double robotClearance = 1.0;      ///< cm between the robot's rim and walls/obstacles at the start [C]
    double robotLightDistance = 15.0; ///< cm from the robot's centre to each light at the start [C]
    double relocationDistance = 15.0; ///< cm from the robot's centre to each light after a relocation (LEARN) [C]
    double touchMargin = 2.0;         ///< touch when centre-to-light distance <= robotRadius + touchMargin [C]

    double sensorNoise = 0.0;         ///< uniform noise amplitude added to every sensor reading (clamped to its range)
    double motorNoise = 0.0;          ///< uniform noise amplitude added to each wheel command

    /// Throws common::Error naming the first invalid field and its allowed range.
    void validate() const;
};

/// Parses "stop" / "slide"; throws common::Error otherwise.
CollisionMode parseCollisionMode(const std::string& text);
/// "stop" / "slide".
const char* toString(CollisionMode mode);

} // namespace sim
