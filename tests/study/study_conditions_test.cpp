// tests/study/study_conditions_test.cpp: the study plan of conditions (study/study_conditions.h): the contract's
// example crossed with its grid, every refusal as one line naming the file and key path, the reproduction's plans
// as conditions, study.json's round trip, and the jobs' share of each rank.
#include "study/study_conditions.h"

#include <algorithm>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "common/error.h"
#include "storage/user_file.h"
#include "study/study_runner.h"

namespace {

const std::string kHead = R"({"format": "layered-evolution-study", "version": 1, "name": "n", )";

const char* kExample = R"({
  "format": "layered-evolution-study", "version": 1,
  "name": "evolvability", "description": "d", "world": "calibrated", "runs": 10, "seed": 1, "control": "E1",
  "conditions": [
    {"label": "E5", "experiment": "layered", "set": ["ga.trials=5"]},
    {"label": "E1", "experiment": "monolithic"}
  ],
  "grid": {"layoutOptions.conditionalReading": ["\"raw\"", "\"binary\""], "ga.trials": ["5", "10"]}
})";

std::string errorOf(const std::string& text)
{
    try {
        study::parseStudy(text, "plan.json");
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(StudyConditions, TheContractsExampleCrossesEveryConditionWithEveryCombination)
{
    const study::Study s = study::parseStudy(kExample, "plan.json", "/plans");
    EXPECT_EQ(s.name, "evolvability");
    EXPECT_EQ(s.control, "E1");
    ASSERT_EQ(s.jobs.size(), 8u);
    // The grid's keys in sorted order (the JSON reader keeps no other), the last fastest; values in the file's order.
    EXPECT_EQ(s.jobs[0].label, "E5 trials=5 conditionalReading=raw");
    EXPECT_EQ(s.jobs[1].label, "E5 trials=5 conditionalReading=binary");
    EXPECT_EQ(s.jobs[2].label, "E5 trials=10 conditionalReading=raw");
    EXPECT_EQ(s.jobs[7].label, "E1 trials=10 conditionalReading=binary");
    EXPECT_EQ(s.jobs[2].folder, "E5_trials_10_conditionalReading_raw");
    EXPECT_EQ(s.jobs[2].condition, "E5");
    // The condition's sets first, then the grid's: the grid's ga.trials wins.
    EXPECT_EQ(s.jobs[2].sets,
              (std::vector<std::string>{"ga.trials=5", "ga.trials=10", "layoutOptions.conditionalReading=\"raw\""}));
    EXPECT_EQ(
        s.jobs[4].flags,
        (std::vector<std::string>{"--world", "calibrated", "--experiment", "monolithic", "--runs", "10", "--seed", "1",
                                  "--set", "ga.trials=5", "--set", "layoutOptions.conditionalReading=\"raw\""}));
}

TEST(StudyConditions, AFileExperimentIsFoundNextToThePlan)
{
    const study::Study s = study::parseStudy(
        kHead + R"("conditions": [{"label": "mine", "experiment": "exp/mine.json"}]})", "p", "/plans");
    ASSERT_EQ(s.jobs.size(), 1u);
    EXPECT_TRUE(s.jobs[0].experimentIsFile);
    EXPECT_EQ(s.jobs[0].flags, (std::vector<std::string>{"--config", "/plans/exp/mine.json"}));
    EXPECT_EQ(s.jobs[0].folder, "mine");
}

TEST(StudyConditions, RefusesWithOneLineNamingTheFileAndTheKeyPath)
{
    const std::string one = R"("conditions": [{"label": "A", "experiment": "monolithic"}])";
    EXPECT_EQ(errorOf(R"({"format": "x", "version": 1, "name": "n", )" + one + "}"),
              "plan.json: format: expected \"layered-evolution-study\"");
    EXPECT_NE(errorOf(kHead + one + R"(, "colour": 1})").find("plan.json: colour"), std::string::npos);
    EXPECT_EQ(errorOf(kHead + R"("conditions": []})"), "plan.json: conditions: expected at least one condition");
    EXPECT_EQ(
        errorOf(
            kHead +
            R"("conditions": [{"label": "A", "experiment": "monolithic"}, {"label": "A", "experiment": "layered"}]})"),
        "plan.json: conditions[1].label: \"A\" twice");
    EXPECT_NE(errorOf(kHead + R"("conditions": [{"label": "A", "experiment": "monolithc"}]})")
                  .find("plan.json: conditions[0].experiment: expected a preset name (evolve --list)"),
              std::string::npos);
    EXPECT_EQ(errorOf(kHead + R"("conditions": [{"label": "A", "experiment": "monolithic", "set": ["ga.trials"]}]})"),
              "plan.json: conditions[0].set[0]: expected KEY.PATH=VALUE (the text --set takes), got \"ga.trials\"");
    EXPECT_EQ(errorOf(kHead + one + R"(, "grid": {"ga.trials": []}})"),
              "plan.json: grid.ga.trials: expected at least one value (the text --set takes after '=')");
    EXPECT_EQ(errorOf(kHead + one + R"(, "grid": {}})"),
              "plan.json: grid: expected at least one key (leave \"grid\" out for none)");
    EXPECT_EQ(errorOf(kHead + one + R"(, "grid": {"ga.trials": ["5", "5"]}})"),
              "plan.json: grid.ga.trials[1]: \"5\" twice");
    EXPECT_EQ(errorOf(kHead + one + R"(, "control": "B"})"),
              "plan.json: control: expected one of the conditions' labels, got \"B\"");
    EXPECT_NE(errorOf(kHead + one + R"(, "runs": 0})").find("plan.json: runs: "), std::string::npos);
    // Labels that differ only in what a folder name cannot hold, and two crossed labels alike.
    EXPECT_NE(
        errorOf(
            kHead +
            R"("conditions": [{"label": "a b", "experiment": "monolithic"}, {"label": "a/b", "experiment": "monolithic"}]})")
            .find("two jobs in the folder \"a_b\""),
        std::string::npos);
    EXPECT_EQ(errorOf(kHead + one + R"(, "grid": {"ga.trials": ["5"], "stages.0.trials": ["5"]}})"), "");
    EXPECT_NE(errorOf(kHead + R"("conditions": [{"label": "A", "experiment": "monolithic", "folder": "../x"}]})")
                  .find("plan.json: conditions[0].folder: expected a relative folder"),
              std::string::npos);
    EXPECT_NE(errorOf(kHead + R"("conditions": [{"label": "logs", "experiment": "monolithic", "folder": "logs"}]})")
                  .find("conditions[0].folder"),
              std::string::npos);
    EXPECT_NE(errorOf(kHead + R"("conditions": [{"label": "A", "experiment": "monolithic", "forkFrom": "B"}]})")
                  .find("plan.json: conditions[0].forkFrom: expected an earlier condition's label"),
              std::string::npos);
    EXPECT_NE(errorOf("[1").find("plan.json"), std::string::npos);
}

TEST(StudyConditions, FileSafeFoldersKeepLettersDigitsDotsDashesAndUnderscores)
{
    EXPECT_EQ(study::fileSafe("E5 trials=5"), "E5_trials_5");
    EXPECT_EQ(study::fileSafe("a/../b"), "a_.._b");
    EXPECT_EQ(study::fileSafe("..."), "job-...");
    EXPECT_EQ(study::fileSafe("=="), "job-");
    EXPECT_EQ(study::fileSafe("logs"), "job-logs");
}

TEST(StudyConditions, TheReproductionsPlansRunAsConditions)
{
    for (const char* name : {"reproduction", "calibrated"}) {
        SCOPED_TRACE(name);
        const std::string path = std::string(LE_ASSETS_DIR) + "/studies/" + name + ".json";
        const std::string text = storage::readUserFile(path, storage::FileKind::StudyPlan);
        const study::Study s = study::parseStudy(text, path);
        ASSERT_GE(s.jobs.size(), 10u);
        EXPECT_EQ(s.jobs[0].folder, "main/monolithic");
        EXPECT_EQ(s.jobs[0].flags[0], "--world");
        std::set<std::string> folders;
        for (const study::StudyJob& job : s.jobs) folders.insert(job.folder);
        EXPECT_TRUE(folders.count("main/merging-connections"));
        EXPECT_TRUE(folders.count("sensitivity/layered-aggregation-mean") ||
                    folders.count("sensitivity/monolithic-collision-halt"));
        for (const study::StudyJob& job : s.jobs)
            if (job.folder == "main/merging-connections") {
                EXPECT_EQ(job.forkFrom, "merging");
            }
        const study::Study mainOnly = study::studyFromReproductionPlan(text, path, {false, false, {}});
        for (const study::StudyJob& job : mainOnly.jobs) EXPECT_EQ(job.folder.rfind("main/", 0), 0u) << job.folder;
        const study::Study tiny = study::studyFromReproductionPlan(text, path, {true, true, 3});
        EXPECT_LT(tiny.jobs.size(), s.jobs.size());
        EXPECT_GT(tiny.jobs.size(), mainOnly.jobs.size());
        const study::StudyJob& last = tiny.jobs.back();
        EXPECT_NE(std::find(last.flags.begin(), last.flags.end(), "--runs"), last.flags.end());
    }
}

TEST(StudyConditions, StudyJsonReadsBackTheSameJobs)
{
    study::Study s = study::parseStudy(kExample, "plan.json", "/plans");
    s.runFlags = {"--no-plot"};
    const nlohmann::json written = study::studyJson(s);
    EXPECT_EQ(written["format"], "layered-evolution-study-folder");
    EXPECT_EQ(written["control"], "E1");
    const study::Study back = study::studyFromJson(written.dump(), "study.json");
    EXPECT_EQ(study::studyJson(back), written);
    nlohmann::json bad = written;
    bad["jobs"][1]["folder"] = "/etc";
    try {
        study::studyFromJson(bad.dump(), "study.json");
        ADD_FAILURE() << "accepted";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()), "study.json: jobs[1].folder: expected a relative folder of plain names");
    }
}

TEST(StudyConditions, EveryJobRunsOnExactlyOneRankAndAForkWithItsSource)
{
    std::vector<study::ResolvedJob> jobs;
    for (int i = 0; i < 7; ++i) {
        study::ResolvedJob j;
        j.job.label = "j" + std::to_string(i);
        j.cost.steps = 100 * (i + 1);
        jobs.push_back(j);
    }
    jobs[5].job.forkFrom = "j2";
    for (const int ranks : {1, 2, 3, 8}) {
        std::vector<int> owner(jobs.size(), -1);
        for (int r = 0; r < ranks; ++r)
            for (const std::size_t i : study::jobsOfRank(jobs, r, ranks)) {
                EXPECT_EQ(owner[i], -1);
                owner[i] = r;
            }
        for (const int o : owner) EXPECT_GE(o, 0);
        EXPECT_EQ(owner[5], owner[2]);
    }
}

}  // namespace
