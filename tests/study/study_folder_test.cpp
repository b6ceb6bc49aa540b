// tests/study/study_folder_test.cpp: reading run folders back (study/study_folder.h).
#include "study/study_folder.h"

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/experiment_file.h"
#include "storage/job.h"
#include "storage/manifest.h"
#include "storage/summary_file.h"
#include "support/tiny_layered.h"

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

namespace fs = std::filesystem;

// A finished one-run job as evolve leaves it before its figures and report: runs, summary.json, the manifest's
// end time.
fs::path finishedJob(const std::string& name)
{
    const fs::path dir = fs::temp_directory_path() / ("le-study-folder-test-" + std::to_string(getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    const evolution::ExperimentConfig experiment = testing_support::tinyLayered("tiny-folder",
                                                                                {.seed = 5,
                                                                                 .runs = 1,
                                                                                 .population = 4,
                                                                                 .trials = 1,
                                                                                 .generations = 1,
                                                                                 .steps = 10,
                                                                                 .learningSteps = 10,
                                                                                 .retestTrials = 1});
    std::vector<evolution::RunState> states = storage::loadOrStartRuns(experiment, {}, dir.string());
    EXPECT_TRUE(storage::runJob(experiment, dir.string(), states, {}));
    storage::writeSummary(dir.string(), experiment, states);
    storage::Manifest manifest;
    manifest.experiment = storage::toJson(experiment);
    manifest.runSeeds = {states[0].seed};
    manifest.version = "test";
    manifest.gitCommit = "unknown";
    manifest.startTime = "2026-12-25T00:00:00Z";
    manifest.endTime = "2026-12-25T00:01:00Z";
    storage::saveManifest(dir.string(), manifest);
    return dir;
}

TEST(StudyFolder, AFolderIsCompleteWithItsReportAndFiguresAndSaysWhatItLacks)
{
    const fs::path dir = finishedJob("complete");
    const std::string d = dir.string();
    EXPECT_EQ(study::unfinishedJob(d), "");
    EXPECT_TRUE(study::studyFolderComplete(d));
    // Stopped after summary.json and the end time, before the figures and the report.
    EXPECT_EQ(study::unfinishedFolder(d, true),
              d + ": no figures/ (the job stopped before its figures; plot " + d + " draws them)");
    EXPECT_EQ(study::unfinishedFolder(d, false),
              d + ": no report.html (the job stopped before its report; evolve --resume " + d + " writes it)");
    fs::create_directories(dir / "figures");
    EXPECT_EQ(study::unfinishedFolder(d, true).find(": no report.html"), d.size()) << study::unfinishedFolder(d, true);
    storage::writeFileAtomic((dir / "report.html").string(), "<!DOCTYPE html>\n");
    EXPECT_EQ(study::unfinishedFolder(d, true), "");
    EXPECT_EQ(study::unfinishedFolder(d, false), "");
    // No end time: the job itself is unfinished, whatever else is there.
    storage::Manifest manifest = storage::loadManifest(d);
    manifest.endTime.clear();
    storage::saveManifest(d, manifest);
    EXPECT_EQ(study::unfinishedFolder(d, true), d + ": the job has not finished (manifest.json has no end time)");
    EXPECT_FALSE(study::studyFolderComplete(d));
    fs::remove_all(dir);
}

TEST(StudyFolder, ADamagedSummaryIsNamedInTheProjectsWords)
{
    const fs::path dir = finishedJob("damaged");
    const std::string summary = (dir / "summary.json").string();
    const std::string text = storage::readFile(summary);
    storage::writeFileAtomic(summary, text.substr(0, text.size() - 40));
    try {
        study::loadStudyFolder(dir.string());
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(summary + ": not valid JSON (truncated or corrupted?) at byte ", 0), 0u) << message;
        EXPECT_EQ(message.find("json.exception"), std::string::npos) << message;
    }
    EXPECT_NE(study::unfinishedJob(dir.string()).find(summary + ": not valid JSON"), std::string::npos);
    // Well-formed but not a summary: the key path and what was got.
    storage::writeFileAtomic(summary, R"({"experiment": "x", "id": "", "runs": 1, "stages": 3, "perRun": []})");
    try {
        study::loadStudyFolder(dir.string());
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()), summary + ": stages: expected a list, got 3");
    }
    fs::remove_all(dir);
}

}  // namespace
