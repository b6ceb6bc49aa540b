// apps/bench/floor.h: the floor: a bare Box2D world of a trial's bodies, stepped with the project's settings.
#pragma once

#include <array>
#include <vector>

namespace bench {

/// A box obstacle as plain numbers (cm, rad), so the floor needs none of sim's types at run time.
struct FloorBox {
    double cx = 0.0, cy = 0.0, hx = 0.0, hy = 0.0, angle = 0.0;
};

/// One trial's scene and the wheel commands its controller gave (recorded from a real trial).
struct FloorTrial {
    std::vector<FloorBox> obstacles;
    std::array<double, 4> lights{};               ///< xA, yA, xB, yB, cm
    double x = 0.0, y = 0.0, heading = 0.0;       ///< robot start
    std::vector<std::array<double, 2>> commands;  ///< left, right in [-1, 1], one per control step
};

/// The numbers the floor shares with the world it stands for (its defaults are spec-v2's; the suite fills
/// them from the benchmarked world, suite.cpp's floorSettingsOf). Plain numbers: the floor runs none of sim.
struct FloorSettings {
    double arena = 100.0;         ///< cm, square
    double robotRadius = 2.75;    ///< cm
    double wheelBase = 5.3;       ///< cm
    double maxWheelSpeed = 20.0;  ///< cm/s
    double controlPeriod = 0.1;   ///< s
    int physicsSubsteps = 1;      ///< b2World::Step calls per control step, each of controlPeriod / substeps
    int velocityIterations = 8;
    int positionIterations = 3;
    bool continuousPhysics = true;  ///< TOI on, as the project
    double irRange = 4.0;           ///< cm from the rim
    double irAngle = 1.0;           ///< rad
    bool lightRays = true;          ///< one ray per light in front of the robot (the world's lightOcclusion)
    float friction = 10.0f;         ///< sim's kStopFriction (mode `stop`)
};

/// What a floor run did.
struct FloorStats {
    long steps = 0;
    long contactSteps = 0;  ///< steps ending with the robot touching something
    double checksum = 0.0;  ///< sum of ray fractions, so nothing is optimised away
};

/// Builds a fresh b2World per trial (walls, the trial's obstacles, the robot), then per control step: sets
/// the robot's velocity from the recorded command, casts the 3 IR rays from the rim and the light rays
/// (each light in front of the robot), and steps the world once. No stop rule, no touches, no scoring.
FloorStats runFloor(const std::vector<FloorTrial>& trials, const FloorSettings& settings);

}  // namespace bench
