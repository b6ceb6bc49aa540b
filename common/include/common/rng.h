// common/rng.h: the project's random number generator and seed derivation (SPEC section 3, "RNG").
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <random>

namespace common {

/// SplitMix64 step: advances `state` and returns the next output. Used to derive seeds.
inline std::uint64_t splitmix64(std::uint64_t& state)
{
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/// Hashes a tuple of integers (run seed, stage, generation, genome, trial, ...) into one seed.
/// Order matters; every component passes through SplitMix64, so nearby tuples give unrelated seeds.
inline std::uint64_t deriveSeed(std::initializer_list<std::uint64_t> parts)
{
    std::uint64_t state = 0x6a09e667f3bcc909ULL;
    std::uint64_t h = 0;
    for (std::uint64_t p : parts) {
        state ^= p;
        h = splitmix64(state);
        state = h;
    }
    return h;
}

/// std::mt19937_64 with our own uniform and normal transforms: std distributions differ between
/// standard libraries, these do not. Passed by reference to whatever draws; never global.
class Rng {
public:
    explicit Rng(std::uint64_t seed) : m_engine(seed) {}

    /// Raw 64 random bits.
    std::uint64_t nextU64() { return m_engine(); }

    /// Uniform in [0, 1), 53 bits of mantissa.
    double uniform() { return static_cast<double>(m_engine() >> 11) * 0x1.0p-53; }

    /// Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

    /// Uniform integer in [0, n), n > 0; rejection sampling, so unbiased.
    std::uint64_t below(std::uint64_t n)
    {
        const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
        std::uint64_t x = m_engine();
        while (x >= limit) x = m_engine();
        return x % n;
    }

    /// True with probability p.
    bool bernoulli(double p) { return uniform() < p; }

    /// Standard normal, Marsaglia's polar method (no cached second value, so the state is only the engine).
    double normal()
    {
        for (;;) {
            const double u = 2.0 * uniform() - 1.0;
            const double v = 2.0 * uniform() - 1.0;
            const double s = u * u + v * v;
            if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
        }
    }

    /// Normal with mean `mean` and standard deviation `sigma`.
    double normal(double mean, double sigma) { return mean + sigma * normal(); }

private:
    std::mt19937_64 m_engine;
};

}  // namespace common
