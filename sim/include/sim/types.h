// sim/types.h: the small value types that cross the sim API (no Box2D types ever do).
#pragma once

#include <array>

namespace sim {

/// The two light sources. A is "red", B is "green" in the paper.
enum class LightId {
    A = 0,
    B = 1
};

/// A 2-D point or vector, in cm.
struct Vec2 {
    double x = 0.0;  ///< cm
    double y = 0.0;  ///< cm
};

/// The robot's pose: centre position and heading.
struct Pose {
    double x = 0.0;        ///< cm, arena frame (origin at the lower-left corner)
    double y = 0.0;        ///< cm
    double heading = 0.0;  ///< rad, counter-clockwise from +x, kept in (-pi, pi]
};

/// Normalised wheel command: each in [-1, 1] (a tanh output); speed = value * max_wheel_speed.
struct WheelCommand {
    double left = 0.0;   ///< [-1, 1]
    double right = 0.0;  ///< [-1, 1]
};

/// One reading of every sensor, in the documented order of SPEC section 4.
struct Readings {
    std::array<double, 3> ir{};       ///< obstacle sensors left (+1 rad), centre, right (-1 rad); [0, 1]
    std::array<double, 2> light{};    ///< light sensors A, B; [0, 1]
    std::array<double, 2> contact{};  ///< contact with light A, B; {0, 1}
    double feedback = 0.0;            ///< +1 after a correct touch, -1 after a wrong one, else 0 (LEARN only)
};

/// A rectangular obstacle, for rendering and tests.
struct Obstacle {
    Vec2 centre;            ///< cm
    double halfWidth = 0;   ///< cm, along the rectangle's own x axis
    double halfHeight = 0;  ///< cm
    double angle = 0;       ///< rad
};

/// What happened during one control step.
struct StepEvents {
    bool touched = false;  ///< a light was in reach after this step (LEARN: counted, lights relocated;
                           ///< PHOTO: reported on every step in reach, not counted)
    LightId touchedLight = LightId::A;
    bool correct = false;       ///< the touched light was the target
    bool collided = false;      ///< the robot was in contact with an obstacle or wall after the step
    bool newCollision = false;  ///< a contact began this step (the counter adds one per contact begun)
};

}  // namespace sim
