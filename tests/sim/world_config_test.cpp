// tests/sim/world_config_test.cpp: WorldConfig::validate, parseCollisionMode, toString.
#include "sim/world_config.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

#include "common/error.h"

namespace {

TEST(WorldConfig, DefaultsAreValid) { EXPECT_NO_THROW(sim::WorldConfig{}.validate()); }

TEST(WorldConfig, MessageNamesFieldValueAndRange)
{
    sim::WorldConfig config;
    config.robotRadius = -1.0;
    try {
        config.validate();
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_STREQ(e.what(), "world.robotRadius: expected a number in [0.1, 10000] cm, got -1");
    }
}

struct BadField {
    std::string field;                             // the camelCase name the message must carry
    std::function<void(sim::WorldConfig&)> spoil;  // makes exactly that field invalid
};

class WorldConfigRejects : public ::testing::TestWithParam<BadField> {};

TEST_P(WorldConfigRejects, NamesTheField)
{
    sim::WorldConfig config;
    GetParam().spoil(config);
    try {
        config.validate();
        FAIL() << "expected common::Error for " << GetParam().field;
    } catch (const common::Error& e) {
        const std::string message = e.what();
        const std::string prefix = "world." + GetParam().field;
        EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
        EXPECT_TRUE(message.compare(prefix.size(), 2, ": ") == 0 || message.compare(prefix.size(), 3, " = ") == 0)
            << message;
        EXPECT_NE(message.find("expected"), std::string::npos) << message;
    }
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();

INSTANTIATE_TEST_SUITE_P(
    EachField, WorldConfigRejects,
    ::testing::Values(BadField{"arenaWidth", [](sim::WorldConfig& c) { c.arenaWidth = 0.0; }},
                      BadField{"arenaHeight", [](sim::WorldConfig& c) { c.arenaHeight = kNaN; }},
                      BadField{"robotRadius", [](sim::WorldConfig& c) { c.robotRadius = -2.0; }},
                      BadField{"wheelBase", [](sim::WorldConfig& c) { c.wheelBase = 0.0; }},
                      BadField{"maxWheelSpeed", [](sim::WorldConfig& c) { c.maxWheelSpeed = -1.0; }},
                      // 25 cm/s would move 2.5 cm in one Box2D step, past b2_maxTranslation.
                      BadField{"maxWheelSpeed", [](sim::WorldConfig& c) { c.maxWheelSpeed = 25.0; }},
                      BadField{"controlPeriod", [](sim::WorldConfig& c) { c.controlPeriod = 0.0; }},
                      BadField{"physicsSubsteps", [](sim::WorldConfig& c) { c.physicsSubsteps = 0; }},
                      BadField{"velocityIterations", [](sim::WorldConfig& c) { c.velocityIterations = 0; }},
                      BadField{"positionIterations", [](sim::WorldConfig& c) { c.positionIterations = 0; }},
                      BadField{"haltSteps", [](sim::WorldConfig& c) { c.haltSteps = -1; }},
                      BadField{"obstacleCount", [](sim::WorldConfig& c) { c.obstacleCount = -3; }},
                      BadField{"obstacleMinSide", [](sim::WorldConfig& c) { c.obstacleMinSide = 0.0; }},
                      BadField{"obstacleMaxSide", [](sim::WorldConfig& c) { c.obstacleMaxSide = 1.0; }},
                      BadField{"placementAttempts", [](sim::WorldConfig& c) { c.placementAttempts = 0; }},
                      BadField{"irRange", [](sim::WorldConfig& c) { c.irRange = 0.0; }},
                      BadField{"irAngle", [](sim::WorldConfig& c) { c.irAngle = 4.0; }},
                      BadField{"lightFalloff", [](sim::WorldConfig& c) { c.lightFalloff = -100.0; }},
                      BadField{"lightSensorOffsetDeg", [](sim::WorldConfig& c) { c.lightSensorOffsetDeg = 91.0; }},
                      BadField{"lightClearance", [](sim::WorldConfig& c) { c.lightClearance = -1.0; }},
                      BadField{"lightSeparation", [](sim::WorldConfig& c) { c.lightSeparation = kNaN; }},
                      BadField{"robotClearance", [](sim::WorldConfig& c) { c.robotClearance = -0.5; }},
                      BadField{"robotLightDistance", [](sim::WorldConfig& c) { c.robotLightDistance = -1.0; }},
                      BadField{"relocationDistance", [](sim::WorldConfig& c) { c.relocationDistance = -1.0; }},
                      BadField{"touchMargin", [](sim::WorldConfig& c) { c.touchMargin = -0.1; }},
                      BadField{"sensorNoise", [](sim::WorldConfig& c) { c.sensorNoise = -0.1; }},
                      BadField{"motorNoise",
                               [](sim::WorldConfig& c) { c.motorNoise = std::numeric_limits<double>::infinity(); }}),
    [](const ::testing::TestParamInfo<BadField>& param) { return param.param.field + std::to_string(param.index); });

TEST(WorldConfig, AnArenaSideOf1e39IsRefusedNamingTheFieldAndItsRange)
{
    sim::WorldConfig config;
    config.arenaWidth = 1e39;  // before the bound: accepted, then an assertion inside Box2D (exit 134)
    try {
        config.validate();
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_STREQ(e.what(), "world.arenaWidth: expected a number in [0.1, 10000] cm, got 1e+39");
    }
}

/// A field, the bounds validate() accepts, and how to set it (ints through a cast).
struct FieldBounds {
    std::string field;
    double lo;
    double hi;
    std::function<void(sim::WorldConfig&, double)> set;
};

class WorldConfigBounds : public ::testing::TestWithParam<FieldBounds> {};

// Both ends accepted, one step beyond each refused with the field's name: the bound is where it says it is.
TEST_P(WorldConfigBounds, AcceptsBothEndsAndRefusesBeyondThem)
{
    const FieldBounds& b = GetParam();
    const auto check = [&](double value) {
        sim::WorldConfig config;
        config.maxWheelSpeed = 0.1;  // so a long control period stays within Box2D's 2 cm a substep
        b.set(config, value);
        config.validate();
    };
    EXPECT_NO_THROW(check(b.lo)) << b.field;
    EXPECT_NO_THROW(check(b.hi)) << b.field;
    for (const double beyond : {b.lo - std::max(1.0, std::abs(b.lo)), b.hi * 2.0 + 1.0, 1e39}) {
        try {
            check(beyond);
            ADD_FAILURE() << b.field << " = " << beyond << " was accepted";
        } catch (const common::Error& e) {
            // Within its own range, a value can still be refused by the work of a control step, which names it.
            const std::string message = e.what();
            EXPECT_TRUE(
                message.rfind("world." + b.field + ": expected a ", 0) == 0 ||
                message.rfind("world.physicsSubsteps × (world.velocityIterations + world.positionIterations)", 0) == 0)
                << message;
        }
    }
}

template <typename T>
std::function<void(sim::WorldConfig&, double)> setter(T sim::WorldConfig::*member)
{
    return [member](sim::WorldConfig& c, double v) {
        if constexpr (std::is_same_v<T, int>)
            c.*member = v > 2e9 ? std::numeric_limits<int>::max() : static_cast<int>(v);
        else
            c.*member = v;
    };
}

INSTANTIATE_TEST_SUITE_P(
    SomeFields, WorldConfigBounds,
    ::testing::Values(FieldBounds{"arenaWidth", 0.1, 10000.0, setter(&sim::WorldConfig::arenaWidth)},
                      FieldBounds{"robotRadius", 0.1, 10000.0, setter(&sim::WorldConfig::robotRadius)},
                      FieldBounds{"controlPeriod", 0.001, 10.0, setter(&sim::WorldConfig::controlPeriod)},
                      // 181 × (8 + 3) = 1991: the most substeps the default iterations allow (kMaxSolverWork 2000).
                      FieldBounds{"physicsSubsteps", 1, 181, setter(&sim::WorldConfig::physicsSubsteps)},
                      FieldBounds{"velocityIterations", 1, 1000, setter(&sim::WorldConfig::velocityIterations)},
                      FieldBounds{"positionIterations", 1, 1000, setter(&sim::WorldConfig::positionIterations)},
                      FieldBounds{"haltSteps", 0, 1000000, setter(&sim::WorldConfig::haltSteps)},
                      FieldBounds{"placementAttempts", 1, 10000, setter(&sim::WorldConfig::placementAttempts)},
                      FieldBounds{"lightSeparation", 0.0, 10000.0, setter(&sim::WorldConfig::lightSeparation)},
                      FieldBounds{"sensorNoise", 0.0, 1.0, setter(&sim::WorldConfig::sensorNoise)}),
    [](const ::testing::TestParamInfo<FieldBounds>& param) { return param.param.field; });

// The three solver fields, each within 1..1000, bounded together: 1000 of each made a control step 2·10^6 solver
// passes (6 evaluations took over 60 s). The message names the fields, the product and the limit.
TEST(WorldConfig, TheSolverWorkOfAControlStepIsBounded)
{
    sim::WorldConfig config;
    config.maxWheelSpeed = 0.1;
    config.physicsSubsteps = 1000;
    config.velocityIterations = 1000;
    config.positionIterations = 1000;
    try {
        config.validate();
        ADD_FAILURE() << "1000 × (1000 + 1000) was accepted";
    } catch (const common::Error& e) {
        EXPECT_STREQ(e.what(),
                     "world.physicsSubsteps × (world.velocityIterations + world.positionIterations): expected at "
                     "most 2000 solver passes a control step, got 1000 × (1000 + 1000) = 2000000; lower one of them");
    }
    // The limit itself is accepted, by any split: substeps alone, iterations alone, and the presets' 2 × (8 + 3).
    for (const auto& [substeps, velocity, position] :
         {std::array{1000, 1, 1}, std::array{1, 1000, 1000}, std::array{2, 8, 3}, std::array{100, 12, 8}}) {
        config.physicsSubsteps = substeps;
        config.velocityIterations = velocity;
        config.positionIterations = position;
        EXPECT_NO_THROW(config.validate()) << substeps << " × (" << velocity << " + " << position << ")";
    }
    config.positionIterations = 9;  // 100 × (12 + 9) = 2100
    EXPECT_THROW(config.validate(), common::Error);
}

TEST(WorldConfig, MoreSubstepsAllowFasterWheels)
{
    sim::WorldConfig config;
    config.maxWheelSpeed = 40.0;
    EXPECT_THROW(config.validate(), common::Error);
    config.physicsSubsteps = 2;
    EXPECT_NO_THROW(config.validate());
}

TEST(CollisionMode, ParsesAndPrintsBothModes)
{
    EXPECT_EQ(sim::parseCollisionMode("stop"), sim::CollisionMode::Stop);
    EXPECT_EQ(sim::parseCollisionMode("slide"), sim::CollisionMode::Slide);
    EXPECT_STREQ(sim::toString(sim::CollisionMode::Stop), "stop");
    EXPECT_STREQ(sim::toString(sim::CollisionMode::Slide), "slide");
    EXPECT_EQ(sim::parseCollisionMode(sim::toString(sim::CollisionMode::Slide)), sim::CollisionMode::Slide);
}

TEST(CollisionMode, RejectsUnknownText)
{
    try {
        sim::parseCollisionMode("Stop");
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("\"Stop\""), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("\"slide\""), std::string::npos) << e.what();
    }
}

}  // namespace
