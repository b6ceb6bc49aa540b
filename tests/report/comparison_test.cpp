// tests/report/comparison_test.cpp: the comparison's pure parts (report/comparison.h): stages matched by name and
// task, Holm's correction on hand-computed p-values, the "differs in" list of two small experiment documents, and
// the labels derived for bare folders.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/comparison.h"

namespace {

using nlohmann::json;
using report::StageKey;

TEST(MatchStages, PairsByNameAndTaskNeverByPosition)
{
    // monolithic E1 (one stage, learning) against merging E6a (phototaxis, avoidance, learning, merging): only the
    // learning stages pair, though E1's is its stage 0 and E6a's its stage 2.
    const std::vector<std::vector<StageKey>> stages = {
        {{"learning", "learning"}},
        {{"phototaxis", "phototaxis"}, {"avoidance", "phototaxis"}, {"learning", "learning"}, {"merging", "learning"}}};
    const std::vector<report::MatchedStage> m = report::matchStages(stages);
    ASSERT_EQ(m.size(), 4u);
    EXPECT_EQ(m[0].name, "learning");
    EXPECT_EQ(m[0].stageOf, (std::vector<int>{0, 2}));
    EXPECT_EQ(m[0].present(), 2);
    for (std::size_t i = 1; i < 4; ++i) {
        EXPECT_EQ(m[i].stageOf[0], -1) << m[i].name;  // shown alone
        EXPECT_EQ(m[i].present(), 1) << m[i].name;
    }
    EXPECT_EQ(m[1].name, "phototaxis");
    EXPECT_EQ(m[1].stageOf[1], 0);
    EXPECT_EQ(m[3].name, "merging");
    EXPECT_EQ(m[3].stageOf[1], 3);
}

TEST(MatchStages, TheSameNameOnAnotherTaskIsAnotherStage)
{
    const std::vector<report::MatchedStage> m =
        report::matchStages({{{"evolve", "phototaxis"}}, {{"evolve", "learning"}}, {{"evolve", "phototaxis"}}});
    ASSERT_EQ(m.size(), 2u);
    EXPECT_EQ(m[0].stageOf, (std::vector<int>{0, -1, 0}));
    EXPECT_EQ(m[1].stageOf, (std::vector<int>{-1, 0, -1}));
    EXPECT_EQ(m[1].task, "learning");
}

TEST(MatchStages, ARepeatedNamePairsInOrder)
{
    const std::vector<report::MatchedStage> m =
        report::matchStages({{{"a", "learning"}, {"a", "learning"}}, {{"b", "learning"}, {"a", "learning"}}});
    ASSERT_EQ(m.size(), 3u);
    EXPECT_EQ(m[0].stageOf, (std::vector<int>{0, 1}));   // the first "a" of each
    EXPECT_EQ(m[1].stageOf, (std::vector<int>{1, -1}));  // the second "a" has no partner
    EXPECT_EQ(m[2].stageOf, (std::vector<int>{-1, 0}));
}

TEST(HolmAdjust, MatchesTheHandComputedStepDown)
{
    // Sorted: 0.005 x4 = 0.02; 0.01 x3 = 0.03; 0.03 x2 = 0.06; 0.04 x1 = 0.04, raised to 0.06 by the running max.
    const std::vector<double> adjusted = report::holmAdjust({0.01, 0.04, 0.03, 0.005});
    ASSERT_EQ(adjusted.size(), 4u);
    EXPECT_DOUBLE_EQ(adjusted[0], 0.03);
    EXPECT_DOUBLE_EQ(adjusted[1], 0.06);
    EXPECT_DOUBLE_EQ(adjusted[2], 0.06);
    EXPECT_DOUBLE_EQ(adjusted[3], 0.02);
}

TEST(HolmAdjust, CapsAtOneAndLeavesNaNOutOfTheFamily)
{
    EXPECT_EQ(report::holmAdjust({0.6, 0.7}), (std::vector<double>{1.0, 1.0}));
    const std::vector<double> withNaN = report::holmAdjust({0.2, std::nan(""), 0.5});
    EXPECT_DOUBLE_EQ(withNaN[0], 0.4);  // m = 2, not 3
    EXPECT_TRUE(std::isnan(withNaN[1]));
    EXPECT_DOUBLE_EQ(withNaN[2], 0.5);
    EXPECT_EQ(report::holmAdjust({0.03}), (std::vector<double>{0.03}));  // one test: unchanged
    EXPECT_TRUE(report::holmAdjust({}).empty());
}

const json kControl = json::parse(R"({
  "name": "layered", "id": "E5", "description": "the control",
  "ga": {"mutationRate": 0.02, "population": 30},
  "world": {"haltSteps": 60, "collisionMode": "stop"},
  "stages": [{"name": "phototaxis", "generations": 100, "frozen": []},
             {"name": "learning", "generations": 200, "frozen": [0]}]
})");

