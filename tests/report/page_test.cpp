// tests/report/page_test.cpp: the report page's data (replays as exact re-runs, the comparison) and its HTML
// (self-contained, the data cannot break out of its script), and the report app's bad-input lines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/error.h"
#include "controller/layered_controller.h"
#include "evolution/reference_controllers.h"
#include "evolution/trace.h"
#include "report/inputs.h"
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
const fs::path kCalibrated = fs::path(ASSETS_DIR) / ".." / "docs" / "reproduction" / "calibrated" / "data" / "main";

TEST(ReportHtml, IsSelfContainedWithAPolicyThatForbidsTheNetwork)
{
    const std::string html = report::reportHtml(
        {{"title", "t"}, {"folders", nlohmann::json::array()}, {"replays", nlohmann::json::array()}});
    EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
    EXPECT_NE(
        html.find(
            "content=\"default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:\""),
        std::string::npos);
    EXPECT_EQ(html.find("src=\"http"), std::string::npos);
    EXPECT_EQ(html.find("href=\"http"), std::string::npos);
    EXPECT_NE(html.find("id=\"le-data\""), std::string::npos);
}

TEST(ReportHtml, TheDataCannotCloseItsScript)
{
    const std::string html = report::reportHtml({{"title", "</script><script>alert(1)</script>"},
                                                 {"folders", nlohmann::json::array()},
                                                 {"replays", nlohmann::json::array()}});
    EXPECT_EQ(count(html, "</script>"), 3u);  // the data's, compare.js's and the viewer's own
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
    for (const char* key : {"x", "y", "heading", "left", "right", "driving", "collided"})
        EXPECT_EQ(r[key].size(), 400u) << key;
    ASSERT_EQ(r["ext"].size(), 9u);
    EXPECT_EQ(r["ext"][0].size(), 400u);
    ASSERT_EQ(r["layers"].size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
        const nlohmann::json& L = r["layers"][k];
        EXPECT_EQ(L["units"]["input"].size(), L["inputs"].get<std::size_t>());
        EXPECT_EQ(L["units"]["output"].size(), L["outputs"].get<std::size_t>());
        EXPECT_EQ(L["units"]["hidden"].size(), L["hidden"].get<std::size_t>());
        EXPECT_EQ(L["plastic"].size(),
                  controller::plasticSynapseOffsets(ctrl.networks()[k], 0).size() +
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
    const nlohmann::json data =
        report::reportData({(kStudy / "merging").string()}, options);  // the one with controller files
    ASSERT_EQ(data["folders"].size(), 1u);
    ASSERT_EQ(data["replays"].size(), 10u);
    for (const nlohmann::json& replay : data["replays"])
        EXPECT_TRUE(replay["reproduced"].get<bool>()) << replay["label"];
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
    const nlohmann::json data =
        report::reportData({(kStudy / "monolithic").string(), (kStudy / "monolithic-biased").string()}, options);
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

TEST(ReportData, MonolithicAgainstMergingComparesLearningWithLearningOnly)
{
    // E1's one stage (learning) is its stage 0; E6a's learning stage is its stage 2, after phototaxis and
    // avoidance, and its merging stage also runs the learning task under another name.
    report::ReportOptions options;
    options.trialsPerRun = 0;
    options.referenceTrials = 0;
    const nlohmann::json data =
        report::reportData({(kCalibrated / "monolithic").string(), (kCalibrated / "merging").string()}, options);
    const nlohmann::json& cmp = data["comparison"];
    ASSERT_TRUE(cmp.is_object());
    EXPECT_EQ(data["folders"][0]["label"], "monolithic (E1)");
    EXPECT_EQ(data["folders"][1]["label"], "merging (E6a)");
    EXPECT_EQ(data["title"], "Comparison: monolithic (E1) vs merging (E6a)");
    ASSERT_EQ(cmp["stages"].size(), 4u);
    EXPECT_EQ(cmp["stages"][0]["name"], "learning");
    EXPECT_EQ(cmp["stages"][0]["stageOf"], nlohmann::json::array({0, 2}));
    for (std::size_t m = 1; m < 4; ++m) EXPECT_EQ(cmp["stages"][m]["present"], 1) << cmp["stages"][m]["name"];
    int tested = 0;
    for (const nlohmann::json& row : cmp["rows"]) {
        for (const nlohmann::json& cell : row["folders"]) {
            if (!cell.contains("p")) continue;
            ++tested;
            // Every rank test is learning against learning: the control's stage 0 with E6a's stage 2.
            EXPECT_EQ(row["stageName"], "learning") << row.dump();
            EXPECT_EQ(row["task"], "learning");
            EXPECT_EQ(row["stage"], 0);
            EXPECT_EQ(cell["folder"], 1);
            EXPECT_TRUE(cell.contains("pHolm"));
            EXPECT_GE(cell["pHolm"].get<double>(), cell["p"].get<double>());
        }
        if (row["stage"] != 0) {
            EXPECT_EQ(row["folders"].size(), 1u) << "shown alone: " << row.dump();
        }
    }
    EXPECT_EQ(tested, 3);  // best fitness, final mean, the learning re-test
    EXPECT_EQ(cmp["tests"], 3);
    // The values behind the test: E6a's learning stage's best fitness, run by run.
    for (const nlohmann::json& row : cmp["rows"])
        if (row["stage"] == 0 && row["metric"] == "best_fitness") {
            EXPECT_EQ(row["folders"][1]["values"].size(), 10u);
        }
    // What differs: a stage only E6a has is one line.
    bool sawStage = false;
    for (const nlohmann::json& d : cmp["differs"][1])
        sawStage = sawStage || (d["key"] == "stages[phototaxis]" && d["to"] == "(present)");
    EXPECT_TRUE(sawStage) << cmp["differs"][1].dump();
    EXPECT_TRUE(cmp["differs"][0].empty());  // the control
}

TEST(ReportData, TheControlIsChosenByLabel)
{
    report::ReportOptions options;
    options.trialsPerRun = 0;
    options.referenceTrials = 0;
    options.labels = {"mono", "merge"};
    options.control = "merge";
    const nlohmann::json data =
        report::reportData({(kCalibrated / "monolithic").string(), (kCalibrated / "merging").string()}, options);
    EXPECT_EQ(data["folders"][0]["label"], "mono");
    EXPECT_EQ(data["comparison"]["control"], 1);
    for (const nlohmann::json& row : data["comparison"]["rows"])
        for (const nlohmann::json& cell : row["folders"]) EXPECT_EQ(cell.contains("p"), cell["folder"] == 0);
    EXPECT_NE(data["comparison"]["note"].get<std::string>().find("Holm"), std::string::npos);
    options.control = "nobody";
    EXPECT_THROW(
        report::reportData({(kCalibrated / "monolithic").string(), (kCalibrated / "merging").string()}, options),
        common::Error);
}

// A copy of a committed folder, to damage or stretch.
fs::path copyOf(const std::string& name, const std::string& as)
{
    const fs::path dir = testing_support::freshFolder(TEST_SCRATCH, as);
    fs::copy(kStudy / name, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    return dir;
}

TEST(ReportData, ARunLeftOutOfTheReplaysIsNamedWithWhy)
{
    const fs::path dir = copyOf("merging", "left-out");
    for (const auto& entry : fs::directory_iterator(dir / "run-003"))
        if (entry.path().filename().string().ends_with("best.json")) fs::remove(entry.path());
    report::ReportOptions options;
    options.trialsPerRun = 1;
    options.referenceTrials = 0;
    const nlohmann::json data = report::reportData({dir.string()}, options);
    const nlohmann::json& folder = data["folders"][0];
    EXPECT_EQ(data["replays"].size(), 9u);
    const std::string why = "run-003: best.json missing (and no stage-N-best.json), so the page has no replay of it";
    EXPECT_EQ(folder["leftOut"], nlohmann::json::array({why}));
    EXPECT_EQ(folder["runs"][3]["leftOut"], why);
    EXPECT_FALSE(folder["runs"][2].contains("leftOut"));
    EXPECT_EQ(report::leftOutRuns(data), std::vector<std::string>{dir.string() + "/" + why});
    // The app says it on stderr too, and still writes the page.
    const testing_support::ProcessResult r =
        testing_support::runShell(dir,
                                  std::string(REPORT_BIN) + " --trials 1 --reference-trials 0 " + dir.string() +
                                      " -o " + (dir / "r.html").string());
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "report: " + dir.string() + "/" + why + "\n");
    EXPECT_TRUE(fs::exists(dir / "r.html"));
    fs::remove_all(dir);
}

TEST(ReportData, CurvesKeepTheFirstTheLastTheBestAndAUniformSubset)
{
    std::vector<std::size_t> all;
    for (std::size_t g = 0; g < report::kMaxCurvePoints; ++g) all.push_back(g);
    EXPECT_EQ(report::keptGenerations(report::kMaxCurvePoints, {3}), all);  // short curves: every point
    const std::vector<std::size_t> kept = report::keptGenerations(100000, {77777, 12345});
    EXPECT_LE(kept.size(), report::kMaxCurvePoints);
    EXPECT_GE(kept.size(), report::kMaxCurvePoints - 2);
    EXPECT_EQ(kept.front(), 0u);
    EXPECT_EQ(kept.back(), 99999u);
    EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
    EXPECT_EQ(std::adjacent_find(kept.begin(), kept.end()), kept.end());  // no point twice
    EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), 77777u));
    EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), 12345u));
    EXPECT_EQ(report::keptGenerations(100000, {77777, 12345}), kept);  // deterministic
    for (std::size_t i = 1; i < kept.size(); ++i) EXPECT_LE(kept[i] - kept[i - 1], 100000u / 400) << i;
}

