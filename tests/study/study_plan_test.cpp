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
    EXPECT_NE(errorOf(replaced(kPlan, "\"description\": \"Y\"", "\"description\": \"Y\", \"presets\": [\"modularised\"]"))
                  .find("sensitivity.variants[1].presets: 'modularised' is not one of sensitivity.presets"),
              std::string::npos);
    EXPECT_NE(errorOf(replaced(kPlan, "\"description\": \"Y\"", "\"description\": \"Y\", \"presets\": []"))
                  .find("expected at least one preset"),
              std::string::npos);
}

TEST(StudyPlan, AnUnknownKeyIsAnErrorNamingTheFileAndKey)
{
    EXPECT_EQ(errorOf(replaced(kPlan, "\"referenceSeed\"", "\"referenceSeeds\": 1, \"referenceSeed\"")),
              "plan.json: unknown key 'referenceSeeds'");
    EXPECT_EQ(errorOf(replaced(kPlan, "\"description\": \"X\"", "\"description\": \"X\", \"flag\": []")),
              "plan.json: unknown key 'sensitivity.variants[0].flag'");
    EXPECT_EQ(errorOf(replaced(kPlan, "\"trials\": 3", "\"trails\": 3")), "plan.json: missing key 'traces.trials'");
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
    const study::StudyPlan plan = study::loadStudyPlan(std::string(LE_SOURCE_DIR) + "/assets/studies/reproduction.json");
    EXPECT_EQ(plan.main.size(), 9u);
    EXPECT_EQ(plan.variants.size(), 7u);
    EXPECT_EQ(plan.tinyVariants, 2);
    EXPECT_EQ(plan.referenceSeed, 2026u);
    EXPECT_EQ(plan.traceSeed, 2026u);
    EXPECT_EQ(plan.world, "spec-v2");  // the committed reproduction stays in the world it was made in
}

} // namespace
