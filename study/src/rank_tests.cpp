// study/src/rank_tests.cpp: Mann-Whitney U and the Wilcoxon signed-rank test.
#include "study/rank_tests.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace study {

namespace {

// Mid-ranks (1-based) of values, and the tie-correction sum of t^3 - t over tie groups.
std::vector<double> midRanks(const std::vector<double>& values, double& tieSum)
{
    const std::size_t n = values.size();
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
    std::vector<double> ranks(n);
    tieSum = 0.0;
    for (std::size_t i = 0; i < n;) {
        std::size_t j = i;
        while (j + 1 < n && values[order[j + 1]] == values[order[i]]) ++j;
        const double rank = 0.5 * static_cast<double>(i + j) + 1.0;
        for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = rank;
        const double t = static_cast<double>(j - i + 1);
        tieSum += t * t * t - t;
        i = j + 1;
    }
    return ranks;
}

// Standard normal two-sided tail.
double twoSidedNormal(double z) { return std::erfc(std::fabs(z) / std::sqrt(2.0)); }

}  // namespace

TestResult mannWhitneyU(const std::vector<double>& a, const std::vector<double>& b)
{
    TestResult result;
    result.n1 = static_cast<int>(a.size());
    result.n2 = static_cast<int>(b.size());
    if (a.empty() || b.empty()) {
        result.pValue = std::numeric_limits<double>::quiet_NaN();
        return result;
    }
    std::vector<double> all(a);
    all.insert(all.end(), b.begin(), b.end());
    double tieSum = 0.0;
    const std::vector<double> ranks = midRanks(all, tieSum);
    double rankSumA = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) rankSumA += ranks[i];
    const double n1 = static_cast<double>(a.size());
    const double n2 = static_cast<double>(b.size());
    const double u = rankSumA - n1 * (n1 + 1.0) / 2.0;
    result.statistic = u;
    const double meanU = n1 * n2 / 2.0;

    if (tieSum == 0.0 && a.size() * b.size() <= 10000) {
        // counts[k] = number of arrangements of n1 + n2 ranks whose U equals k (recursion on the largest rank).
        const int m = result.n1;
        const int n = result.n2;
        const int maxU = m * n;
        // f[i][j][u] built incrementally over j with a rolling table over i.
        std::vector<std::vector<double>> prev(static_cast<std::size_t>(m + 1)), cur(static_cast<std::size_t>(m + 1));
        for (int i = 0; i <= m; ++i) prev[static_cast<std::size_t>(i)].assign(1, 1.0);  // j = 0: U = 0, one way
        for (int j = 1; j <= n; ++j) {
            cur[0].assign(1, 1.0);
            for (int i = 1; i <= m; ++i) {
                std::vector<double>& c = cur[static_cast<std::size_t>(i)];
                c.assign(static_cast<std::size_t>(i * j + 1), 0.0);
                // Largest element from a: it beats all j of b (adds j); from b: adds nothing.
                const std::vector<double>& fromA = cur[static_cast<std::size_t>(i - 1)];
                const std::vector<double>& fromB = prev[static_cast<std::size_t>(i)];
                for (std::size_t k = 0; k < fromA.size(); ++k) c[k + static_cast<std::size_t>(j)] += fromA[k];
                for (std::size_t k = 0; k < fromB.size(); ++k) c[k] += fromB[k];
            }
            std::swap(prev, cur);
        }
        const std::vector<double>& counts = prev[static_cast<std::size_t>(m)];
        double total = 0.0;
        for (double c : counts) total += c;
        const double deviation = std::fabs(u - meanU);
        double tail = 0.0;
        for (int k = 0; k <= maxU; ++k) {
            if (std::fabs(static_cast<double>(k) - meanU) >= deviation - 1e-9)
                tail += counts[static_cast<std::size_t>(k)];
        }
        result.pValue = std::min(1.0, tail / total);
        result.exact = true;
        return result;
    }
    const double nTotal = n1 + n2;
    const double variance = n1 * n2 / 12.0 * ((nTotal + 1.0) - tieSum / (nTotal * (nTotal - 1.0)));
    if (variance <= 0.0) {
        result.pValue = 1.0;
        return result;
    }
    const double z = (std::fabs(u - meanU) - 0.5) / std::sqrt(variance);
    result.pValue = std::min(1.0, twoSidedNormal(std::max(0.0, z)));
    return result;
}

TestResult wilcoxonSignedRank(const std::vector<double>& x, double mu)
{
    TestResult result;
    std::vector<double> magnitudes;
    std::vector<bool> positive;
    for (double v : x) {
        const double d = v - mu;
        if (d == 0.0) continue;
        magnitudes.push_back(std::fabs(d));
        positive.push_back(d > 0.0);
    }
    const int n = static_cast<int>(magnitudes.size());
    result.n1 = n;
    if (n == 0) {
        result.pValue = 1.0;
        return result;
    }
    double tieSum = 0.0;
    const std::vector<double> ranks = midRanks(magnitudes, tieSum);
    double wPlus = 0.0;
    for (int i = 0; i < n; ++i)
        if (positive[static_cast<std::size_t>(i)]) wPlus += ranks[static_cast<std::size_t>(i)];
    result.statistic = wPlus;
    const double nd = static_cast<double>(n);
    const double meanW = nd * (nd + 1.0) / 4.0;
    if (tieSum == 0.0 && n <= 30) {
        // counts[s] = number of sign assignments whose positive ranks sum to s (subset sums of 1..n).
        const int maxSum = n * (n + 1) / 2;
        std::vector<double> counts(static_cast<std::size_t>(maxSum + 1), 0.0);
        counts[0] = 1.0;
        for (int r = 1; r <= n; ++r)
            for (int s = maxSum; s >= r; --s)
                counts[static_cast<std::size_t>(s)] += counts[static_cast<std::size_t>(s - r)];
        const double total = std::ldexp(1.0, n);
        const double deviation = std::fabs(wPlus - meanW);
        double tail = 0.0;
        for (int s = 0; s <= maxSum; ++s)
            if (std::fabs(static_cast<double>(s) - meanW) >= deviation - 1e-9)
                tail += counts[static_cast<std::size_t>(s)];
        result.pValue = std::min(1.0, tail / total);
        result.exact = true;
        return result;
    }
    const double variance = nd * (nd + 1.0) * (2.0 * nd + 1.0) / 24.0 - tieSum / 48.0;
    if (variance <= 0.0) {
        result.pValue = 1.0;
        return result;
    }
    const double z = (std::fabs(wPlus - meanW) - 0.5) / std::sqrt(variance);
    result.pValue = std::min(1.0, twoSidedNormal(std::max(0.0, z)));
    return result;
}

}  // namespace study