TEST(ReportData, ThePageStaysBoundedForAnyJobLength)
{
    // monolithic's ten runs stretched to 20000 generations each (the best of all at generation 12345).
    const fs::path dir = copyOf("monolithic", "long");
    constexpr int kGenerations = 20000;
    for (int r = 0; r < 10; ++r) {
        char run[16];
        std::snprintf(run, sizeof run, "run-%03d", r);
        std::string csv =
            "run,stage,stage_name,generation,best,mean,median,worst,best_mean_distance,best_right_touches,"
            "best_wrong_touches,best_collisions,non_finite,mean_connections,evaluations,seconds\n";
        for (int g = 0; g < kGenerations; ++g) {
            const double best = g == 12345 ? 9.0 : 0.25 + 1e-5 * g + 0.01 * r;
            csv += std::to_string(r) + ",0,learning," + std::to_string(g) + "," + std::to_string(best) +
                ",0.123456789012,0,-1,49.3811329273,0,0,3,0,,150,0.152690828\n";
        }
        std::FILE* out = std::fopen((dir / run / "generations.csv").c_str(), "w");
        ASSERT_NE(out, nullptr);
        std::fputs(csv.c_str(), out);
        std::fclose(out);
    }
    report::ReportOptions options;
    options.trialsPerRun = 0;
    options.referenceTrials = 0;
    const nlohmann::json data = report::reportData({dir.string()}, options);
    const nlohmann::json& curves = data["folders"][0]["stages"][0]["curves"];
    ASSERT_TRUE(curves.contains("x"));
    EXPECT_LE(curves["x"].size(), report::kMaxCurvePoints);
    EXPECT_EQ(curves["best"]["mean"].size(), curves["x"].size());
    EXPECT_EQ(curves["x"].front(), 0);
    EXPECT_EQ(curves["x"].back(), kGenerations - 1);
    bool best = false;
    for (std::size_t i = 0; i < curves["x"].size(); ++i)
        best = best || (curves["x"][i] == 12345 && curves["best"]["max"][i] == 9.0);
    EXPECT_TRUE(best) << "the best generation is kept";
    // The bound kMaxCurvePoints states: a stage's curves within ~70 kB, whatever the generations.
    EXPECT_LT(curves.dump().size(), 70000u);
    fs::remove_all(dir);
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
    const testing_support::ProcessResult r =
        testing_support::runShell(dir,
                                  std::string(REPORT_BIN) + " '" + (kStudy / "modularised").string() +
                                      "' --trials 0 --reference-trials 0 -o page.html");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("page.html"), std::string::npos);
    EXPECT_TRUE(fs::exists(dir / "page.html"));
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(ReportApp, TheSameFolderTwiceIsRefused)
{
    const fs::path dir = testing_support::freshFolder(TEST_SCRATCH, "twice");
    const fs::path job = kCalibrated / "monolithic";
    fs::create_directory_symlink(job, dir / "link");
    const std::string a = "'" + job.string() + "'";
    const std::string flags = " --trials 0 --reference-trials 0 -o '" + (dir / "x.html").string() + "'";
    expectBadInput(report(a + " " + a + flags), "the same folder");
    expectBadInput(report(a + " '" + job.string() + "/./'" + flags), "the same folder");
    expectBadInput(report(a + " '" + (dir / "link").string() + "'" + flags), "the same folder");
    EXPECT_FALSE(fs::exists(dir / "x.html"));
    fs::remove_all(dir);
}

