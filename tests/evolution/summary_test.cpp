// Tests for evolution/summary.h against values computed by hand.
#include "evolution/summary.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace evolution {
namespace {

TEST(Summarize, QuartilesInterpolate)
{
    const Summary s = summarize({4, 1, 3, 2, 5});
    EXPECT_EQ(s.mean, 3.0);
    EXPECT_EQ(s.median, 3.0);
    EXPECT_EQ(s.q1, 2.0);
    EXPECT_EQ(s.q3, 4.0);
    EXPECT_EQ(s.min, 1.0);
    EXPECT_EQ(s.max, 5.0);
    const Summary even = summarize({1, 2, 3, 4});
    EXPECT_EQ(even.median, 2.5);
    EXPECT_EQ(even.q1, 1.75);
}

TEST(SummarizeFinite, DropsNanAndInfinitiesAndCountsTheRest)
{
    const double nan = std::nan("");
    const double inf = std::numeric_limits<double>::infinity();
    const Summary s = summarizeFinite({4, nan, 1, inf, 3, -inf, 2, 5});
    EXPECT_EQ(s.n, 5);
    EXPECT_EQ(s.mean, 3.0);
    EXPECT_EQ(s.q1, 2.0);
    EXPECT_EQ(s.q3, 4.0);
    EXPECT_EQ(s.min, 1.0);
    EXPECT_EQ(s.max, 5.0);
    EXPECT_EQ(iqr(s), 2.0);
    EXPECT_EQ(iqr(summarize({1, 2, 3, 4})), 1.5);  // 3.25 - 1.75
    const Summary none = summarizeFinite({nan, inf});
    EXPECT_EQ(none.n, 0);
    EXPECT_TRUE(std::isnan(none.mean));
    EXPECT_TRUE(std::isnan(none.median));
    EXPECT_TRUE(std::isnan(iqr(none)));
}

}  // namespace
}  // namespace evolution
