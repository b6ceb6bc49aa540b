// tests/study/task_check_test.cpp: the pure parts of `analyze task` (study/task_check.h): room, the criteria's
// pass/fail, the JSON shape; the reference layer files (study/reference_search.h) against the shipped assets.
#include "study/task_check.h"

#include <filesystem>

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "evolution/reference_controllers.h"
#include "study/reference_search.h"
#include "support/tiny_layered.h"

namespace {

using study::ControllerScore;
using study::Criterion;
using study::StageCheck;

ControllerScore score(const std::string& name, const std::string& role, double mean, double worstOf5)
{
    ControllerScore s;
    s.name = name;
    s.role = role;
    s.mean = mean;
    s.worstOf5 = worstOf5;
    s.trials = 500;
    return s;
}

const Criterion& find(const std::vector<Criterion>& criteria, const std::string& id)
{
    for (const Criterion& c : criteria)
        if (c.id == id) return c;
    throw common::Error("no criterion " + id);
}

// A layered-like check: PHOTO-free, PHOTO-obs, LEARN, with numbers chosen to sit just on either side of a bound.
std::vector<StageCheck> stages(double skirtMean, double skirtWorst, double latchWorst)
{
    StageCheck free;
    free.index = 0;
    free.task = evolution::defaultTask(evolution::TaskKind::Phototaxis, 0);
    free.stationary = score("stationary", "stationary", 0.65, 0.50);
    free.random = score("random", "random", 0.66, 0.50);
    free.ceilings = {score("follower", "L1", 0.94, 0.89), score("searcher", "L1", 0.90, 0.85)};
    StageCheck obstacles;
    obstacles.index = 1;
    obstacles.task = evolution::defaultTask(evolution::TaskKind::Phototaxis, 10);
    obstacles.stationary = score("stationary", "stationary", 0.62, 0.48);
    obstacles.random = score("random", "random", 0.63, 0.49);
    obstacles.ceilings = {score("follower", "L1", 0.85, 0.70), score("searcher", "L1", 0.86, 0.69),
                          score("follower-avoid", "L1+L2", 0.84, 0.72),
                          score("follower-skirt", "L1+L2", skirtMean, skirtWorst)};
    StageCheck learning;
    learning.index = 2;
    learning.task = evolution::defaultTask(evolution::TaskKind::Learning, 10);
    learning.stationary = score("stationary", "stationary", 0.0, 0.0);
    learning.ceilings = {score("follower", "L1", 0.5, -3.0), score("follower-skirt", "seek-one", 0.4, -8.0),
                         score("latch on follower-skirt", "latch", 4.0, latchWorst),
                         score("ideal learner on follower-skirt", "ideal-learner", 5.0, 3.5),
                         score("oracle on follower-skirt", "oracle", 7.0, 5.0)};
    return {free, obstacles, learning};
}

sim::PlacementStress placement(int layouts, int failures)
{
    sim::PlacementStress p;
    p.layouts = layouts;
    p.relocations = 25LL * layouts;
    p.relocationRetries = 3;  // retried first draws do not fail the criterion; failures do
    p.failures = failures;
    return p;
}

TEST(TaskCheckRoom, IsTheBestWithMinusTheBestWithoutPerMeasure)
{
    const study::Room room = study::roomOf({score("a", "L1+L2", 0.90, 0.60), score("b", "L1+L2", 0.88, 0.75)},
                                           {score("c", "L1", 0.85, 0.70), score("d", "L1", 0.80, 0.72)});
    EXPECT_DOUBLE_EQ(room.mean, 0.90 - 0.85);
    EXPECT_DOUBLE_EQ(room.worstOf5, 0.75 - 0.72);
    EXPECT_EQ(room.bestWithMean, "a");
    EXPECT_EQ(room.bestWithoutMean, "c");
    EXPECT_EQ(room.bestWithWorstOf5, "b");
    EXPECT_EQ(room.bestWithoutWorstOf5, "d");
}

TEST(TaskCheckRoom, CanBeNegativeAndNeedsBothSides)
{
    EXPECT_LT(study::roomOf({score("a", "L1+L2", 0.80, 0.5)}, {score("b", "L1", 0.85, 0.6)}).mean, 0.0);
    EXPECT_THROW(study::roomOf({score("a", "L1+L2", 0.80, 0.5)}, {}), common::Error);
    // A new layer nobody has hand-built: no room to measure.
    const study::Room none = study::roomOf({}, {score("b", "L1", 0.85, 0.6)});
    EXPECT_TRUE(std::isnan(none.mean));
    EXPECT_TRUE(std::isnan(none.worstOf5));
    EXPECT_EQ(none.bestWithMean, "none");
}

TEST(TaskCheckCriteria, PassJustAboveEveryBound)
{
    const std::vector<Criterion> c = study::evaluateCriteria(stages(0.91, 0.81, 2.6), placement(100000, 0));
    ASSERT_EQ(c.size(), 9u);
    for (const Criterion& criterion : c) EXPECT_TRUE(criterion.pass) << criterion.id << " " << criterion.measured;
    EXPECT_NEAR(find(c, "a1").measured, 0.91 - 0.86, 1e-12);  // against the best L1 (the searcher), not the follower
    EXPECT_NEAR(find(c, "a2").measured, 0.81 - 0.70, 1e-12);
    EXPECT_NEAR(find(c, "b4").measured, -8.0, 1e-12);         // the L1+L2 the learners sit in front of
    EXPECT_NEAR(find(c, "c1").measured, 0.86 - 0.62, 1e-12);  // the smaller PHOTO gap (with obstacles)
    EXPECT_TRUE(study::criteriaPass(c));
}

TEST(TaskCheckCriteria, FailJustBelowTheBounds)
{
    const std::vector<Criterion> c = study::evaluateCriteria(stages(0.895, 0.79, 2.4), placement(100000, 1));
    EXPECT_FALSE(find(c, "a1").pass);  // 0.035 < 0.04
    EXPECT_FALSE(find(c, "a2").pass);  // 0.09 < 0.10
    EXPECT_FALSE(find(c, "b1").pass);  // 2.4 < 2.5
    EXPECT_TRUE(find(c, "b2").pass);
    EXPECT_FALSE(find(c, "d1").pass);
    EXPECT_FALSE(study::criteriaPass(c));
}

TEST(TaskCheckCriteria, TooFewLayoutsFailPlacementAndMissingStagesAreNotApplicable)
{
    EXPECT_FALSE(find(study::evaluateCriteria(stages(0.91, 0.81, 2.6), placement(99999, 0)), "d1").pass);
    std::vector<StageCheck> onlyFree = stages(0.91, 0.81, 2.6);
    onlyFree.resize(1);
    const std::vector<Criterion> c = study::evaluateCriteria(onlyFree, placement(100000, 0));
    EXPECT_FALSE(find(c, "a1").applicable);
    EXPECT_FALSE(find(c, "b1").applicable);
    EXPECT_TRUE(find(c, "c1").applicable);
    EXPECT_TRUE(study::criteriaPass(c));  // only applicable criteria count
}

TEST(TaskCheckJson, HasTheDocumentedShape)
{
    study::TaskCheck check;
    check.experiment = "layered";
    check.stages = stages(0.91, 0.81, 2.6);
    check.placement = placement(100000, 0);
    check.criteria = study::evaluateCriteria(check.stages, check.placement);
    const nlohmann::json j = study::toJson(check);
    EXPECT_EQ(j["format"], "layered-evolution-task-check");
    EXPECT_EQ(j["experiment"], "layered");
    EXPECT_EQ(j["options"]["seed"], 2026u);
    ASSERT_EQ(j["stages"].size(), 3u);
    const nlohmann::json& stage = j["stages"][1];
    for (const char* key : {"index", "name", "layout", "task", "role", "newLayer", "stationary", "random", "ceilings",
                            "room", "evolvability"})
        EXPECT_TRUE(stage.contains(key)) << key;
    EXPECT_EQ(stage["ceilings"].size(), 4u);
    for (const char* key : {"name", "role", "mean", "worstOf5", "noiseWorstOf5", "collisions", "blindCollisions",
                            "rightTouches", "wrongTouches", "noTouchShare", "flippedShare"})
        EXPECT_TRUE(stage["ceilings"][0].contains(key)) << key;
    for (const char* key : {"randomBeatShare", "handBuiltGain", "selectionNoise", "margin", "aggregation"})
        EXPECT_TRUE(stage["evolvability"].contains(key)) << key;
    EXPECT_EQ(j["criteria"].size(), 9u);
    EXPECT_EQ(j["criteria"][0]["id"], "a1");
    EXPECT_EQ(j["pass"], true);
    EXPECT_EQ(j["placement"]["layouts"], 100000);
}

study::EvolvedController evolvedOf(const std::string& layoutName, int stage, const std::string& source)
{
    study::EvolvedController e;
    e.file.layoutName = layoutName;
    e.file.stage = stage;
    e.source = source;
    return e;
}

std::string evolvedStagesError(const study::TaskCheckInput& input)
{
    try {
        (void)study::evolvedStages(input);
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(TaskCheckEvolved, EachControllerGoesWithItsOwnStageElseTheLastOfItsLayout)
{
    study::TaskCheckInput input;
    input.experiment = testing_support::tinyLayered("check", {});  // L1, L1+L2, L1+L2+L3
    input.evolved = {evolvedOf("L1+L2+L3", 2, "a.json"), evolvedOf("L1", 7, "b.json"), evolvedOf("L1+L2", 1, "c.json")};
    const std::map<int, std::size_t> stages = study::evolvedStages(input);
    EXPECT_EQ(stages, (std::map<int, std::size_t>{{0, 1}, {1, 2}, {2, 0}}));
    input.evolved.push_back(evolvedOf("L1", 0, "d.json"));
    EXPECT_EQ(evolvedStagesError(input), "--evolved d.json: stage 0 already has an evolved controller (b.json)");
    input.evolved = {evolvedOf("mono", 0, "e.json")};
    EXPECT_EQ(evolvedStagesError(input),
              "--evolved e.json: its layout 'mono' is no stage's controller in experiment 'check'");
}

TEST(TaskCheckText, NamesTheStagesAndTheVerdict)
{
    study::TaskCheck check;
    check.experiment = "e";
    StageCheck stage;
    stage.index = 0;
    stage.name = "phototaxis";
    stage.layout = "L1";
    stage.newLayer = "phototaxis";
    stage.stationary = score("stationary", "stationary", 0.1, 0.05);
    check.stages.push_back(stage);
    const std::string text = study::formatTaskCheck(check);
    EXPECT_EQ(text.rfind("task check of experiment 'e': ", 0), 0u) << text;
    EXPECT_NE(text.find("stage 0 'phototaxis': L1 on "), std::string::npos) << text;
    EXPECT_NE(text.find("stationary"), std::string::npos) << text;
    EXPECT_NE(text.find("all applicable criteria pass"), std::string::npos) << text;  // no criterion: none fails
}

TEST(TaskCheckOptions, RejectsOutOfRangeSizesNamingTheFlag)
{
    study::TaskCheckOptions options;
    options.trials = 4;
    try {
        options.validate();
        FAIL() << "expected an error";
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("--trials 4"), std::string::npos) << e.what();
    }
    options.trials = 100;
    options.evolvabilityTrials = 200;  // more than --trials: they are a prefix of the same trials
    EXPECT_THROW(options.validate(), common::Error);
}

TEST(ReferenceLayerFiles, TheShippedAssetsAreTheHandBuiltLayers)
{
    for (const auto& [name, layer] : study::referenceLayerFiles()) {
        const std::filesystem::path path = std::filesystem::path(LE_ASSETS_DIR) / "layers" / name;
        const storage::LayerFile shipped = storage::loadLayer(path.string());
        EXPECT_EQ(shipped.genome, layer.genome) << name;
        EXPECT_EQ(shipped.spec.name, layer.spec.name) << name;
    }
}

TEST(ReferenceLayerFiles, TheOldReferencesAreUnchanged)
{
    // The follower and the reflex are what the published reference scores were measured with.
    const std::vector<std::pair<std::string, storage::LayerFile>> files = study::referenceLayerFiles();
    EXPECT_EQ(files[0].second.genome, evolution::followerLayer());
    EXPECT_EQ(files[2].second.genome, evolution::avoidanceReflexLayer());
    EXPECT_EQ(files[4].second.genome, evolution::latchLayer());
    EXPECT_EQ(evolution::referenceController("follower-avoid").genome.layers[1], evolution::avoidanceReflexLayer());
}

}  // namespace
