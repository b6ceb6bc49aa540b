// sim/world_config.cpp: validation and parsing of the world's parameters (SPEC sections 4 and 9).
#include "sim/world_config.h"

#include <numbers>

#include "common/error.h"
#include "common/number_text.h"

namespace sim {

namespace {

/// Box2D caps a body's translation per b2World::Step at b2_maxTranslation (2 units = 2 cm here) and does
/// so silently, so a faster robot would be slowed without notice. Mirrored here to keep Box2D out of this file.
constexpr double kBox2dMaxTranslation = 2.0;

/// A number the way a user typed it (no trailing zeros; 6 significant digits, as a default std::ostream).
std::string formatValue(double value) { return common::significantNumber(value, 6); }

[[noreturn]] void reject(const char* field, const std::string& value, const std::string& expected)
{
    throw common::Error(std::string("world.") + field + " = " + value + ": expected " + expected);
}

/// "world.arenaWidth: expected a number in [0.1, 10000] cm, got 1e+39". The comparison fails for NaN too.
void requireRange(const char* field, double value, double lo, double hi, const char* unit = "")
{
    if (!(value >= lo && value <= hi)) {
        throw common::Error(std::string("world.") + field + ": expected a number in [" + formatValue(lo) + ", " +
                            formatValue(hi) + "]" + (*unit != '\0' ? " " : "") + unit + ", got " + formatValue(value));
    }
}

/// The same for a whole number: "world.physicsSubsteps: expected a whole number in [1, 1000], got 2147483647".
void requireCount(const char* field, int value, int lo, int hi)
{
    if (value < lo || value > hi) {
        throw common::Error(std::string("world.") + field + ": expected a whole number in [" + std::to_string(lo) +
                            ", " + std::to_string(hi) + "], got " + std::to_string(value));
    }
}

}  // namespace

void WorldConfig::validate() const
{
    // The ranges are world_config.h's constants, each with its reason; docs/WORLDS.md lists them.
    requireRange("arenaWidth", arenaWidth, kMinLength, kMaxLength, "cm");
    requireRange("arenaHeight", arenaHeight, kMinLength, kMaxLength, "cm");
    requireRange("robotRadius", robotRadius, kMinLength, kMaxLength, "cm");
    requireRange("wheelBase", wheelBase, kMinLength, kMaxLength, "cm");
    if (!(maxWheelSpeed > 0.0 && maxWheelSpeed <= kMaxSpeed)) {
        throw common::Error("world.maxWheelSpeed: expected a number in (0, " + formatValue(kMaxSpeed) + "] cm/s, got " +
                            formatValue(maxWheelSpeed));
    }
    requireRange("controlPeriod", controlPeriod, kMinControlPeriod, kMaxControlPeriod, "s");
    requireCount("physicsSubsteps", physicsSubsteps, 1, kMaxSolverIterations);
    // Checked after the three fields it depends on, so their own messages come first.
    const double maxSpeed = kBox2dMaxTranslation * physicsSubsteps / controlPeriod;
    if (maxWheelSpeed > maxSpeed) {
        reject("maxWheelSpeed", formatValue(maxWheelSpeed),
               "<= " + formatValue(maxSpeed) +
                   " (Box2D moves a body at most 2 cm per physics substep: raise world.physicsSubsteps)");
    }
    requireCount("velocityIterations", velocityIterations, 1, kMaxSolverIterations);
    requireCount("positionIterations", positionIterations, 1, kMaxSolverIterations);
    // Each in range, the three together can still make one control step cost a million solver passes.
    const long long work = static_cast<long long>(physicsSubsteps) * (velocityIterations + positionIterations);
    if (work > kMaxSolverWork) {
        throw common::Error(
            "world.physicsSubsteps × (world.velocityIterations + world.positionIterations): expected at most " +
            std::to_string(kMaxSolverWork) + " solver passes a control step, got " + std::to_string(physicsSubsteps) +
            " × (" + std::to_string(velocityIterations) + " + " + std::to_string(positionIterations) +
            ") = " + std::to_string(work) + "; lower one of them");
    }
    requireCount("haltSteps", haltSteps, 0, kMaxHaltSteps);

    requireCount("obstacleCount", obstacleCount, 0, kMaxObstacles);
    requireRange("obstacleMinSide", obstacleMinSide, kMinLength, kMaxLength, "cm");
    if (!(obstacleMaxSide >= obstacleMinSide)) {
        reject("obstacleMaxSide", formatValue(obstacleMaxSide),
               ">= world.obstacleMinSide (" + formatValue(obstacleMinSide) + ")");
    }
    requireRange("obstacleMaxSide", obstacleMaxSide, kMinLength, kMaxLength, "cm");
    requireCount("placementAttempts", placementAttempts, 1, kMaxPlacementAttempts);

    requireRange("irRange", irRange, kMinLength, kMaxLength, "cm");
    requireRange("irAngle", irAngle, 0.0, std::numbers::pi, "rad");
    requireRange("lightFalloff", lightFalloff, kMinLength, kMaxLightFalloff, "cm");
    requireRange("lightSensorOffsetDeg", lightSensorOffsetDeg, 0.0, 90.0, "deg");

    requireRange("lightClearance", lightClearance, 0.0, kMaxLength, "cm");
    requireRange("lightSeparation", lightSeparation, 0.0, kMaxLength, "cm");
    requireRange("robotClearance", robotClearance, 0.0, kMaxLength, "cm");
    requireRange("robotLightDistance", robotLightDistance, 0.0, kMaxLength, "cm");
    requireRange("relocationDistance", relocationDistance, 0.0, kMaxLength, "cm");
    requireRange("touchMargin", touchMargin, 0.0, kMaxLength, "cm");

    requireRange("sensorNoise", sensorNoise, 0.0, kMaxSensorNoise);
    requireRange("motorNoise", motorNoise, 0.0, kMaxMotorNoise);
}

CollisionMode parseCollisionMode(const std::string& text)
{
    if (text == "stop") return CollisionMode::Stop;
    if (text == "slide") return CollisionMode::Slide;
    throw common::Error("collision mode \"" + text + "\": expected \"stop\" or \"slide\"");
}

const char* toString(CollisionMode mode)
{
    switch (mode) {
    case CollisionMode::Stop: return "stop";
    case CollisionMode::Slide: return "slide";
    }
    return "?";
}

}  // namespace sim
