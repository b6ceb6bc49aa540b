// tests/study/comparisons_test.cpp: the paper's comparisons as rank tests (study/comparisons.h).
#include "study/comparisons.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace {

using study::Comparison;
using study::Expectation;

TEST(Comparisons, AgreementFollowsTheExpectation)
{
    study::TestResult significant;
    significant.pValue = 0.01;
    study::TestResult not_significant;
    not_significant.pValue = 0.2;
    EXPECT_TRUE(study::agreesWith(Expectation::Greater, significant, 2.0, 1.0));
    EXPECT_FALSE(study::agreesWith(Expectation::Greater, significant, 1.0, 2.0));
    EXPECT_FALSE(study::agreesWith(Expectation::Greater, not_significant, 2.0, 1.0));
    EXPECT_TRUE(study::agreesWith(Expectation::Less, significant, 1.0, 2.0));
    EXPECT_TRUE(study::agreesWith(Expectation::NotDifferent, not_significant, 2.0, 1.0));
    EXPECT_FALSE(study::agreesWith(Expectation::NotDifferent, significant, 2.0, 1.0));
    EXPECT_TRUE(study::agreesWith(Expectation::NotGreater, significant, 1.0, 2.0));
    EXPECT_FALSE(study::agreesWith(Expectation::NotGreater, significant, 2.0, 1.0));
}

TEST(Comparisons, ComparisonsRunTheRightTest)
{
    const std::vector<double> high{10, 11, 12, 13, 14, 15, 16, 17, 18, 19};
    const std::vector<double> low{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    const Comparison mw = study::compareSamples("a vs b", "a > b", "x", high, low, Expectation::Greater);
    EXPECT_TRUE(mw.agrees);
    EXPECT_EQ(mw.result.statistic, 100.0);  // every pair a_i > b_j
    EXPECT_LT(mw.result.pValue, 0.001);
    std::vector<double> shifted = low;
    for (std::size_t i = 0; i < shifted.size(); ++i) shifted[i] += static_cast<double>(i) + 1.0;  // distinct gains
    const Comparison paired = study::comparePaired("a vs b", "a > b", "x", shifted, low, Expectation::Greater);
    EXPECT_TRUE(paired.agrees);
    EXPECT_TRUE(paired.result.exact);
    EXPECT_NEAR(paired.result.pValue, 2.0 / 1024.0, 1e-12);  // all ten differences positive, exact
    const Comparison zero = study::compareToValue("a vs 0", "= 0", "x", low, 4.5, Expectation::NotDifferent);
    EXPECT_TRUE(zero.agrees);
    EXPECT_THROW(study::comparePaired("a vs b", "", "", high, {1.0}, Expectation::Greater), common::Error);
}

}  // namespace
