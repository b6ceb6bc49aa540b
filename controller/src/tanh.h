// controller/src/tanh.h: the one tanh of the controller library (units and the covariance term).
// std::tanh costs about 20-40 ns on the project machines and differs between libm versions; this one is
// plain arithmetic (so results do not depend on the libm) and within a few ulp of the true value.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace controller::detail {

/// tanh(x) = e / (e + 2) with e = expm1(2 |x|), the sign restored; expm1 by Cody-Waite range reduction
/// 2|x| = k ln2 + r, |r| <= ln2 / 2, and the degree-13 Taylor polynomial (truncation error < 2e-17 relative).
inline double tanh(double x)
{
    constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2 with trailing zero bits: k * kLn2Hi is exact
    constexpr double kLn2Lo = 1.90821492927058770002e-10;
    constexpr double kInvLn2 = 1.44269504088896338700e+00;
    constexpr double kShifter = 0x1.8p52;  // adding it rounds to an integer held in the low mantissa bits
    double a = std::fabs(x);
    a = a > 20.0 ? 20.0 : a;  // tanh(20) rounds to 1; NaN passes through (the comparison is false)
    const double z = 2.0 * a;
    const double shifted = z * kInvLn2 + kShifter;
    const double k = shifted - kShifter;
    const double r = (z - k * kLn2Hi) - k * kLn2Lo;
    // expm1(r) = r + r^2 q(r), q(r) = sum_{i=0..11} r^i / (i + 2)!, by Estrin's scheme: the same work as
    // Horner but about half the dependency depth, and the step's critical path runs through three tanh.
    const double r2 = r * r;
    const double r4 = r2 * r2;
    const double r8 = r4 * r4;
    const double c01 = 1.0 / 2.0 + r * (1.0 / 6.0);
    const double c23 = 1.0 / 24.0 + r * (1.0 / 120.0);
    const double c45 = 1.0 / 720.0 + r * (1.0 / 5040.0);
    const double c67 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
    const double c89 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
    const double cab = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
    const double c03 = c01 + r2 * c23;
    const double c47 = c45 + r2 * c67;
    const double c8b = c89 + r2 * cab;
    const double q = (c03 + r4 * c47) + r8 * c8b;
    const double p = r + r2 * q;
    // s = 2^k from the integer in shifted's low bits; e = s (expm1(r) + 1) - 1 = s expm1(r) + (s - 1).
    const std::uint64_t kBits = std::bit_cast<std::uint64_t>(shifted) & 0xfffffULL;
    const double s = std::bit_cast<double>((kBits + 1023ULL) << 52);
    const double e = s * p + (s - 1.0);
    return std::copysign(e / (e + 2.0), x);
}

}  // namespace controller::detail
