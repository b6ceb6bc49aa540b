// evolution/src/summary.cpp: the summary statistic.
#include "evolution/summary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace evolution {

Summary summarize(std::vector<double> values)
{
    Summary summary;
    summary.n = static_cast<int>(values.size());
    if (values.empty()) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        summary.mean = summary.median = summary.q1 = summary.q3 = summary.min = summary.max = nan;
        return summary;
    }
    std::sort(values.begin(), values.end());
    const auto quantile = [&](double q) {
        const double position = q * static_cast<double>(values.size() - 1);
        const auto lo = static_cast<std::size_t>(std::floor(position));
        const std::size_t hi = std::min(lo + 1, values.size() - 1);
        return values[lo] + (position - static_cast<double>(lo)) * (values[hi] - values[lo]);
    };
    double sum = 0.0;
    for (double v : values) sum += v;
    summary.mean = sum / static_cast<double>(values.size());
    summary.median = quantile(0.5);
    summary.q1 = quantile(0.25);
    summary.q3 = quantile(0.75);
    summary.min = values.front();
    summary.max = values.back();
    return summary;
}

Summary summarizeFinite(const std::vector<double>& values)
{
    std::vector<double> finite;
    for (double v : values)
        if (std::isfinite(v)) finite.push_back(v);
    return summarize(std::move(finite));
}

double iqr(const Summary& summary) { return summary.q3 - summary.q1; }

}  // namespace evolution
