// controller/src/plastic_rules.h: the four rules as inline kernels, shared by plasticity.cpp and the
// network's update loop so that both give bit-identical results (SPEC section 5 table).
#pragma once

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "tanh.h"

namespace controller::detail {

/// Plain Hebb: (1 - w) x y.
inline double hebbDelta(double w, double x, double y) { return (1.0 - w) * (x * y); }

/// Postsynaptic: w (-1 + x) y + (1 - w) x y.
inline double postDelta(double w, double x, double y) { return w * ((x - 1.0) * y) + (1.0 - w) * (x * y); }

/// Presynaptic: w x (-1 + y) + (1 - w) x y.
inline double preDelta(double w, double x, double y) { return w * (x * (y - 1.0)) + (1.0 - w) * (x * y); }

/// The argument of the covariance term's tanh: 4 (1 - |x - y|) - 2.
inline double covArgument(double x, double y) { return 4.0 * (1.0 - std::fabs(x - y)) - 2.0; }

/// F = tanh(4 (1 - |x - y|) - 2). Not the cited codes' tanh(4 (1 - |x - y| - 2)), which is always negative.
inline double covTerm(double x, double y) { return detail::tanh(covArgument(x, y)); }

/// Covariance from its term F: (1 - w) F if F > 0, else w F.
inline double covDeltaFromTerm(double w, double f)
{
    const double factor = f > 0.0 ? 1.0 - w : w;  // a select, not a branch
    return factor * f;
}

/// Covariance: (1 - w) F if F > 0, else w F.
inline double covDelta(double w, double x, double y) { return covDeltaFromTerm(w, covTerm(x, y)); }

/// w + rate * delta, clamped to [0, 1] as a guard (the self-limiting terms already keep it there).
/// Branch-free (maxsd/minsd): raw activities make both signs of Δ common, and GCC otherwise emits a
/// branch for the lower bound that mispredicts. Same result as std::clamp, NaN passing through.
inline double applyDelta(double w, double rate, double delta)
{
    const double v = w + rate * delta;
#if defined(__SSE2__)
    const __m128d lo = _mm_max_sd(_mm_setzero_pd(), _mm_set_sd(v));  // 0 > v ? 0 : v
    return _mm_cvtsd_f64(_mm_min_sd(_mm_set_sd(1.0), lo));           // 1 < lo ? 1 : lo
#else
    return std::min(std::max(v, 0.0), 1.0);
#endif
}

}  // namespace controller::detail
