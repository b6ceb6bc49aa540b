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

}  // namespace

namespace {

/// One repeat of one chunk: whole chunks until minSecondsPerRepeat of wall time; returns units, adds samples.
void repeatOnce(const std::function<long()>& chunk, const HarnessConfig& config, Timing& t)
{
    long units = 0;
    const double w0 = wallSeconds();
    const double c0 = processCpuSeconds();
    double elapsed = 0.0;
    do {
        units += chunk();
        elapsed = wallSeconds() - w0;
    } while (elapsed < config.minSecondsPerRepeat);
    const double c1 = processCpuSeconds();
    t.wallSamples.push_back(1e9 * elapsed / static_cast<double>(units));
    t.cpuSamples.push_back(1e9 * (c1 - c0) / static_cast<double>(units));
    t.units = units;
}

void finish(Timing& t, const HarnessConfig& config)
{
    t.wallNs = median(t.wallSamples);
    t.cpuNs = median(t.cpuSamples);
    t.repeats = config.repeats;
    t.load = loadAverage1();
}

}  // namespace

Timing measure(const std::function<long()>& chunk, const HarnessConfig& config)
{
    chunk();  // warm-up: caches, the allocator's heap, lazily started pool threads
    Timing t;
    for (int r = 0; r < config.repeats; ++r) repeatOnce(chunk, config, t);
    finish(t, config);
    return t;
}

std::vector<Timing> measureInterleaved(const std::vector<std::function<long()>>& chunks, const HarnessConfig& config)
{
    for (const auto& chunk : chunks) chunk();  // warm-up
    std::vector<Timing> timings(chunks.size());
    for (int r = 0; r < config.repeats; ++r) {
        for (std::size_t i = 0; i < chunks.size(); ++i) repeatOnce(chunks[i], config, timings[i]);
    }
    for (Timing& t : timings) finish(t, config);
    return timings;
}

double medianRatio(const Timing& numerator, const std::vector<const Timing*>& denominatorSum, bool cpu)
{
    const std::vector<double>& num = cpu ? numerator.cpuSamples : numerator.wallSamples;
    std::vector<double> ratios;
    for (std::size_t r = 0; r < num.size(); ++r) {
        double den = 0.0;
        for (const Timing* t : denominatorSum) den += (cpu ? t->cpuSamples : t->wallSamples).at(r);
        ratios.push_back(num[r] / den);
    }
    return median(ratios);
}

double loadAverage1()
{
    std::ifstream in("/proc/loadavg");
    double load = -1.0;
    if (!(in >> load)) return -1.0;
    return load;
}

}  // namespace bench
