// apps/bench/harness.cpp: repeated timing with medians (wall clock and process CPU time).
#include "harness.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <vector>

namespace bench {

namespace {

double processCpuSeconds()
{
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double wallSeconds()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> values)
{
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

} // namespace

Timing measure(const std::function<long()>& chunk, const HarnessConfig& config)
{
    chunk();  // warm-up: caches, the allocator's heap, lazily started pool threads
    std::vector<double> wall;
    std::vector<double> cpu;
    long unitsPerRepeat = 0;
    for (int r = 0; r < config.repeats; ++r) {
        long units = 0;
        const double w0 = wallSeconds();
        const double c0 = processCpuSeconds();
        double elapsed = 0.0;
        do {
            units += chunk();
            elapsed = wallSeconds() - w0;
        } while (elapsed < config.minSecondsPerRepeat);
        const double c1 = processCpuSeconds();
        wall.push_back(1e9 * elapsed / static_cast<double>(units));
        cpu.push_back(1e9 * (c1 - c0) / static_cast<double>(units));
        unitsPerRepeat = units;
    }
    return {median(wall), median(cpu), unitsPerRepeat, config.repeats, loadAverage1()};
}

double loadAverage1()
{
    std::ifstream in("/proc/loadavg");
    double load = -1.0;
    if (!(in >> load)) return -1.0;
    return load;
}

} // namespace bench
