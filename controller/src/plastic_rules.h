// controller/src/plastic_rules.h: the four rules as inline kernels, shared by plasticity.cpp and the
// network's update loop so that both give bit-identical results (SPEC section 5 table).
#pragma once

#include <algorithm>
#include <cmath>

#include "tanh.h"

namespace controller::detail {

/// Plain Hebb: (1 - w) x y.
inline double hebbDelta(double w, double x, double y) { return (1.0 - w) * (x * y); }

/// Postsynaptic: w (-1 + x) y + (1 - w) x y.
inline double postDelta(double w, double x, double y) { return w * ((x - 1.0) * y) + (1.0 - w) * (x * y); }

/// Presynaptic: w x (-1 + y) + (1 - w) x y.
inline double preDelta(double w, double x, double y) { return w * (x * (y - 1.0)) + (1.0 - w) * (x * y); }

/// F = tanh(4 (1 - |x - y|) - 2). Not the cited codes' tanh(4 (1 - |x - y| - 2)), which is always negative.
inline double covTerm(double x, double y) { return detail::tanh(4.0 * (1.0 - std::fabs(x - y)) - 2.0); }

/// Covariance: (1 - w) F if F > 0, else w F.
inline double covDelta(double w, double x, double y)
{
    const double f = covTerm(x, y);
    return f > 0.0 ? (1.0 - w) * f : w * f;
}

/// w + rate * delta, clamped to [0, 1] as a guard (the self-limiting terms already keep it there).
inline double applyDelta(double w, double rate, double delta) { return std::clamp(w + rate * delta, 0.0, 1.0); }

} // namespace controller::detail