TEST(DiffersIn, ListsEveryLeafThatDiffersByItsSetKey)
{
    json other = kControl;
    other["description"] = "prose is not configuration";
    other["ga"]["mutationRate"] = 0.1;
    other["world"]["haltSteps"] = 1000000;
    other["world"]["collisionMode"] = "slide";
    other["stages"][1]["generations"] = 300;
    const std::vector<report::Difference> d = report::differsIn(kControl, other);
    ASSERT_EQ(d.size(), 4u);
    EXPECT_EQ(d[0].key, "ga.mutationRate");
    EXPECT_EQ(d[0].from, "0.02");
    EXPECT_EQ(d[0].to, "0.1");
    EXPECT_EQ(d[1].key, "stages[learning].generations");
    EXPECT_EQ(d[1].from, "200");
    EXPECT_EQ(d[1].to, "300");
    EXPECT_EQ(d[2].key, "world.collisionMode");
    EXPECT_EQ(d[2].from, "\"stop\"");
    EXPECT_EQ(d[2].to, "\"slide\"");
    EXPECT_EQ(d[3].key, "world.haltSteps");
    EXPECT_EQ(d[3].to, "1000000");
    EXPECT_TRUE(report::differsIn(kControl, kControl).empty());
}

TEST(DiffersIn, StagesAreNamedSoAnInsertedStageShiftsNothing)
{
    json other = kControl;
    other["stages"].insert(other["stages"].begin(),
                           json{{"name", "avoidance"}, {"generations", 50}, {"frozen", json::array()}});
    other["stages"][2]["frozen"] = json::array({0, 1});
    const std::vector<report::Difference> d = report::differsIn(kControl, other);
    ASSERT_EQ(d.size(), 2u);
    EXPECT_EQ(d[0].key, "stages[avoidance]");  // one line for the whole stage
    EXPECT_EQ(d[0].from, "(none)");
    EXPECT_EQ(d[0].to, "(present)");
    EXPECT_EQ(d[1].key, "stages[learning].frozen");  // a list of numbers is one value
    EXPECT_EQ(d[1].from, "[0]");
    EXPECT_EQ(d[1].to, "[0,1]");
    // And the other way round.
    const std::vector<report::Difference> back = report::differsIn(other, kControl);
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[0].from, "(present)");
    EXPECT_EQ(back[0].to, "(none)");
}

TEST(DerivedLabels, NameAndIdWhenUniqueElseWhatDiffers)
{
    json e1 = kControl;
    e1["name"] = "monolithic";
    e1["id"] = "E1";
    json fast = kControl;
    fast["ga"]["mutationRate"] = 0.1;
    EXPECT_EQ(report::derivedLabels({e1, kControl}, {"a", "b"}),
              (std::vector<std::string>{"monolithic (E1)", "layered (E5)"}));
    EXPECT_EQ(report::derivedLabels({kControl, fast, e1}, {"a", "b", "c"}),
              (std::vector<std::string>{"layered (E5) mutationRate=0.02", "layered (E5) mutationRate=0.1",
                                        "monolithic (E1)"}));
    // The same experiment twice: the folders' names tell them apart.
    EXPECT_EQ(report::derivedLabels({kControl, kControl}, {"out/x/", "out/y"}),
              (std::vector<std::string>{"layered (E5) [x]", "layered (E5) [y]"}));
    EXPECT_EQ(report::derivedLabels({kControl, kControl}, {"p/x", "q/x"}),
              (std::vector<std::string>{"layered (E5) [x] #1", "layered (E5) [x] #2"}));
}

TEST(DerivedLabels, AtMostThreeDifferencesInALabel)
{
    json other = kControl;
    other["ga"]["mutationRate"] = 0.1;
    other["ga"]["population"] = 50;
    other["world"]["haltSteps"] = 5;
    other["world"]["collisionMode"] = "slide";
    const std::vector<std::string> labels = report::derivedLabels({kControl, other}, {"a", "b"});
    EXPECT_EQ(labels[1], "layered (E5) mutationRate=0.1 population=50 collisionMode=\"slide\" …");
}

}  // namespace
