// tests/storage/generations_csv_test.cpp: generations.csv written and read back (storage/generations_csv.h).
#include "storage/generations_csv.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "storage/atomic_file.h"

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
    // Version 1, what every job before the census wrote (and what it still writes when resumed).
    const std::string text = generationsCsv(twoStages("merging"), {stats(0, 0, 4), merged}, 1);
    EXPECT_EQ(text,
              "run,stage,stage_name,generation,best,mean,median,worst,best_mean_distance,best_right_touches,"
              "best_wrong_touches,best_collisions,non_finite,mean_connections,evaluations,seconds\n"
              "4,0,phototaxis,0,4,1.5,1.25,-2,30.125,4,1,3,2,,150,0.5\n"
              "4,1,merging,7,0.333333333333,1.5,1.25,-2,30.125,4,1,3,2,0.25;12,150,0.5\n");
}

TEST(GenerationsCsvWriter, VersionTwoAddsTheCensusEmptyWhereNotMeasured)
{
    GenerationStats avoidance = stats(1, 7, 0.5);
    avoidance.absentEquivalent = 12;
    avoidance.newLayerDriveShare = 0.125;
    GenerationStats learning = stats(1, 8, 0.5);
    learning.absentEquivalent = 30;
    learning.touchNothing = 0;
    const std::string text = generationsCsv(twoStages("new"), {stats(0, 0, 4), avoidance, learning});
    EXPECT_EQ(text,
              "run,stage,stage_name,generation,best,mean,median,worst,best_mean_distance,best_right_touches,"
              "best_wrong_touches,best_collisions,non_finite,mean_connections,evaluations,"
              "absent_equivalent,new_layer_drive_share,touch_nothing,seconds\n"
              "4,0,phototaxis,0,4,1.5,1.25,-2,30.125,4,1,3,2,,150,,,,0.5\n"
              "4,1,new,7,0.5,1.5,1.25,-2,30.125,4,1,3,2,,150,12,0.125,,0.5\n"
              "4,1,new,8,0.5,1.5,1.25,-2,30.125,4,1,3,2,,150,30,,0,0.5\n");
    EXPECT_EQ(generationsCsvHeader(), generationsCsvHeader(kGenerationsCsvVersion));
    EXPECT_EQ(generationsCsvHeaderVersion(generationsCsvHeader(1)), 1);
    EXPECT_EQ(generationsCsvHeaderVersion(generationsCsvHeader(2)), 2);
    EXPECT_EQ(generationsCsvHeaderVersion("run,stage"), 0);
    // Read back: the census where measured, -1 / NaN where not.
    const std::vector<GenerationRow> rows = parseGenerationsCsv(text, "g.csv");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].absentEquivalent, -1);
    EXPECT_TRUE(std::isnan(rows[0].newLayerDriveShare));
    EXPECT_EQ(rows[0].touchNothing, -1);
    EXPECT_EQ(rows[1].absentEquivalent, 12);
    EXPECT_EQ(rows[1].newLayerDriveShare, 0.125);
    EXPECT_EQ(rows[2].touchNothing, 0);
    // A version 1 file reads as before, with no census.
    const std::vector<GenerationRow> old =
        parseGenerationsCsv(generationsCsv(twoStages("new"), {avoidance}, 1), "o.csv");
    ASSERT_EQ(old.size(), 1u);
    EXPECT_EQ(old[0].best, 0.5);
    EXPECT_EQ(old[0].absentEquivalent, -1);
    EXPECT_THROW(parseGenerationsCsv(
                     generationsCsvHeader() + "\n" + "4,0,p,0,4,1.5,1.25,-2,30.125,4,1,3,2,,150,-3,,,0.5\n", "g.csv"),
                 common::Error);
}

TEST(GenerationsCsvPrefix, EitherVersionsHeaderIsContinuedInItsVersion)
{
    const ExperimentConfig experiment = twoStages("avoidance");
    for (const int version : {1, 2}) {
        const std::string header = generationsCsvHeader(version) + "\n";
        const std::string row = generationsCsvRow(experiment, stats(0, 0, 1), version) + "\n";
        int seen = 0;
        EXPECT_EQ(generationsCsvPrefix(header + row + row, 1, "g.csv", &seen), header.size() + row.size());
        EXPECT_EQ(seen, version);
        const std::string path = (std::filesystem::temp_directory_path() /
                                  ("le-generations-csv-v" + std::to_string(version) + "-" + std::to_string(getpid())))
                                     .string();
        writeFileAtomic(path, header + row);
        seen = 0;
        EXPECT_EQ(generationsCsvFilePrefix(path, 1, &seen), header.size() + row.size());
        EXPECT_EQ(seen, version);
        std::filesystem::remove(path);
    }
    // The first version's header with a column more or less is no version's.
    EXPECT_THROW(generationsCsvPrefix(generationsCsvHeader(1) + ",x\n", 0, "g.csv"), common::Error);
    EXPECT_THROW(generationsCsvPrefix(generationsCsvHeader(2) + ",\n", 0, "g.csv"), common::Error);
}

