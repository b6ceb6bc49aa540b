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
    // Already in range: std::remainder would return it unchanged (the exact quotient is below 1/2 in size).
    if (-std::numbers::pi < angle && angle <= std::numbers::pi) return angle;
    double a = std::remainder(angle, 2.0 * std::numbers::pi);  // in [-pi, pi]
    if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
    return a;
}

/// Euclidean distance between two points, cm.
inline double distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

/// Whether std::hypot(dx, dy) > limit (limit >= 0) is certain from the squared length alone, which is within
/// a few ulps of the true square as hypot is within one ulp of the true length: a factor of 2 is a wide
/// margin. False means "not certain: compute the distance"; so a caller's result is what hypot would give.
inline bool certainlyLonger(double dx, double dy, double limit) { return dx * dx + dy * dy > 2.0 * (limit * limit); }

/// Whether std::hypot(dx, dy) <= limit is certain from the squared length alone (see certainlyLonger).
inline bool certainlyShorter(double dx, double dy, double limit) { return dx * dx + dy * dy < 0.5 * (limit * limit); }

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
    const double lx = c * dx + s * dy;  // p in the rectangle's own frame
    const double ly = -s * dx + c * dy;
    const double ox = std::max(std::abs(lx) - r.halfWidth, 0.0);
    const double oy = std::max(std::abs(ly) - r.halfHeight, 0.0);
    return std::hypot(ox, oy);
}

/// Separating-axis test for two rotated rectangles: true if they overlap or touch. The four candidate
/// axes are the two rectangles' edge normals; they are disjoint iff some axis separates their projections.
inline bool rectanglesOverlap(const Obstacle& a, const Obstacle& b)
{
    const double ca = std::cos(a.angle);
    const double sa = std::sin(a.angle);
    const double cb = std::cos(b.angle);
    const double sb = std::sin(b.angle);
    const double axes[4][2] = {{ca, sa}, {-sa, ca}, {cb, sb}, {-sb, cb}};
    const double dx = b.centre.x - a.centre.x;
    const double dy = b.centre.y - a.centre.y;
    for (const auto& u : axes) {
        // Projection radius of a rectangle with axes (c, s), (-s, c) onto u.
        const double ra =
            a.halfWidth * std::abs(ca * u[0] + sa * u[1]) + a.halfHeight * std::abs(-sa * u[0] + ca * u[1]);
        const double rb =
            b.halfWidth * std::abs(cb * u[0] + sb * u[1]) + b.halfHeight * std::abs(-sb * u[0] + cb * u[1]);
        if (std::abs(dx * u[0] + dy * u[1]) - ra - rb > 0.0) return false;
    }
    return true;
}

}  // namespace sim::detail
