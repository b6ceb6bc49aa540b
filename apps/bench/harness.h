// apps/bench/harness.h: a small timing harness: repeated runs, medians of wall and CPU time per unit.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace bench {

/// Median cost of one unit of work (a step, a trial, a generation) over the repeats.
struct Timing {
    double wallNs = 0.0;  ///< wall-clock ns per unit
    double cpuNs = 0.0;   ///< process CPU ns per unit (all threads); on a shared machine the repeatable one
    long units = 0;       ///< units timed per repeat
    int repeats = 0;
    double load = -1.0;               ///< 1-minute load average right after the measurement
    std::vector<double> cpuSamples;   ///< CPU ns per unit of each repeat, in order
    std::vector<double> wallSamples;  ///< wall ns per unit of each repeat, in order
};

/// How long and how often to measure.
struct HarnessConfig {
    int repeats = 7;                    ///< medians over this many repeats
    double minSecondsPerRepeat = 0.15;  ///< each repeat runs whole chunks until at least this much wall time
};

/// Runs `chunk` (which does a fixed amount of work and returns its unit count) once to warm up, then
/// `repeats` times, each repeat calling it until minSecondsPerRepeat have passed; returns the medians.
Timing measure(const std::function<long()>& chunk, const HarnessConfig& config);

/// As measure, for several workloads at once, interleaved: each repeat runs every chunk in turn, so all of
/// them see the same machine load, and ratios between them can be taken repeat by repeat.
std::vector<Timing> measureInterleaved(const std::vector<std::function<long()>>& chunks, const HarnessConfig& config);

/// Median over repeats of numerator sample / denominator sample (same repeat), CPU or wall.
double medianRatio(const Timing& numerator, const std::vector<const Timing*>& denominatorSum, bool cpu);

/// The 1-minute load average from /proc/loadavg, or -1 if unreadable.
double loadAverage1();

}  // namespace bench