TEST(ReportApp, LabelsAndControlFlagsAreChecked)
{
    const std::string two = "'" + (kCalibrated / "monolithic").string() + "' '" + (kCalibrated / "merging").string() +
        "' --trials 0 --reference-trials 0";
    expectBadInput(report(two + " --label one"), "--label given 1 times for 2 folders");
    expectBadInput(report(two + " --label x --label x"), "--label \"x\" names both");
    expectBadInput(report(two + " --control nobody"), "--control \"nobody\"");
    const testing_support::ProcessResult r = report(two + " --label E1 --label E6a --control E6a -o p.html");
    EXPECT_EQ(r.status, 0) << r.err;
}

/// A study folder as the study command writes it (docs/REFERENCE.md, `report`): study.json and a job folder per
/// condition; here links to two committed jobs.
fs::path studyFolder(const std::string& name, const std::string& plan)
{
    const fs::path dir = testing_support::freshFolder(TEST_SCRATCH, name);
    fs::create_directory_symlink(kCalibrated / "monolithic", dir / "E1");
    fs::create_directory_symlink(kCalibrated / "merging", dir / "E6a-merging");
    testing_support::spit(dir / "study.json", plan);
    return dir;
}

const std::string kPlan = R"({"format": "layered-evolution-study", "version": 1, "name": "layers", "control": "E6a",
  "conditions": [], "jobs": [{"label": "E1", "folder": "E1", "experiment": "monolithic", "sets": []},
                             {"label": "E6a", "folder": "E6a-merging", "experiment": "merging", "sets": []}]})";

