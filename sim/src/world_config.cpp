// sim/world_config.cpp: validation and parsing of the world's parameters (SPEC sections 4 and 9).
#include "sim/world_config.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "common/error.h"

namespace sim {

namespace {

/// Box2D caps a body's translation per b2World::Step at b2_maxTranslation (2 units = 2 cm here) and does
/// so silently, so a faster robot would be slowed without notice. Mirrored here to keep Box2D out of this file.
constexpr double kBox2dMaxTranslation = 2.0;

/// Formats a number the way a user typed it (no trailing zeros).
std::string formatValue(double value)
{
    std::ostringstream out;
    out << value;
    return out.str();
}

[[noreturn]] void reject(const char* field, const std::string& value, const std::string& expected)
{
    throw common::Error(std::string("world.") + field + " = " + value + ": expected " + expected);
}

// The comparisons are written so that NaN fails every check.
void requirePositive(const char* field, double value)
{
    if (!(value > 0.0) || !std::isfinite(value)) reject(field, formatValue(value), "> 0");
}

void requireNonNegative(const char* field, double value)
{
    if (!(value >= 0.0) || !std::isfinite(value)) reject(field, formatValue(value), ">= 0");
}

void requireRange(const char* field, double value, double lo, double hi)
{
    if (!(value >= lo && value <= hi)) {
        reject(field, formatValue(value), "in [" + formatValue(lo) + ", " + formatValue(hi) + "]");
    }
}

void requireAtLeast(const char* field, int value, int lo)
{
    if (value < lo) reject(field, std::to_string(value), ">= " + std::to_string(lo));
}

} // namespace

void WorldConfig::validate() const
{
    requirePositive("arenaWidth", arenaWidth);
    requirePositive("arenaHeight", arenaHeight);
    requirePositive("robotRadius", robotRadius);
    requirePositive("wheelBase", wheelBase);
    requirePositive("maxWheelSpeed", maxWheelSpeed);
    requirePositive("controlPeriod", controlPeriod);
    requireAtLeast("physicsSubsteps", physicsSubsteps, 1);
    // Checked after the three fields it depends on, so their own messages come first.
    const double maxSpeed = kBox2dMaxTranslation * physicsSubsteps / controlPeriod;
    if (maxWheelSpeed > maxSpeed) {
        reject("maxWheelSpeed", formatValue(maxWheelSpeed),
               "<= " + formatValue(maxSpeed) +
                   " (Box2D moves a body at most 2 cm per physics substep: raise world.physicsSubsteps)");
    }
    requireAtLeast("velocityIterations", velocityIterations, 1);
    requireAtLeast("positionIterations", positionIterations, 1);
    requireAtLeast("haltSteps", haltSteps, 0);

    requireAtLeast("obstacleCount", obstacleCount, 0);
    requirePositive("obstacleMinSide", obstacleMinSide);
    if (!(obstacleMaxSide >= obstacleMinSide) || !std::isfinite(obstacleMaxSide)) {
        reject("obstacleMaxSide", formatValue(obstacleMaxSide),
               ">= world.obstacleMinSide (" + formatValue(obstacleMinSide) + ")");
    }
    requireAtLeast("placementAttempts", placementAttempts, 1);

    requirePositive("irRange", irRange);
    requireRange("irAngle", irAngle, 0.0, std::numbers::pi);
    requirePositive("lightFalloff", lightFalloff);
    requireRange("lightSensorOffsetDeg", lightSensorOffsetDeg, 0.0, 90.0);

    requireNonNegative("lightClearance", lightClearance);
    requireNonNegative("lightSeparation", lightSeparation);
    requireNonNegative("robotClearance", robotClearance);
    requireNonNegative("robotLightDistance", robotLightDistance);
    requireNonNegative("relocationDistance", relocationDistance);
    requireNonNegative("touchMargin", touchMargin);

    requireNonNegative("sensorNoise", sensorNoise);
    requireNonNegative("motorNoise", motorNoise);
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

} // namespace sim