TEST(GenerationsCsvPrefix, EndsAfterTheHeaderAndTheGivenRowsCountingOnlyCompleteOnes)
{
    // A stage name with a line break and quotes: the break inside quotes does not end a row.
    const ExperimentConfig experiment = twoStages("two\nlines \"quoted\"");
    const std::string header = generationsCsvHeader() + "\n";
    const std::string row0 = generationsCsvRow(experiment, stats(0, 0, 1)) + "\n";
    const std::string row1 = generationsCsvRow(experiment, stats(1, 0, 2)) + "\n";
    const std::string row2 = generationsCsvRow(experiment, stats(1, 1, 3)) + "\n";
    const std::string text = header + row0 + row1 + row2 + row2.substr(0, 20);  // and part of a fourth
    EXPECT_EQ(generationsCsvPrefix(text, 0, "g.csv"), header.size());
    EXPECT_EQ(generationsCsvPrefix(text, 2, "g.csv"), header.size() + row0.size() + row1.size());
    EXPECT_EQ(generationsCsvPrefix(text, 3, "g.csv"), text.size() - 20);
    try {
        generationsCsvPrefix(text, 4, "g.csv");
        ADD_FAILURE() << "a partial row counted";
    } catch (const common::Error& e) {
        EXPECT_STREQ(e.what(), "g.csv: holds 3 complete rows, expected at least 4");
    }
    EXPECT_THROW(generationsCsvPrefix("run,stage\n" + row0, 1, "g.csv"), common::Error);
    EXPECT_THROW(generationsCsvPrefix("", 0, "g.csv"), common::Error);
}

TEST(GenerationsCsvPrefix, AFileIsReadInPiecesWithTheSameResult)
{
    // Over 64 KiB, so the rows run across the reader's pieces.
    const ExperimentConfig experiment = twoStages("with \"quotes\"\nand a break");
    std::vector<GenerationStats> rows;
    for (int g = 0; g < 1200; ++g) rows.push_back(stats(1, g, g / 7.0));
    const std::string text = generationsCsv(experiment, rows) + "4,1,partial";
    ASSERT_GT(text.size(), 65536u * 1.5);
    const std::string path =
        (std::filesystem::temp_directory_path() / ("le-generations-csv-" + std::to_string(getpid()))).string();
    writeFileAtomic(path, text);
    for (const std::int64_t n : {0, 1, 500, 1199, 1200})
        EXPECT_EQ(generationsCsvFilePrefix(path, n), generationsCsvPrefix(text, n, path)) << n << " rows";
    EXPECT_THROW(generationsCsvFilePrefix(path, 1201), common::Error);
    std::filesystem::remove(path);
    EXPECT_THROW(generationsCsvFilePrefix(path, 0), common::Error);
}

TEST(GenerationsCsvWriter, AStageNameIsQuotedOnlyWhenItNeedsIt)
{
    EXPECT_EQ(generationsCsvRow(twoStages("a, \"b\""), stats(1, 0, 1), 1),
              "4,1,\"a, \"\"b\"\"\",0,1,1.5,1.25,-2,30.125,4,1,3,2,,150,0.5");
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

// The reader's message for ROWS under a minimal header, or "no error".
std::string readerMessage(const std::string& rows)
{
    try {
        parseGenerationsCsv("run,stage,generation,best,mean,worst,mean_connections\n" + rows, "g.csv");
    } catch (const common::Error& e) {
        return e.what();
    }
    return "no error";
}

TEST(GenerationsCsvReader, BadRowsNameTheFileLineAndColumn)
{
    EXPECT_EQ(readerMessage("0,0,0,1,1,1,\n\n0,0,1.5,1,1,1,\n"), "g.csv:4 generation: expected an integer, got '1.5'");
    EXPECT_EQ(readerMessage("0,0,0,1,1,1\n"), "g.csv:2: expected 7 fields, got 6");
    EXPECT_EQ(readerMessage("0,0,0,1,inf,1,0.5;\n"), "g.csv:2 mean_connections: expected a number, got ''");
    EXPECT_EQ(readerMessage("0,0,0,1,1,x,\n"), "g.csv:2 worst: expected a number, got 'x'");
}

TEST(GenerationsCsvReader, IndicesOutsideWhatAJobWritesAreRefusedBeforeTheyAreCast)
{
    // Before, any integer up to 1e9 in magnitude was taken: a stage of -3 or 999999999 went on to name a figure
    // panel and its .dat file, a generation of 1e9 set the plot's axis.
    EXPECT_EQ(readerMessage("0,-3,0,1,1,1,\n"), "g.csv:2 stage: expected 0..999, got '-3'");
    EXPECT_EQ(readerMessage("0,999999999,0,1,1,1,\n"), "g.csv:2 stage: expected 0..999, got '999999999'");
    EXPECT_EQ(readerMessage("0,0,1e9,1,1,1,\n"), "g.csv:2 generation: expected 0..999999, got '1e9'");
    EXPECT_EQ(readerMessage("1e300,0,0,1,1,1,\n"), "g.csv:2 run: expected 0..99999, got '1e300'");
    EXPECT_EQ(readerMessage("0,0,inf,1,1,1,\n"), "g.csv:2 generation: expected 0..999999, got 'inf'");
    EXPECT_EQ(readerMessage("0,0,nan,1,1,1,\n"), "g.csv:2 generation: expected an integer, got 'nan'");
    EXPECT_EQ(readerMessage("99999,999,999999,1,1,1,\n"), "no error");
}

}  // namespace
}  // namespace storage
