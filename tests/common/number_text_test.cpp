// tests/common/number_text_test.cpp: the one number formatter: each form, byte for byte as the files and messages
// that use it were written before it.
#include "common/number_text.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

TEST(NumberText, ShortestReadsBackExactly)
{
    EXPECT_EQ(common::shortestNumber(0.1), "0.1");
    EXPECT_EQ(common::shortestNumber(1.0 / 3.0), "0.3333333333333333");
    EXPECT_EQ(common::shortestNumber(1e300), "1e+300");
    EXPECT_EQ(common::shortestNumber(-0.0), "-0");
    EXPECT_EQ(common::shortestNumber(kNan), "nan");
    EXPECT_EQ(common::shortestNumber(-kNan), "nan");
    EXPECT_EQ(common::shortestNumber(kInf), "inf");
    EXPECT_EQ(common::shortestNumber(-kInf), "-inf");
    for (const double v : {0.1, 2.0 / 3.0, 123456.789, 5e-324, 1.7976931348623157e308})
        EXPECT_EQ(std::strtod(common::shortestNumber(v).c_str(), nullptr), v);  // stod refuses subnormals
}

TEST(NumberText, FixedIsPrintfsFixed)
{
    EXPECT_EQ(common::fixedNumber(0.12345, 3), "0.123");
    EXPECT_EQ(common::fixedNumber(2.5, 0), "2");  // printf rounds half to even on the binary value
    EXPECT_EQ(common::fixedNumber(-1.0, 4), "-1.0000");
    EXPECT_EQ(common::fixedNumber(1.7976931348623157e308, 1).size(), 311u);  // no truncation
    EXPECT_EQ(common::fixedNumber(kInf, 3), "inf");
    EXPECT_EQ(common::fixedOrWord(0.5, 4), "0.5000");
    EXPECT_EQ(common::fixedOrWord(kNan, 4), "nan");
    EXPECT_EQ(common::fixedOrWord(-kNan, 4), "nan");  // printf would give "-nan"
    EXPECT_EQ(common::fixedOrWord(-kInf, 4), "-inf");
}

TEST(NumberText, SignificantIsPrintfsGeneralAndADefaultStream)
{
    for (const double v : {0.00001, 0.25, 123456.7, 1e39, 100.0, -3.5e-7, kInf}) {
        std::ostringstream stream;
        stream << v;
        EXPECT_EQ(common::significantNumber(v, 6), stream.str()) << v;
    }
    EXPECT_EQ(common::significantNumber(0.1, 12), "0.1");
    EXPECT_EQ(common::significantNumber(1.0 / 3.0, 12), "0.333333333333");
    EXPECT_EQ(common::significantOrWord(kNan, 12), "nan");
    EXPECT_EQ(common::significantOrWord(-kInf, 12), "-inf");
    EXPECT_EQ(common::significantOrWord(2.0, 12), "2");
}

TEST(NumberText, ScientificIsPrintfsExponentForm)
{
    EXPECT_EQ(common::scientificNumber(0.00025, 1), "2.5e-04");
    EXPECT_EQ(common::scientificNumber(1.0e-12, 1), "1.0e-12");
}

}  // namespace
