// tests/report/page_test.cpp: the report page's data (replays as exact re-runs, the comparison) and its HTML
// (self-contained, the data cannot break out of its script), and the report app's bad-input lines.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "common/error.h"
#include "controller/layered_controller.h"
#include "evolution/reference_controllers.h"
#include "evolution/trace.h"
#include "report/page.h"
#include "report/replay_data.h"
#include "support/process.h"

namespace {

namespace fs = std::filesystem;

std::size_t count(const std::string& text, const std::string& what)
{
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

const fs::path kStudy = fs::path(ASSETS_DIR) / ".." / "docs" / "reproduction" / "data" / "main";

TEST(ReportHtml, IsSelfContainedWithAPolicyThatForbidsTheNetwork)
{
    const std::string html = report::reportHtml({{"title", "t"}, {"folders", nlohmann::json::array()}, {"replays", nlohmann::json::array()}});
    EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
    EXPECT_NE(html.find("content=\"default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:\""),
              std::string::npos);
    EXPECT_EQ(html.find("src=\"http"), std::string::npos);
    EXPECT_EQ(html.find("href=\"http"), std::string::npos);
    EXPECT_NE(html.find("id=\"le-data\""), std::string::npos);
}

TEST(ReportHtml, TheDataCannotCloseItsScript)
{
    const std::string html = report::reportHtml(
        {{"title", "</script><script>alert(1)</script>"}, {"folders", nlohmann::json::array()}, {"replays", nlohmann::json::array()}});
    EXPECT_EQ(count(html, "</script>"), 2u);  // the data's and the viewer's own
    EXPECT_NE(html.find("\\u003c/script>"), std::string::npos);
    EXPECT_NE(html.find("<title>&lt;/script&gt;"), std::string::npos);
}

TEST(ReplayJson, RecordsEveryStepOfALearningTrial)
{
    const evolution::ReferenceController learner = evolution::referenceController("learner");
    evolution::TrialContext context;
    context.task = evolution::defaultTask(evolution::TaskKind::Learning, 10);
    const controller::Controller ctrl = controller::Controller::build(learner.layout, learner.genome);
    evolution::TraceRecorder recorder(ctrl);
    const evolution::TrialResult result = evolution::runTrial(ctrl, context, 7, &recorder);
    const nlohmann::json r = report::replayJson(recorder.recording(), ctrl, {"x", 0, 0, 0, 7, result.fitness});
    ASSERT_EQ(r["steps"], 400);
    for (const char* key : {"x", "y", "heading", "left", "right", "driving", "collided"}) EXPECT_EQ(r[key].size(), 400u) << key;
    ASSERT_EQ(r["ext"].size(), 9u);
    EXPECT_EQ(r["ext"][0].size(), 400u);
    ASSERT_EQ(r["layers"].size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
        const nlohmann::json& L = r["layers"][k];
        EXPECT_EQ(L["units"]["input"].size(), L["inputs"].get<std::size_t>());
        EXPECT_EQ(L["units"]["output"].size(), L["outputs"].get<std::size_t>());
        EXPECT_EQ(L["units"]["hidden"].size(), L["hidden"].get<std::size_t>());
        EXPECT_EQ(L["plastic"].size(), controller::plasticSynapseOffsets(ctrl.networks()[k], 0).size() +
                                           controller::plasticSynapseOffsets(ctrl.networks()[k], 1).size());
    }
    EXPECT_FALSE(r["layers"][2]["plastic"].empty());  // the latch is hybrid
    int touches = 0;
    for (const nlohmann::json& e : r["events"]) touches += e[1] != "c";
    EXPECT_EQ(touches, result.rightTouches + result.wrongTouches);
    EXPECT_EQ(r["seed"], "7");  // a string: JavaScript numbers cannot hold 64-bit seeds
    // Positions in 1/100 cm: the last pose within rounding of the recording.
    const evolution::TraceStep& last = recorder.recording().steps.back();
    EXPECT_NEAR(r["x"].back().get<double>() / report::kPoseScale, last.pose.x, 0.006);
}

TEST(ReportData, ReplaysAreExactReRunsOfTheSavedControllers)
{
    report::ReportOptions options;
    options.trialsPerRun = 1;
    options.referenceTrials = 0;
    const nlohmann::json data = report::reportData({(kStudy / "merging").string()}, options);  // the one with controller files
    ASSERT_EQ(data["folders"].size(), 1u);
    ASSERT_EQ(data["replays"].size(), 10u);
    for (const nlohmann::json& replay : data["replays"]) EXPECT_TRUE(replay["reproduced"].get<bool>()) << replay["label"];
    EXPECT_TRUE(data["comparison"].is_null());
    const nlohmann::json& stage = data["folders"][0]["stages"][0];
    EXPECT_EQ(stage["curves"]["best"]["mean"].size(), 100u);
    EXPECT_TRUE(stage["lines"].empty());
}

TEST(ReportData, ComparesFoldersWithRankTests)
{
    report::ReportOptions options;
    options.trialsPerRun = 0;
    options.referenceTrials = 10;
    const nlohmann::json data = report::reportData(
        {(kStudy / "monolithic").string(), (kStudy / "monolithic-biased").string()}, options);
    ASSERT_TRUE(data["comparison"].is_object());
    bool sawBest = false;
    for (const nlohmann::json& row : data["comparison"]["rows"]) {
        ASSERT_EQ(row["folders"].size(), 2u);
        EXPECT_FALSE(row["folders"][0].contains("p"));  // the first folder is the baseline
        if (row["metric"] == "best_fitness") {
            sawBest = true;
            const double p = row["folders"][1]["p"].get<double>();
            EXPECT_GT(p, 0.0);
            EXPECT_LE(p, 1.0);
        }
    }
    EXPECT_TRUE(sawBest);
    EXPECT_EQ(data["folders"][0]["stages"][0]["lines"].size(), 2u);  // chance and ceiling
}

TEST(ReportData, AFolderThatIsNotAJobIsNamed)
{
    try {
        report::reportData({"/nonexistent/folder"}, {});
        FAIL() << "no error";
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/folder"), std::string::npos) << e.what();
    }
}

// ---- the app ------------------------------------------------------------------------------------

testing_support::ProcessResult report(const std::string& args)
{
    const fs::path dir = testing_support::freshFolder(TEST_SCRATCH, "app");
    return testing_support::runShell(dir, std::string(REPORT_BIN) + " " + args);
}

void expectBadInput(const testing_support::ProcessResult& r, const std::string& named)
{
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(testing_support::lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
    EXPECT_EQ(r.err.rfind("report: ", 0), 0u) << r.err;
}

TEST(ReportApp, BadInputGetsOneLineNamingTheCulprit)
{
    expectBadInput(report(""), "at least one evolve output folder");
    expectBadInput(report("missing-folder"), "missing-folder");
    expectBadInput(report("--bogus ."), "bogus");
    expectBadInput(report(". --trials -1"), "--trials");
    expectBadInput(report(". --threads 0"), "--threads");
    expectBadInput(report("."), "manifest.json");  // a folder, but not an evolve job
    const std::string job = "'" + (kStudy / "merging").string() + "' --trials 0 --reference-trials 0";
    expectBadInput(report(job + " --reference nobody"), "nobody");
    expectBadInput(report(job + " --controller missing.json"), "missing.json");
}

TEST(ReportApp, WritesTheFileItNames)
{
    const fs::path dir = testing_support::freshFolder(TEST_SCRATCH, "writes");
    const testing_support::ProcessResult r = testing_support::runShell(
        dir, std::string(REPORT_BIN) + " '" + (kStudy / "modularised").string() + "' --trials 0 --reference-trials 0 -o page.html");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("page.html"), std::string::npos);
    EXPECT_TRUE(fs::exists(dir / "page.html"));
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

} // namespace
