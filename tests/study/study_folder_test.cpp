// tests/study/study_folder_test.cpp: reading run folders back (study/study_folder.h).
#include "study/study_folder.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/error.h"

namespace {

TEST(GenerationsCsv, ParsesTheColumnsTheAnalysisUses)
{
    const std::string text =
        "run,stage,stage_name,generation,best,mean,median,worst,best_mean_distance,best_right_touches,"
        "best_wrong_touches,best_collisions,non_finite,mean_connections,evaluations,seconds\n"
        "0,3,merging,0,4,1.5,1,-2,30,4,0,3,0,0;0,150,0.5\n"
        "0,3,merging,1,5,nan,1,-2,30,5,0,3,0,0.25;1.5,300,0.5\n";
    const std::vector<storage::GenerationRow> rows = storage::parseGenerationsCsv(text, "g.csv");
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[1].stage, 3);
    EXPECT_EQ(rows[1].generation, 1);
    EXPECT_EQ(rows[1].best, 5.0);
    EXPECT_TRUE(std::isnan(rows[1].mean));
    EXPECT_EQ(rows[1].worst, -2.0);
    EXPECT_EQ(rows[1].meanConnections, (std::vector<double>{0.25, 1.5}));
}

TEST(GenerationsCsv, ABadRowNamesTheFileAndLine)
{
    const std::string text = "run,stage,generation,best,mean,worst,mean_connections\n0,0,0,1,1,1,\n0,0,1,x,1,1,\n";
    try {
        storage::parseGenerationsCsv(text, "g.csv");
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("g.csv:3 best"), std::string::npos) << e.what();
    }
    EXPECT_THROW(storage::parseGenerationsCsv("run,stage\n", "h.csv"), common::Error);  // missing columns
}

TEST(StudyFolder, SecondsBetweenIsoStamps)
{
    EXPECT_EQ(study::secondsBetween("2026-12-31T23:59:00Z", "2027-01-01T00:01:30Z"), 150.0);
    EXPECT_THROW(study::secondsBetween("yesterday", "2027-01-01T00:01:30Z"), common::Error);
}

} // namespace
