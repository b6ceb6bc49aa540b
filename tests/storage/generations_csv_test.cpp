// tests/storage/generations_csv_test.cpp: generations.csv written and read back (storage/generations_csv.h).
#include "storage/generations_csv.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/error.h"

namespace storage {
namespace {

using namespace evolution;

ExperimentConfig twoStages(const std::string& secondName)
{
    ExperimentConfig experiment;
    experiment.stages.resize(2);
    experiment.stages[0].name = "phototaxis";
    experiment.stages[1].name = secondName;
    return experiment;
}

GenerationStats stats(int stage, int generation, double best)
{
    GenerationStats s;
    s.run = 4;
    s.stage = stage;
    s.generation = generation;
    s.best = best;
    s.mean = 1.5;
    s.median = 1.25;
    s.worst = -2.0;
    s.bestMeanDistance = 30.125;
    s.bestRightTouches = 4;
    s.bestWrongTouches = 1;
    s.bestCollisions = 3;
    s.nonFinite = 2;
    s.evaluations = 150;
    s.seconds = 0.5;
    return s;
}

TEST(GenerationsCsvWriter, RowsAreByteForByteTheFormat)
{
    GenerationStats merged = stats(1, 7, 1.0 / 3.0);
    merged.meanConnections = {0.25, 12};
    const std::string text = generationsCsv(twoStages("merging"), {stats(0, 0, 4), merged});
    EXPECT_EQ(text,
              "run,stage,stage_name,generation,best,mean,median,worst,best_mean_distance,best_right_touches,"
              "best_wrong_touches,best_collisions,non_finite,mean_connections,evaluations,seconds\n"
              "4,0,phototaxis,0,4,1.5,1.25,-2,30.125,4,1,3,2,,150,0.5\n"
              "4,1,merging,7,0.333333333333,1.5,1.25,-2,30.125,4,1,3,2,0.25;12,150,0.5\n");
}

TEST(GenerationsCsvWriter, AStageNameIsQuotedOnlyWhenItNeedsIt)
{
    EXPECT_EQ(generationsCsvRow(twoStages("a, \"b\""), stats(1, 0, 1)), "4,1,\"a, \"\"b\"\"\",0,1,1.5,1.25,-2,30.125,4,1,3,2,,150,0.5");
    EXPECT_EQ(generationsCsvRow(twoStages("x"), stats(5, 0, 1)).substr(0, 6), "4,5,,0");  // unknown stage: no name
}

TEST(GenerationsCsvRoundTrip, TheReaderGetsBackWhatTheWriterWrote)
{
    const double inf = std::numeric_limits<double>::infinity();
    GenerationStats a = stats(0, 0, inf);
    a.mean = std::numeric_limits<double>::quiet_NaN();
    a.worst = -inf;
    GenerationStats b = stats(1, 3, -0.1);
    b.meanConnections = {0.5, 1.0 / 7.0, 3};
    for (const std::string name : {"merging", "photo, free", "say \"hi\"", "two\nlines"}) {
        const std::vector<GenerationRow> rows = parseGenerationsCsv(generationsCsv(twoStages(name), {a, b}), "g.csv");
        ASSERT_EQ(rows.size(), 2u) << name;
        EXPECT_EQ(rows[0].run, 4);
        EXPECT_EQ(rows[0].stageName, "phototaxis");
        EXPECT_EQ(rows[0].best, inf);
        EXPECT_TRUE(std::isnan(rows[0].mean));
        EXPECT_EQ(rows[0].worst, -inf);
        EXPECT_TRUE(rows[0].meanConnections.empty());
        EXPECT_EQ(rows[1].stage, 1);
        EXPECT_EQ(rows[1].stageName, name);
        EXPECT_EQ(rows[1].generation, 3);
        EXPECT_EQ(rows[1].best, -0.1);
        EXPECT_EQ(rows[1].mean, 1.5);
        EXPECT_EQ(rows[1].worst, -2.0);
        EXPECT_EQ(rows[1].meanConnections, (std::vector<double>{0.5, 0.142857142857, 3}));  // %.12g
    }
}

TEST(GenerationsCsvReader, StageNameIsOptionalOtherColumnsAreNot)
{
    const std::vector<GenerationRow> rows =
        parseGenerationsCsv("run,stage,generation,best,mean,worst,mean_connections\n1,2,3,4,5,6,\n", "g.csv");
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].stageName, "");
    EXPECT_EQ(rows[0].generation, 3);
    EXPECT_EQ(rows[0].worst, 6.0);
    try {
        parseGenerationsCsv("run,stage,generation,best,mean,mean_connections\n", "g.csv");
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()), "g.csv: header has no column 'worst'");
    }
    EXPECT_THROW(parseGenerationsCsv("", "g.csv"), common::Error);
}

TEST(GenerationsCsvReader, BadRowsNameTheFileLineAndColumn)
{
    const std::string header = "run,stage,generation,best,mean,worst,mean_connections\n";
    const auto message = [&](const std::string& rows) {
        try {
            parseGenerationsCsv(header + rows, "g.csv");
        } catch (const common::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message("0,0,0,1,1,1,\n\n0,0,1.5,1,1,1,\n"), "g.csv:4 generation: expected an integer, got '1.5'");
    EXPECT_EQ(message("0,0,0,1,1,1\n"), "g.csv:2: expected 7 fields, got 6");
    EXPECT_EQ(message("0,0,0,1,inf,1,0.5;\n"), "g.csv:2 mean_connections: expected a number, got ''");
    EXPECT_EQ(message("0,0,0,1,1,x,\n"), "g.csv:2 worst: expected a number, got 'x'");
}

TEST(GenerationsCsvReader, IndicesOutsideWhatAJobWritesAreRefusedBeforeTheyAreCast)
{
    // Before, any integer up to 1e9 in magnitude was taken: a stage of -3 or 999999999 went on to name a figure
    // panel and its .dat file, a generation of 1e9 set the plot's axis.
    const std::string header = "run,stage,generation,best,mean,worst,mean_connections\n";
    const auto message = [&](const std::string& rows) {
        try {
            parseGenerationsCsv(header + rows, "g.csv");
        } catch (const common::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message("0,-3,0,1,1,1,\n"), "g.csv:2 stage: expected 0..999, got '-3'");
    EXPECT_EQ(message("0,999999999,0,1,1,1,\n"), "g.csv:2 stage: expected 0..999, got '999999999'");
    EXPECT_EQ(message("0,0,1e9,1,1,1,\n"), "g.csv:2 generation: expected 0..999999, got '1e9'");
    EXPECT_EQ(message("1e300,0,0,1,1,1,\n"), "g.csv:2 run: expected 0..99999, got '1e300'");
    EXPECT_EQ(message("0,0,inf,1,1,1,\n"), "g.csv:2 generation: expected 0..999999, got 'inf'");
    EXPECT_EQ(message("0,0,nan,1,1,1,\n"), "g.csv:2 generation: expected an integer, got 'nan'");
    EXPECT_EQ(message("99999,999,999999,1,1,1,\n"), "no error");
}

} // namespace
} // namespace storage
