// tests/storage/csv_test.cpp: CSV fields by RFC 4180 and the number format (storage/csv.h), on hand-made lines.
#include "storage/csv.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/error.h"

namespace storage {
namespace {

using Fields = std::vector<std::string>;

TEST(CsvSplit, PlainFieldsIncludingEmptyOnes)
{
    EXPECT_EQ(splitCsvLine("a,b,c", "t"), (Fields{"a", "b", "c"}));
    EXPECT_EQ(splitCsvLine("a,,b,", "t"), (Fields{"a", "", "b", ""}));
    EXPECT_EQ(splitCsvLine(",", "t"), (Fields{"", ""}));
    EXPECT_EQ(splitCsvLine("", "t"), (Fields{""}));
    EXPECT_EQ(splitCsvLine("0;0.25,x", "t"), (Fields{"0;0.25", "x"}));  // ';' is no separator
}

TEST(CsvSplit, QuotedFieldsHoldCommasQuotesAndLineBreaks)
{
    EXPECT_EQ(splitCsvLine("1,\"photo, free\",2", "t"), (Fields{"1", "photo, free", "2"}));
    EXPECT_EQ(splitCsvLine("\"say \"\"hi\"\"\",x", "t"), (Fields{"say \"hi\"", "x"}));
    EXPECT_EQ(splitCsvLine("\"two\nlines\",\"\"", "t"), (Fields{"two\nlines", ""}));
    EXPECT_EQ(splitCsvLine("a,\"\"", "t"), (Fields{"a", ""}));
}

TEST(CsvSplit, MalformedQuotingNamesTheLine)
{
    for (const char* line : {"a,\"open", "a,\"x\"y,b", "a,b\"c"}) {
        try {
            splitCsvLine(line, "f.csv:7");
            FAIL() << "expected common::Error for " << line;
        } catch (const common::Error& e) {
            EXPECT_EQ(std::string(e.what()).rfind("f.csv:7: ", 0), 0u) << e.what();
        }
    }
}

TEST(CsvField, QuotesOnlyWhatNeedsIt)
{
    EXPECT_EQ(csvField("phototaxis"), "phototaxis");
    EXPECT_EQ(csvField(""), "");
    EXPECT_EQ(csvField("a,b"), "\"a,b\"");
    EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
    EXPECT_EQ(csvField("x\ny"), "\"x\ny\"");
    EXPECT_EQ(csvField("x\ry"), "\"x\ry\"");
    for (const std::string name : {"a,b", "say \"hi\"", "\"", ",", "x\ny", "plain"})
        EXPECT_EQ(splitCsvLine(csvField(name) + ",end", "t"), (Fields{name, "end"})) << name;
}

TEST(CsvRecords, LineBreaksInsideQuotesStayInTheField)
{
    const std::vector<CsvRecord> records = readCsvRecords("h1,h2\n\n1,\"a\nb\"\r\n2,c\n", "f.csv");
    ASSERT_EQ(records.size(), 3u);
    EXPECT_EQ(records[0].line, 1);
    EXPECT_EQ(records[1].line, 3);
    EXPECT_EQ(records[1].fields, (Fields{"1", "a\nb"}));
    EXPECT_EQ(records[2].line, 5);
    EXPECT_EQ(records[2].fields, (Fields{"2", "c"}));
    EXPECT_EQ(readCsvRecords("x", "f.csv").size(), 1u);  // no final newline
    EXPECT_TRUE(readCsvRecords("", "f.csv").empty());
    EXPECT_THROW(readCsvRecords("h\n\"open\nmore\n", "f.csv"), common::Error);
}

TEST(CsvNumber, FormatsLikePercent12g)
{
    EXPECT_EQ(formatNumber(0.1), "0.1");
    EXPECT_EQ(formatNumber(1.0 / 3.0), "0.333333333333");
    EXPECT_EQ(formatNumber(150), "150");
    EXPECT_EQ(formatNumber(-2.5e-7), "-2.5e-07");
    EXPECT_EQ(formatNumber(1e20), "1e+20");
    EXPECT_EQ(formatNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
    EXPECT_EQ(formatNumber(-std::numeric_limits<double>::quiet_NaN()), "nan");
    EXPECT_EQ(formatNumber(std::numeric_limits<double>::infinity()), "inf");
    EXPECT_EQ(formatNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(CsvNumber, ParsesWhatFormatNumberWrites)
{
    for (double v : {0.0, 0.1, -3.75, 1.0 / 3.0, 1e20, -2.5e-7, 150.0, std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()})
        EXPECT_EQ(parseNumber(formatNumber(v), "t"), std::stod(formatNumber(v))) << v;
    EXPECT_EQ(parseNumber("inf", "t"), std::numeric_limits<double>::infinity());
    EXPECT_EQ(parseNumber("-inf", "t"), -std::numeric_limits<double>::infinity());
    EXPECT_TRUE(std::isnan(parseNumber("nan", "t")));
    EXPECT_EQ(parseNumber("0.333333333333", "t"), 0.333333333333);
    EXPECT_EQ(parseNumber("1e+20", "t"), 1e20);
}

TEST(CsvNumber, RejectsAnythingElseNamingWhere)
{
    for (const char* text : {"", " 1", "1 ", "x", "1x", "0x10", "infinity", "NaN", "Inf", "--1", "1,5"}) {
        try {
            parseNumber(text, "g.csv:3 best");
            FAIL() << "expected common::Error for '" << text << "'";
        } catch (const common::Error& e) {
            EXPECT_EQ(std::string(e.what()), std::string("g.csv:3 best: expected a number, got '") + text + "'");
        }
    }
}

}  // namespace
}  // namespace storage
