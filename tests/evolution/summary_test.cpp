// Tests for evolution/summary.h against values computed by hand.
#include "evolution/summary.h"

#include <cmath>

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

} // namespace
} // namespace evolution
