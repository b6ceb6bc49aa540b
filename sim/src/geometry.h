// sim/src/geometry.h: the plane geometry placement needs (rectangles, points), in double, without Box2D.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/types.h"

namespace sim::detail {

/// Wraps an angle into (-pi, pi], the range Pose::heading is kept in.
inline double wrapAngle(double angle)
{
    double a = std::remainder(angle, 2.0 * std::numbers::pi);  // in [-pi, pi]
    if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
    return a;
}

/// Euclidean distance between two points, cm.
inline double distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

/// Half extents of the axis-aligned box that bounds a rotated rectangle.
inline Vec2 boundingHalfExtents(const Obstacle& r)
{
    const double c = std::abs(std::cos(r.angle));
    const double s = std::abs(std::sin(r.angle));
    return {r.halfWidth * c + r.halfHeight * s, r.halfWidth * s + r.halfHeight * c};
}

/// Distance from a point to a (filled) rotated rectangle: 0 inside or on it.
inline double distanceToRectangle(Vec2 p, const Obstacle& r)
{
    const double c = std::cos(r.angle);
    const double s = std::sin(r.angle);
    const double dx = p.x - r.centre.x;
    const double dy = p.y - r.centre.y;
    const double lx = c * dx + s * dy;   // p in the rectangle's own frame
    const double ly = -s * dx + c * dy;
    const double ox = std::max(std::abs(lx) - r.halfWidth, 0.0);
    const double oy = std::max(std::abs(ly) - r.halfHeight, 0.0);
    return std::hypot(ox, oy);
}

/// Separating-axis test for two rotated rectangles: true if they overlap or touch. The four candidate
/// axes are the two rectangles' edge normals; they are disjoint iff some axis separates their projections.
inline bool rectanglesOverlap(const Obstacle& a, const Obstacle& b)
{
    const double axes[4][2] = {{std::cos(a.angle), std::sin(a.angle)},
                               {-std::sin(a.angle), std::cos(a.angle)},
                               {std::cos(b.angle), std::sin(b.angle)},
                               {-std::sin(b.angle), std::cos(b.angle)}};
    const auto radius = [](const Obstacle& r, const double* u) {
        const double c = std::cos(r.angle);
        const double s = std::sin(r.angle);
        return r.halfWidth * std::abs(c * u[0] + s * u[1]) + r.halfHeight * std::abs(-s * u[0] + c * u[1]);
    };
    const double dx = b.centre.x - a.centre.x;
    const double dy = b.centre.y - a.centre.y;
    for (const auto& u : axes) {
        const double gap = std::abs(dx * u[0] + dy * u[1]) - radius(a, u) - radius(b, u);
        if (gap > 0.0) return false;
    }
    return true;
}

} // namespace sim::detail
