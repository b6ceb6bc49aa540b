// study/src/comparisons.cpp: the paper's comparisons as rank tests with an expected outcome.
#include "study/comparisons.h"

#include "common/error.h"

namespace study {

using evolution::summarize;

const char* toString(Expectation expectation)
{
    switch (expectation) {
    case Expectation::Greater: return "a > b";
    case Expectation::Less: return "a < b";
    case Expectation::NotDifferent: return "a = b";
    case Expectation::NotGreater: return "a not > b";
    }
    return "?";
}

bool agreesWith(Expectation expectation, const TestResult& result, double medianA, double medianB)
{
    const bool significant = result.pValue < kAlpha;
    switch (expectation) {
    case Expectation::Greater: return significant && medianA > medianB;
    case Expectation::Less: return significant && medianA < medianB;
    case Expectation::NotDifferent: return !significant;
    case Expectation::NotGreater: return !(significant && medianA > medianB);
    }
    return false;
}

namespace {

Comparison makeComparison(std::string id, std::string claim, std::string measure, std::string test,
                          Expectation expectation)
{
    Comparison c;
    c.id = std::move(id);
    c.claim = std::move(claim);
    c.measure = std::move(measure);
    c.test = std::move(test);
    c.expectation = expectation;
    return c;
}

}  // namespace

Comparison compareSamples(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                          const std::vector<double>& b, Expectation expectation)
{
    Comparison c = makeComparison(std::move(id), std::move(claim), std::move(measure), "Mann-Whitney U", expectation);
    c.a = summarize(a);
    c.b = summarize(b);
    c.result = mannWhitneyU(a, b);
    c.agrees = agreesWith(expectation, c.result, c.a.median, c.b.median);
    return c;
}

Comparison comparePaired(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                         const std::vector<double>& b, Expectation expectation)
{
    if (a.size() != b.size())
        throw common::Error(id + ": paired samples of different sizes (" + std::to_string(a.size()) + " and " +
                            std::to_string(b.size()) + ")");
    Comparison c = makeComparison(std::move(id), std::move(claim), std::move(measure), "Wilcoxon signed-rank, paired",
                                  expectation);
    c.a = summarize(a);
    c.b = summarize(b);
    std::vector<double> differences;
    for (std::size_t i = 0; i < a.size(); ++i) differences.push_back(a[i] - b[i]);
    c.result = wilcoxonSignedRank(differences, 0.0);
    // The direction of a paired test is the median difference's sign.
    const double medianDifference = summarize(differences).median;
    c.agrees = agreesWith(expectation, c.result, medianDifference, 0.0);
    return c;
}

Comparison compareToValue(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                          double mu, Expectation expectation)
{
    Comparison c = makeComparison(std::move(id), std::move(claim), std::move(measure), "Wilcoxon signed-rank vs value",
                                  expectation);
    c.a = summarize(a);
    c.mu = mu;
    c.result = wilcoxonSignedRank(a, mu);
    c.agrees = agreesWith(expectation, c.result, c.a.median, mu);
    return c;
}

}  // namespace study