TEST(ReportInputs, AStudyFolderGivesItsLabelsFoldersAndControl)
{
    const fs::path dir = studyFolder("study", kPlan);
    const report::ReportInputs inputs = report::resolveInputs({dir.string()}, {}, "");
    EXPECT_EQ(inputs.labels, (std::vector<std::string>{"E1", "E6a"}));
    EXPECT_EQ(inputs.dirs, (std::vector<std::string>{(dir / "E1").string(), (dir / "E6a-merging").string()}));
    EXPECT_EQ(inputs.control, "E6a");
    EXPECT_EQ(inputs.study, "layers");
    EXPECT_EQ(report::resolveInputs({dir.string()}, {}, "E1").control, "E1");  // --control wins
    // The app: the page in the study folder, labelled and rank-tested against E6a.
    const testing_support::ProcessResult r = testing_support::runShell(
        dir, std::string(REPORT_BIN) + " '" + dir.string() + "' --trials 0 --reference-trials 0");
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string html = testing_support::slurp(dir / "report.html");
    EXPECT_NE(html.find("<title>Study: layers (2 conditions)</title>"), std::string::npos);
    EXPECT_NE(html.find("\"label\":\"E6a\""), std::string::npos);
    EXPECT_NE(html.find("\"control\":1"), std::string::npos);
    fs::remove_all(dir);
}

TEST(ReportInputs, ABadStudyJsonGetsOneLineNamingTheKey)
{
    const std::vector<std::pair<std::string, std::string>> cases = {
        {R"([])", "study.json: expected an object"},
        {R"({"name": "s"})", "study.json: jobs: expected a non-empty list"},
        {R"({"jobs": [{"label": "a"}]})", "study.json: jobs[0].folder: expected a non-empty string"},
        {R"({"jobs": [{"label": "a", "folder": "E1"}, {"label": "a", "folder": "E6a-merging"}]})",
         "jobs[1].label: \"a\" given twice"},
        {R"({"jobs": [{"label": "a", "folder": "../E1"}]})", "jobs[0].folder: \"../E1\": expected a relative path"},
        {R"({"jobs": [{"label": "a", "folder": "E1"}, {"label": "b", "folder": "./E1"}]})",
         "jobs[1].folder: \"./E1\" given twice"},
        {R"({"control": "c", "jobs": [{"label": "a", "folder": "E1"}]})",
         "study.json: control: \"c\": expected one of the jobs' labels"},
        {R"({"jobs": [{"label": "a", "folder": "E1"}, {"label": "b", "folder": "missing"}]})", "missing"},
        {R"({"jobs": )", "study.json"},
    };
    for (const auto& [plan, named] : cases) {
        const fs::path dir = studyFolder("bad-study", plan);
        expectBadInput(report("'" + dir.string() + "' --trials 0 --reference-trials 0"), named);
        EXPECT_FALSE(fs::exists(dir / "report.html")) << plan;
    }
    const fs::path dir = studyFolder("bad-study", kPlan);
    expectBadInput(report("'" + dir.string() + "' --label x"), "--label: ");
    expectBadInput(report("'" + dir.string() + "' '" + (kCalibrated / "monolithic").string() + "'"),
                   "a study folder (study.json); give it alone");
    expectBadInput(report("'" + dir.string() + "' --control nobody --trials 0 --reference-trials 0"),
                   "--control \"nobody\"");
    fs::remove_all(dir);
}

}  // namespace
