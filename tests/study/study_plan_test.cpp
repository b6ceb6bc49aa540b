// tests/study/study_plan_test.cpp: the study configuration (study/study_plan.h) and the repository's own plan.
#include "study/study_plan.h"

#include <string>

#include <gtest/gtest.h>

#include "common/error.h"

namespace {

const char* kPlan = R"({
  "name": "p", "description": "d", "world": "spec-v2",
  "main": [{"folder": "a", "experiment": "monolithic"}, {"folder": "b", "experiment": "merging", "forkFrom": "a"}],
  "sensitivity": {"presets": ["monolithic", "layered"], "tinyVariants": 1,
                  "variants": [{"label": "x", "flags": ["--set", "ga.aggregation=\"mean\""], "description": "X"},
                               {"label": "y", "flags": ["--mutation-rate", "0.1"], "description": "Y"}],
                  "tableOrder": ["y", "x"]},
  "traces": {"seed": 7, "trials": 3},
  "claims": {"experiments": [{"id": "E1", "preset": "monolithic", "stage": 0, "task": "learning", "retest": "learning",
                              "paper": "no learning"}],
             "comparisons": [{"id": "E5.3 vs E1", "paper": "E5.3 > E1"}]},
  "referenceSeed": 9
})";

std::string errorOf(const std::string& text)
{
    try {
        study::parseStudyPlan(text, "plan.json");
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to)
{
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
}

TEST(StudyPlan, ParsesJobsVariantsAndSeeds)
{
    const study::StudyPlan plan = study::parseStudyPlan(kPlan, "plan.json");
    ASSERT_EQ(plan.main.size(), 2u);
    EXPECT_EQ(plan.main[1].forkFrom, "a");
    ASSERT_EQ(plan.variants.size(), 2u);
    EXPECT_EQ(plan.variants[0].flags[1], "ga.aggregation=\"mean\"");
    EXPECT_EQ(plan.variantsInTableOrder()[0].label, "y");
    EXPECT_EQ(plan.tinyVariants, 1);
    EXPECT_EQ(plan.traceSeed, 7u);
    EXPECT_EQ(plan.traceTrials, 3);
    EXPECT_EQ(plan.referenceSeed, 9u);
    EXPECT_EQ(plan.world, "spec-v2");
}

TEST(StudyPlan, ParsesThePapersClaims)
{
    const study::StudyPlan plan = study::parseStudyPlan(kPlan, "plan.json");
    ASSERT_EQ(plan.experimentClaims.size(), 1u);
    EXPECT_EQ(plan.experimentClaims[0].id, "E1");
    EXPECT_EQ(plan.experimentClaims[0].preset, "monolithic");
    EXPECT_EQ(plan.experimentClaims[0].task, "learning");
    EXPECT_EQ(plan.experimentClaims[0].paper, "no learning");
    EXPECT_EQ(plan.comparisonClaim("E5.3 vs E1"), "E5.3 > E1");
    try {
        (void)plan.comparisonClaim("E9 vs E1");
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_STREQ(e.what(), "study plan 'p': claims.comparisons: no claim for 'E9 vs E1'");
    }
}

TEST(StudyPlan, RefusesABadClaim)
{
    EXPECT_EQ(errorOf(replaced(kPlan, "\"task\": \"learning\"", "\"task\": \"photo\"")),
              "plan.json: claims.experiments[0].task: expected \"photo-free\", \"photo-obstacles\", \"learning\" or "
              "\"learning-biased\", got \"photo\"");
    EXPECT_EQ(errorOf(replaced(kPlan, "\"stage\": 0", "\"stage\": -1")),
              "plan.json: claims.experiments[0].stage: expected an integer in 0..1000, got -1");
    EXPECT_EQ(errorOf(replaced(kPlan, "\"paper\": \"E5.3 > E1\"}",
                               "\"paper\": \"E5.3 > E1\"}, {\"id\": \"E5.3 vs E1\", \"paper\": \"\"}")),
              "plan.json: claims.comparisons[1].id: expected a new, non-empty id, got 'E5.3 vs E1'");
    EXPECT_EQ(
        errorOf(replaced(kPlan, "\"paper\": \"no learning\"", "\"paper\": \"no learning\", \"note\": 1")),
        "plan.json: claims.experiments[0].note: unknown key; expected one of id, preset, stage, task, retest, paper");
    EXPECT_EQ(
        errorOf(replaced(kPlan, "\"claims\"", "\"claim\"")),
        "plan.json: claim: unknown key; expected one of name, description, world, main, sensitivity, traces, claims, "
        "referenceSeed");
}

TEST(StudyPlan, LinesListTheJobsInRunOrderForTheShell)
{
    const study::StudyPlan plan = study::parseStudyPlan(kPlan, "plan.json");
    EXPECT_EQ(study::studyPlanLines(plan, "out", false, true),
              "world\tspec-v2\n"
              "main\tout/main/a\tmonolithic\n"
              "main\tout/main/b\tmerging\tout/main/a\n"
              "sensitivity\tout/sensitivity/monolithic-x\tmonolithic\t--set\tga.aggregation=\"mean\"\n"
              "sensitivity\tout/sensitivity/layered-x\tlayered\t--set\tga.aggregation=\"mean\"\n"
              "sensitivity\tout/sensitivity/monolithic-y\tmonolithic\t--mutation-rate\t0.1\n"
              "sensitivity\tout/sensitivity/layered-y\tlayered\t--mutation-rate\t0.1\n"
              "trace\t7\t3\n");
    const std::string tiny = study::studyPlanLines(plan, "out", true, true);
    EXPECT_NE(tiny.find("monolithic-x"), std::string::npos);
    EXPECT_EQ(tiny.find("monolithic-y"), std::string::npos);  // tinyVariants 1
    EXPECT_EQ(study::studyPlanLines(plan, "out", false, false).find("sensitivity"), std::string::npos);
}

TEST(StudyPlan, AVariantMayRunOnSomePresetsOnly)
{
    const std::string text =
        replaced(kPlan, "\"description\": \"Y\"", "\"description\": \"Y\", \"presets\": [\"layered\"]");
    const study::StudyPlan plan = study::parseStudyPlan(text, "plan.json");
    EXPECT_EQ(plan.presetsOf(plan.variants[0]), (std::vector<std::string>{"monolithic", "layered"}));
    EXPECT_EQ(plan.presetsOf(plan.variants[1]), std::vector<std::string>{"layered"});
    const std::string lines = study::studyPlanLines(plan, "out", false, true);
    EXPECT_NE(lines.find("layered-y"), std::string::npos);
    EXPECT_EQ(lines.find("monolithic-y"), std::string::npos);
    EXPECT_NE(
        errorOf(replaced(kPlan, "\"description\": \"Y\"", "\"description\": \"Y\", \"presets\": [\"modularised\"]"))
            .find("sensitivity.variants[1].presets: 'modularised' is not one of sensitivity.presets"),
        std::string::npos);
    EXPECT_NE(errorOf(replaced(kPlan, "\"description\": \"Y\"", "\"description\": \"Y\", \"presets\": []"))
                  .find("expected at least one preset"),
              std::string::npos);
}

TEST(StudyPlan, AnUnknownKeyIsAnErrorNamingTheFileAndKey)
{
    EXPECT_EQ(errorOf(replaced(kPlan, "\"referenceSeed\"", "\"referenceSeeds\": 1, \"referenceSeed\"")),
              "plan.json: referenceSeeds: unknown key; expected one of name, description, world, main, sensitivity, "
              "traces, claims, referenceSeed");
    EXPECT_EQ(
        errorOf(replaced(kPlan, "\"description\": \"X\"", "\"description\": \"X\", \"flag\": []")),
        "plan.json: sensitivity.variants[0].flag: unknown key; expected one of label, flags, description, presets");
    EXPECT_EQ(errorOf(replaced(kPlan, "\"trials\": 3", "\"trails\": 3")),
              "plan.json: traces.trails: unknown key; expected one of seed, trials");
    EXPECT_EQ(errorOf(replaced(kPlan, "\"trials\": 3", "\"seed2\": 3")),
              "plan.json: traces.seed2: unknown key; expected one of seed, trials");
    EXPECT_EQ(errorOf(replaced(kPlan, ", \"trials\": 3", "")), "plan.json: traces.trials: missing key");
}

TEST(StudyPlan, BadValuesAreRefused)
{
    EXPECT_NE(errorOf(replaced(kPlan, "[\"y\", \"x\"]", "[\"y\"]")).find("sensitivity.tableOrder"), std::string::npos);
    EXPECT_NE(errorOf(replaced(kPlan, "\"forkFrom\": \"a\"", "\"forkFrom\": \"c\"")).find("main[1].forkFrom"),
              std::string::npos);
    EXPECT_NE(errorOf(replaced(kPlan, "\"tinyVariants\": 1", "\"tinyVariants\": 3")).find("tinyVariants"),
              std::string::npos);
    EXPECT_NE(errorOf(replaced(kPlan, "\"seed\": 7", "\"seed\": -1")).find("traces.seed"), std::string::npos);
    EXPECT_NE(errorOf(replaced(kPlan, "\"label\": \"y\"", "\"label\": \"x\"")).find("twice"), std::string::npos);
    EXPECT_NE(errorOf("[1]").find("plan.json"), std::string::npos);
    EXPECT_EQ(errorOf(replaced(kPlan, "\"world\": \"spec-v2\"", "\"world\": \"\"")),
              "plan.json: world: expected a world profile name or file");
}

TEST(StudyPlan, TheRepositorysReproductionPlanParses)
{
    const study::StudyPlan plan =
        study::loadStudyPlan(std::string(LE_SOURCE_DIR) + "/assets/studies/reproduction.json");
    EXPECT_EQ(plan.main.size(), 9u);
    EXPECT_EQ(plan.variants.size(), 7u);
    EXPECT_EQ(plan.tinyVariants, 2);
    EXPECT_EQ(plan.referenceSeed, 2026u);
    EXPECT_EQ(plan.traceSeed, 2026u);
    EXPECT_EQ(plan.world, "spec-v2");              // the committed reproduction stays in the world it was made in
    EXPECT_EQ(plan.experimentClaims.size(), 13u);  // E1 to E6b, E2 and E5 by stage
    EXPECT_EQ(plan.comparisonClaims.size(), 23u);
    EXPECT_EQ(plan.comparisonClaim("E4 vs E1"), "E4 ≈ E1");
    // The calibrated study measures the same claims.
    const study::StudyPlan calibrated =
        study::loadStudyPlan(std::string(LE_SOURCE_DIR) + "/assets/studies/calibrated.json");
    ASSERT_EQ(calibrated.experimentClaims.size(), plan.experimentClaims.size());
    for (std::size_t i = 0; i < plan.experimentClaims.size(); ++i)
        EXPECT_EQ(calibrated.experimentClaims[i].paper, plan.experimentClaims[i].paper) << i;
    ASSERT_EQ(calibrated.comparisonClaims.size(), plan.comparisonClaims.size());
}

}  // namespace
