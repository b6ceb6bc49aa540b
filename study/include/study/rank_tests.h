// study/rank_tests.h: the tests the reproduction uses (SPEC section 7): Mann-Whitney U, Wilcoxon.
#pragma once

#include <vector>

namespace study {

/// A test's outcome.
struct TestResult {
    double statistic = 0.0;  ///< U of the first sample (Mann-Whitney) or W+ (Wilcoxon)
    double pValue = 1.0;     ///< two-sided
    bool exact = false;      ///< exact permutation distribution (no ties, small samples) or normal approximation
    int n1 = 0;              ///< first sample size (Wilcoxon: non-zero differences used)
    int n2 = 0;              ///< second sample size (Wilcoxon: 0)
};

/// Two-sided Mann-Whitney U test of samples a and b. U counts pairs (a_i > b_j) plus half the ties.
/// Exact when there are no ties and n1 * n2 <= 10000; otherwise the normal approximation with tie and
/// continuity corrections.
TestResult mannWhitneyU(const std::vector<double>& a, const std::vector<double>& b);

/// Two-sided one-sample Wilcoxon signed-rank test of x against `mu`. Zero differences are dropped
/// (Wilcoxon's convention). Exact when there are no tied magnitudes and n <= 30; otherwise normal.
TestResult wilcoxonSignedRank(const std::vector<double>& x, double mu = 0.0);

}  // namespace study
