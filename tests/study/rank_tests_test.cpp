// Tests for study/rank_tests.h against values computed by hand and by the textbook tables.
#include "study/rank_tests.h"

#include <gtest/gtest.h>

namespace study {
namespace {

TEST(MannWhitneyU, CompleteSeparationOfTwoThrees)
{
    // a beats b in all 9 pairs: U = 9. Of the C(6,3) = 20 arrangements only 1 has U = 9 and 1 has U = 0,
    // so the two-sided exact p = 2 / 20 = 0.1.
    const TestResult r = mannWhitneyU({4, 5, 6}, {1, 2, 3});
    EXPECT_EQ(r.statistic, 9.0);
    EXPECT_TRUE(r.exact);
    EXPECT_NEAR(r.pValue, 0.1, 1e-12);
}

TEST(MannWhitneyU, TenAgainstTenSeparatedIsHighlySignificant)
{
    std::vector<double> a, b;
    for (int i = 0; i < 10; ++i) {
        a.push_back(10.0 + i);
        b.push_back(i);
    }
    // Exact: 2 / C(20,10) = 2 / 184756.
    const TestResult r = mannWhitneyU(a, b);
    EXPECT_EQ(r.statistic, 100.0);
    EXPECT_NEAR(r.pValue, 2.0 / 184756.0, 1e-15);
}

TEST(MannWhitneyU, InterleavedSamplesAreNotSignificant)
{
    // Ranks of a: 1, 4, 5, 8 -> U = 18 - 10 = 8 = n1 n2 / 2 exactly, p = 1.
    const TestResult r = mannWhitneyU({1, 4, 5, 8}, {2, 3, 6, 7});
    EXPECT_EQ(r.statistic, 8.0);
    EXPECT_NEAR(r.pValue, 1.0, 1e-12);
}

TEST(MannWhitneyU, TiesUseTheCorrectedNormalApproximation)
{
    const TestResult r = mannWhitneyU({0, 0, 0, 1, 1}, {0, 0, 0, 0, 0});
    EXPECT_FALSE(r.exact);
    // U = 2 * 5 (the two ones beat all) + 3 * 5 * 0.5 (ties) = 17.5.
    EXPECT_EQ(r.statistic, 17.5);
    EXPECT_GT(r.pValue, 0.1);
    EXPECT_LT(r.pValue, 0.6);
}

TEST(Wilcoxon, AllPositiveTenGivesTwoOver1024)
{
    std::vector<double> x;
    for (int i = 1; i <= 10; ++i) x.push_back(i * 0.1);
    const TestResult r = wilcoxonSignedRank(x);
    EXPECT_EQ(r.statistic, 55.0);
    EXPECT_TRUE(r.exact);
    EXPECT_NEAR(r.pValue, 2.0 / 1024.0, 1e-15);
}

TEST(Wilcoxon, SymmetricSampleIsNotSignificantAndZerosAreDropped)
{
    const TestResult r = wilcoxonSignedRank({-3, -1, 0, 1.5, 2.5});
    // Non-zero: -3, -1, 1.5, 2.5 -> ranks 4, 1, 2, 3; W+ = 5 = n(n+1)/4.
    EXPECT_EQ(r.n1, 4);
    EXPECT_EQ(r.statistic, 5.0);
    EXPECT_NEAR(r.pValue, 1.0, 1e-12);
}

TEST(Wilcoxon, SmallExactTail)
{
    // n = 5, W+ = 14 (one negative of rank 1): counts with sum >= 14 or <= 1 are {14, 15} and {0, 1}: 4 / 32.
    const TestResult r = wilcoxonSignedRank({-0.1, 0.2, 0.3, 0.4, 0.5});
    EXPECT_EQ(r.statistic, 14.0);
    EXPECT_NEAR(r.pValue, 4.0 / 32.0, 1e-12);
}

}  // namespace
}  // namespace study
