// study/comparisons.h: the paper's claims as rank tests (study/rank_tests.h) with an expected outcome.
#pragma once

#include <string>
#include <vector>

#include "evolution/summary.h"
#include "study/rank_tests.h"

namespace study {

/// What the paper claims about a comparison.
enum class Expectation {
    Greater,       ///< a is significantly above b (p < alpha, median a > median b)
    Less,          ///< a is significantly below b
    NotDifferent,  ///< no significant difference (p >= alpha)
    NotGreater,    ///< a is not significantly above b
};
/// "a > b", "a < b", "a = b", "a not > b".
const char* toString(Expectation expectation);

/// One of the paper's comparisons, measured.
struct Comparison {
    std::string id;       ///< e.g. "E5.3 vs E1"
    std::string claim;    ///< the paper's claim, in words
    std::string measure;  ///< what a and b are
    std::string test;     ///< "Mann-Whitney U", "Wilcoxon signed-rank, paired", "Wilcoxon signed-rank vs 0"
    Expectation expectation = Expectation::Greater;
    evolution::Summary a;
    evolution::Summary b;  ///< n = 0 for a one-sample test
    double mu = 0.0;       ///< the one-sample test's reference value
    TestResult result;
    bool agrees = false;  ///< the measured outcome is what the paper claims, at alpha
};

inline constexpr double kAlpha = 0.05;  ///< significance level of every comparison

/// Whether a test outcome agrees with an expectation (medians give the direction).
bool agreesWith(Expectation expectation, const TestResult& result, double medianA, double medianB);

/// Mann-Whitney U of two independent samples (runs of two experiments).
Comparison compareSamples(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                          const std::vector<double>& b, Expectation expectation);
/// Wilcoxon signed-rank of the paired differences a - b (the same runs measured two ways).
/// Throws common::Error if the sizes differ.
Comparison comparePaired(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                         const std::vector<double>& b, Expectation expectation);
/// One-sample Wilcoxon signed-rank of a against mu.
Comparison compareToValue(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                          double mu, Expectation expectation);

}  // namespace study
