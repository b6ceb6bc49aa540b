// tests/storage/experiment_file_test.cpp: experiments and --set: round trips, defaults, strict errors.
#include "storage/experiment_file.h"

#include <gtest/gtest.h>

#include <optional>

#include "common/rng.h"
#include "controller/layout_definition.h"
#include "controller/paper_layouts.h"
#include "evolution/experiment.h"
#include "evolution/operators.h"
#include "evolution/stage_plan.h"
#include "evolution/task.h"
#include "file_test_support.h"

namespace {

using namespace storage_test;

// ---- experiments ---------------------------------------------------------------------------------

TEST(ExperimentJson, EveryPresetRoundTrips)
{
    for (const auto& preset : storage::presets()) {
        SCOPED_TRACE(preset.name);
        const ExperimentConfig first = storage::parseExperiment(preset.json, preset.name);
        const json written = storage::toJson(first);
        const ExperimentConfig second = storage::experimentFromJson(written, "written");
        expectSameExperiment(first, second);
        EXPECT_EQ(storage::toJson(second), written);
        EXPECT_EQ(storage::toJson(second).dump(), written.dump());
    }
}

TEST(ExperimentJson, EveryFieldRoundTrips)
{
    const ExperimentConfig e = unusualExperiment();
    const std::string text = storage::toJson(e).dump();
    const ExperimentConfig back = storage::parseExperiment(text, "unusual.json");
    expectSameExperiment(e, back);
    // Nothing still has its default: a field toJson forgot would have come back as the default.
    expectSameExperiment(
        back, storage::experimentFromJson(json::parse(storage::dumpReadable(storage::toJson(back))), "readable"));
}

TEST(ExperimentJson, WritesEveryFieldWithDefaults)
{
    const json j = storage::toJson(storage::parseExperiment(R"({"stages": [{"name": "s"}]})", "min.json"));
    EXPECT_EQ(j["world"].size(), 28u);  // every sim::WorldConfig field but obstacleCount (the stages' task.obstacles)
    EXPECT_FALSE(j["world"].contains("obstacleCount"));
    EXPECT_EQ(j["worldProfile"], "spec-v2");
    EXPECT_EQ(j["ga"].size(), 7u);
    EXPECT_EQ(j["world"]["collisionMode"], "stop");
    EXPECT_EQ(j["ga"]["aggregation"], "min");
    EXPECT_TRUE(j["stages"][0]["stopRule"].is_null());
    EXPECT_EQ(j["stages"][0]["controller"], "L1");
    EXPECT_EQ(j["stages"][0]["inherit"], "none");
    EXPECT_EQ(j["runs"], 10);
}

TEST(ExperimentJson, MissingStepsTakeTheKindsDefault)
{
    const ExperimentConfig e = storage::parseExperiment(R"({"stages": [
        {"name": "a", "controller": "L1+L2+L3", "task": {"kind": "learning"},
         "retests": [{"name": "r", "task": {"kind": "phototaxis", "obstacles": 0}}]},
        {"name": "b", "controller": "L1+L2+L3", "inherit": "best", "task": {"kind": "learning", "steps": 50}}]})",
                                                        "steps.json");
    EXPECT_EQ(e.stages[0].task.steps, 400);
    EXPECT_EQ(e.stages[0].task.obstacles, 10);
    EXPECT_EQ(e.stages[0].retests[0].task.steps, 200);
    EXPECT_EQ(e.stages[0].retests[0].task.obstacles, 0);
    EXPECT_EQ(e.stages[0].retests[0].trials, 500);
    EXPECT_EQ(e.stages[1].task.steps, 50);
}

TEST(ExperimentJson, StopRuleIsOptional)
{
    json doc = presetDocument("layered");
    doc["stages"][2]["stopRule"] = {{"threshold", 2.5}};
    const ExperimentConfig e = storage::experimentFromJson(doc, "stop.json");
    EXPECT_FALSE(e.stages[0].stopRule.has_value());
    ASSERT_TRUE(e.stages[2].stopRule.has_value());
    EXPECT_EQ(e.stages[2].stopRule->threshold, 2.5);
    EXPECT_EQ(e.stages[2].stopRule->generations, 1);
}

TEST(ExperimentJson, InitialGateBiasIsOptionalAndChecked)
{
    json doc = presetDocument("layered");
    EXPECT_TRUE(storage::toJson(storage::experimentFromJson(doc, "l.json"))["stages"][1]["initialGateBias"].is_null());
    storage::applySetting(doc, "stages.1.initialGateBias=-0.5");
    const ExperimentConfig e = storage::experimentFromJson(doc, "gate.json");
    EXPECT_FALSE(e.stages[0].initialGateBias.has_value());
    ASSERT_TRUE(e.stages[1].initialGateBias.has_value());
    EXPECT_EQ(*e.stages[1].initialGateBias, -0.5);
    const json written = storage::toJson(e);
    EXPECT_EQ(written["stages"][1]["initialGateBias"], -0.5);
    EXPECT_EQ(*storage::experimentFromJson(written, "written").stages[1].initialGateBias, -0.5);

    doc["stages"][1]["initialGateBias"] = 2.5;
    EXPECT_NE(errorOf([&] { storage::experimentFromJson(doc, "g.json"); }).find("initialGateBias = 2.5"),
              std::string::npos);
    doc["stages"][1]["initialGateBias"] = "open";
    EXPECT_NE(errorOf([&] { storage::experimentFromJson(doc, "g.json"); }).find("stages[1].initialGateBias"),
              std::string::npos);
    // The phototaxis stage (L1) has no gate; the learning stage's new L3 has none either.
    doc["stages"][1]["initialGateBias"] = nullptr;
    doc["stages"][0]["initialGateBias"] = 0.5;
    EXPECT_NE(errorOf([&] {
                  storage::experimentFromJson(doc, "g.json");
              }).find("no gated layer that starts fresh in this stage"),
              std::string::npos);
    doc["stages"][0]["initialGateBias"] = nullptr;
    doc["stages"][2]["initialGateBias"] = 0.5;
    EXPECT_NE(errorOf([&] {
                  storage::experimentFromJson(doc, "g.json");
              }).find("no gated layer that starts fresh in this stage"),
              std::string::npos);
}

// ---- a stage's own layout (layout files) ------------------------------------------------------------------

/// The L1+L3 layout file's text with the learning layer renamed, so it is not an embedded layout's.
std::string ownLayoutText()
{
    json layout = json::parse(controller::layoutDefinitionText(controller::embeddedLayout("L1+L3")));
    layout["name"] = "my-stack";
    return layout.dump(2);
}

TEST(ExperimentJson, AStagesLayoutInlineIsRecordedInlineAndRoundTrips)
{
    json layout = json::parse(ownLayoutText());
    layout.erase("format");  // inline, format and version may be left out
    layout.erase("version");
    const json document = {{"name", "own"},
                           {"stages", {{{"name", "s"}, {"layout", layout}, {"task", {{"kind", "learning"}}}}}}};
    const ExperimentConfig e = storage::experimentFromJson(document, "own.json");
    ASSERT_TRUE(e.stages[0].layout.has_value());
    EXPECT_EQ(e.stages[0].controller, "my-stack");
    // A layout of one's own is read with the experiment's conditional reading too: binary, a user's file's default.
    controller::ControllerLayout expected =
        controller::compileLayout(controller::embeddedLayout("L1+L3"), controller::ConditionalReading::Binary);
    expected.connectionPairs.clear();  // the stage does not evolve connection layers
    EXPECT_EQ(evolution::planStage(e, 0).layout, expected);
    const json written = storage::toJson(e);
    EXPECT_EQ(written["stages"][0]["layout"]["name"], "my-stack");
    expectSameExperiment(e, storage::experimentFromJson(written, "written"));
    // An embedded layout's stage writes no "layout" key: experiments (and checkpoint hashes) as before layout files.
    EXPECT_FALSE(
        storage::toJson(storage::parseExperiment(storage::presetJson("layered"), "layered"))["stages"][0].contains(
            "layout"));
}

TEST(ExperimentJson, AStagesLayoutFileIsReadRelativeToTheExperimentFile)
{
    const std::filesystem::path dir = tempPath("layout-file");
    std::filesystem::create_directories(dir);
    storage::writeFileAtomic((dir / "stack.json").string(), ownLayoutText());
    const std::string experiment = (dir / "own.json").string();
    const std::string text = R"({"name": "own", "stages": [{"name": "s", "layout": "stack.json",
                               "task": {"kind": "learning"}}]})";
    storage::writeFileAtomic(experiment, text);
    const ExperimentConfig e = storage::parseExperiment(text, experiment);
    std::filesystem::remove_all(dir);
    ASSERT_TRUE(e.stages[0].layout.has_value());
    EXPECT_EQ(e.stages[0].layout->name, "my-stack");
    EXPECT_EQ(e.stages[0].layout->layers.size(), 2U);
}

TEST(ExperimentJson, AStagesLayoutErrorNamesTheStageAndTheLayer)
{
    json layout = json::parse(ownLayoutText());
    layout["layers"][0]["inputs"][2] = "learning.nothing";
    const json document = {{"name", "own"}, {"stages", {{{"name", "s"}, {"layout", layout}}}}};
    try {
        storage::experimentFromJson(document, "own.json");
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("own.json: stages[0].layout: layer 'phototaxis' input 2: "
                                             "'learning.nothing': layer 'learning' has no signal 'nothing'"),
                  std::string::npos)
            << e.what();
    }
    const json missing = {{"name", "own"}, {"stages", {{{"name", "s"}, {"layout", "/nonexistent/stack.json"}}}}};
    try {
        storage::experimentFromJson(missing, "own.json");
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("own.json: stages[0].layout: "), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("/nonexistent/stack.json"), std::string::npos) << e.what();
    }
    const json unknown = {{"name", "own"}, {"stages", {{{"name", "s"}, {"controller", "L2"}}}}};
    try {
        storage::experimentFromJson(unknown, "own.json");
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("\"L1+L3\""), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("or a \"layout\" of the stage's own, got \"L2\""), std::string::npos)
            << e.what();
    }
}

TEST(ExperimentJson, FrozenAndInheritNameTheLayersOfAnyStack)
{
    json layout = json::parse(ownLayoutText());
    const json document = {
        {"name", "own"},
        {"stages",
         {{{"name", "one"}, {"controller", "L1"}},
          {{"name", "two"}, {"layout", layout}, {"inherit", "best"}, {"frozen", {"phototaxis", "avoidance"}}}}}};
    try {
        storage::experimentFromJson(document, "own.json");
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_NE(
            std::string(e.what()).find("frozen: no layer named 'avoidance' in my-stack (layers: phototaxis, learning)"),
            std::string::npos)
            << e.what();
    }
}

TEST(ExperimentJson, UnknownKeyNamesThePath)
{
    json doc = presetDocument("layered");
    doc["stages"][1]["task"]["kindd"] = "learning";
    EXPECT_EQ(
        errorOf([&] { storage::experimentFromJson(doc, "layered.json"); }),
        "layered.json: stages[1].task.kindd: unknown key; expected one of kind, steps, obstacles, targetAProbability");
    doc = presetDocument("layered");
    doc["gaa"] = json::object();
    EXPECT_EQ(errorOf([&] {
                  storage::experimentFromJson(doc, "layered.json");
              }).rfind("layered.json: gaa: unknown key; expected one of name, id, ", 0),
              0u);
}

TEST(ExperimentJson, WrongTypesNameThePathAndWhatWasExpected)
{
    const auto parseWith = [](const char* path, json value) {
        json doc = presetDocument("layered");
        doc[json::json_pointer(path)] = std::move(value);
        return errorOf([&] { storage::experimentFromJson(doc, "x.json"); });
    };
    EXPECT_EQ(parseWith("/ga/population", "thirty"),
              "x.json: ga.population: expected an integer in -2147483648..2147483647, got \"thirty\"");
    EXPECT_EQ(parseWith("/ga/population", 1.5),
              "x.json: ga.population: expected an integer in -2147483648..2147483647, got 1.5");
    EXPECT_EQ(parseWith("/stages/2/generations", 3e9),
              "x.json: stages[2].generations: expected an integer in -2147483648..2147483647, got 3000000000.0");
    EXPECT_EQ(parseWith("/stages/0/task/kind", "foo"),
              "x.json: stages[0].task.kind: expected \"phototaxis\" or \"learning\", got \"foo\"");
    EXPECT_EQ(parseWith("/stages/1/inherit", 1),
              "x.json: stages[1].inherit: expected one of \"none\", \"population\", \"best\", got 1");
    EXPECT_EQ(parseWith("/world/lightOcclusion", "yes"),
              "x.json: world.lightOcclusion: expected true or false, got \"yes\"");
    EXPECT_EQ(parseWith("/world/irRange", "4"), "x.json: world.irRange: expected a number, got \"4\"");
    EXPECT_EQ(parseWith("/ga/mutationRate", std::numeric_limits<double>::quiet_NaN()),
              "x.json: ga.mutationRate: expected a finite number, got NaN");
    EXPECT_EQ(parseWith("/ga/mutationRate", std::numeric_limits<double>::infinity()),
              "x.json: ga.mutationRate: expected a finite number, got infinity");
    EXPECT_EQ(parseWith("/stages/1/frozen", "phototaxis"),
              "x.json: stages[1].frozen: expected a list, got \"phototaxis\"");
    EXPECT_EQ(parseWith("/stages/1/frozen/0", 3), "x.json: stages[1].frozen[0]: expected a string, got 3");
    EXPECT_EQ(parseWith("/seed", -1), "x.json: seed: expected an unsigned 64-bit integer, got -1");
    EXPECT_EQ(parseWith("/stages/0/controller", "L2"),
              "x.json: stages[0].controller: expected one of \"mono\", \"mono-conditional\", \"L1\", \"L1+L2\", "
              "\"L1+L2+L3\", \"L1+L3\", \"L1+L2+L3+L4\" (assets/layouts/), or a \"layout\" of the stage's own, got "
              "\"L2\"");
    EXPECT_EQ(parseWith("/stages/0/retests/0", "r"), "x.json: stages[0].retests[0]: expected an object, got \"r\"");
}

TEST(ExperimentJson, OutOfRangeValuesNameThePath)
{
    json doc = presetDocument("layered");
    doc["runs"] = 200000;
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: runs: expected an integer in 1..100000, got 200000");
    doc["runs"] = 0;
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: runs: expected an integer in 1..100000, got 0");

    doc = presetDocument("layered");
    doc["stages"] = json::array();
    for (int i = 0; i < 1001; ++i) doc["stages"].push_back(json::object());
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: stages: expected at most 1000 entries, got 1001");
    doc["stages"] = json::array();
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: stages: expected at least one stage, got an empty list");
}

TEST(ExperimentJson, ValidationErrorsNameTheSource)
{
    json doc = presetDocument("layered");
    doc["ga"]["population"] = 31;
    const std::string error = errorOf([&] { storage::experimentFromJson(doc, "odd.json"); });
    EXPECT_EQ(error.rfind("odd.json: ", 0), 0u) << error;
    EXPECT_NE(error.find("ga.population"), std::string::npos) << error;

    doc = presetDocument("layered");
    doc["stages"][1]["frozen"] = {"phototaxiss"};
    const std::string frozen = errorOf([&] { storage::experimentFromJson(doc, "typo.json"); });
    EXPECT_EQ(frozen.rfind("typo.json: ", 0), 0u) << frozen;
    EXPECT_NE(frozen.find("phototaxiss"), std::string::npos) << frozen;
}

TEST(ExperimentJson, SyntaxErrorNamesTheSourceAndLine)
{
    const std::string error =
        errorOf([] { storage::parseExperiment("{\n  \"runs\": 3,\n  \"ga\": {,}\n}", "bad.json"); });
    EXPECT_EQ(error.rfind("bad.json: not valid JSON (truncated or corrupted?) at byte ", 0), 0u) << error;
    EXPECT_NE(error.find("line 3"), std::string::npos) << error;
}

TEST(ExperimentJson, AKeyGivenTwiceIsRefusedNamingItsPath)
{
    // The JSON library keeps the last of two silently: a second "elites" or "name" would win unseen.
    EXPECT_EQ(
        errorOf([] { storage::parseExperiment(R"({"ga": {"elites": 1, "elites": 2}, "stages": [{}]})", "x.json"); }),
        "x.json: ga.elites: key given twice; expected each key once");
    EXPECT_EQ(errorOf([] {
                  storage::parseExperiment(
                      R"({"stages": [{"name": "a"}, {"name": "b", "generations": 3, "name": "c"}]})", "x.json");
              }),
              "x.json: stages[1].name: key given twice; expected each key once");
    // An inline layout is read by the same reader.
    json doc = presetDocument("layered");
    const std::string layout = json::parse(ownLayoutText()).dump();
    const std::string text = R"({"name": "own", "stages": [{"name": "s", "layout": )" +
        layout.substr(0, layout.size() - 1) + R"(, "name": "again"}}]})";
    EXPECT_EQ(errorOf([&] { storage::parseExperiment(text, "own.json"); }),
              "own.json: stages[0].layout.name: key given twice; expected each key once");
    // And a --set value that is JSON.
    EXPECT_EQ(errorOf([&] { storage::applySetting(doc, R"(stages.0.stopRule={"threshold": 1, "threshold": 2})"); }),
              "--set stages.0.stopRule: threshold: key given twice; expected each key once");
}

TEST(ExperimentJson, WhatANewJobMayNotStartWithIsRefusedInAUsersFile)
{
    const auto error = [](const json& doc) { return errorOf([&] { storage::experimentFromJson(doc, "x.json"); }); };
    json doc = presetDocument("layered");
    EXPECT_EQ(error(doc), "");
    // Every genome an elite: none is ever mutated.
    doc["ga"]["population"] = 10;
    doc["ga"]["elites"] = 10;
    EXPECT_EQ(error(doc),
              "x.json: ga.elites = 10: expected 0..population - 1 (9): elites are never mutated, so with "
              "every genome an elite nothing evolves");
    doc["ga"]["elites"] = 9;
    EXPECT_EQ(error(doc), "");
    // A stage that freezes the layer it evolves (here its every layer) would evolve nothing...
    doc = presetDocument("layered");
    doc["stages"][2]["frozen"] = {"phototaxis", "avoidance", "learning"};
    EXPECT_EQ(error(doc).rfind("x.json: stages[2] 'learning'.frozen: freezes every layer of L1+L2+L3 (phototaxis, "
                               "avoidance, learning), so the stage would evolve nothing",
                               0),
              0u)
        << error(doc);
    // ...unless it evolves connection layers.
    doc["stages"][2]["connectionLayers"] = true;
    EXPECT_EQ(error(doc), "");
    doc = presetDocument("layered");
    doc["stages"][0]["frozen"] = {"phototaxis"};
    EXPECT_EQ(error(doc).rfind("x.json: stages[0] 'phototaxis'.frozen: freezes every layer of L1 (phototaxis)", 0), 0u)
        << error(doc);
    // A recorded experiment may: its first stage's layers were all --base-layers.
    EXPECT_EQ(errorOf([&] { storage::recordedExperimentFromJson(doc, "manifest.json: experiment"); }), "");
    // A name labels the stage's rows, figures and errors.
    doc = presetDocument("layered");
    doc["stages"][1]["name"] = "";
    EXPECT_EQ(error(doc), "x.json: stages[1].name: expected a name, got \"\" (it labels the stage's rows and figures)");
    doc = presetDocument("layered");
    doc["stages"][2]["retests"][0]["name"] = "";
    EXPECT_EQ(error(doc),
              "x.json: stages[2].retests[0].name: expected a name, got \"\" (it labels the re-test's columns)");
    // A job of an older version may hold them all, and must still resume and replay.
    doc["ga"]["population"] = 10;
    doc["ga"]["elites"] = 10;
    doc["stages"][1]["name"] = "";
    EXPECT_EQ(errorOf([&] { storage::recordedExperimentFromJson(doc, "manifest.json: experiment"); }), "");
}

TEST(ExperimentJson, SeedKeepsAllSixtyFourBits)
{
    json doc = presetDocument("layered");
    doc["seed"] = std::uint64_t{18446744073709551557ULL};
    const ExperimentConfig e = storage::experimentFromJson(json::parse(doc.dump()), "seed.json");
    EXPECT_EQ(e.seed, 18446744073709551557ULL);
    EXPECT_EQ(storage::toJson(e)["seed"].get<std::uint64_t>(), 18446744073709551557ULL);
}

TEST(ExperimentJson, AUsersWorldObstacleCountIsRefusedSayingItIsTheTasks)
{
    json doc = presetDocument("layered");
    doc["world"] = {{"haltSteps", 3}, {"obstacleCount", 10}};
    const std::string refused = "not a world key: the obstacle count is each stage's task.obstacles";
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "mine.json"); }),
              "mine.json: world.obstacleCount: " + refused);
    EXPECT_EQ(errorOf([&] { storage::parseExperiment(doc.dump(), "mine.json"); }),
              "mine.json: world.obstacleCount: " + refused);
    json set = presetDocument("layered");
    const json before = set;
    EXPECT_EQ(errorOf([&] { storage::applySetting(set, "world.obstacleCount=5"); }),
              "--set world.obstacleCount: " + refused);
    EXPECT_EQ(set, before);
}

TEST(ExperimentJson, ARecordedWorldObstacleCountIsSkipped)
{
    // What this tool wrote before the count was the task's alone: every world section held "obstacleCount": 10,
    // a value every trial replaced with its stage's task.obstacles.
    json doc = presetDocument("layered");
    doc["layoutOptions"]["conditionalReading"] = "raw";
    const ExperimentConfig today = storage::experimentFromJson(doc, "layered");
    doc["layoutOptions"].erase("conditionalReading");  // nor the reading's key then: raw
    doc["world"] = {{"haltSteps", today.world.haltSteps}, {"obstacleCount", 10}};
    const ExperimentConfig recorded = storage::recordedExperimentFromJson(doc, "manifest.json: experiment");
    expectSameExperiment(recorded, today);
    EXPECT_EQ(storage::toJson(recorded), storage::toJson(today));
    // Any other unknown key is still refused in a recorded experiment.
    doc["world"]["obstacleCuont"] = 10;
    EXPECT_EQ(errorOf([&] {
                  storage::recordedExperimentFromJson(doc, "m.json");
              }).rfind("m.json: world.obstacleCuont: unknown key", 0),
              0u);
}

// ---- settings ------------------------------------------------------------------------------------

// ---- layoutOptions.conditionalReading (SPEC A5 v3) ----------------------------------------------

TEST(ConditionalReading, APresetAndAUsersFileWithoutTheKeyReadBinary)
{
    const ExperimentConfig layered = storage::parseExperiment(storage::presetJson("layered"), "layered");
    EXPECT_EQ(layered.layoutOptions.conditionalReading, controller::ConditionalReading::Binary);
    EXPECT_EQ(storage::toJson(layered)["layoutOptions"]["conditionalReading"], "binary");
    // The learning stage's L1 reads L3's output through 0.5; the earlier stages have no such input.
    const evolution::StagePlan learning = evolution::planStage(layered, 2);
    EXPECT_EQ(learning.layout.layers[0].inputs[2].threshold, std::optional<double>(0.5));
    EXPECT_EQ(evolution::planStage(layered, 1).layout.layers, controller::l1l2Layout().layers);
    const ExperimentConfig minimal = storage::parseExperiment(R"({"stages": [{"name": "s"}]})", "min.json");
    EXPECT_EQ(minimal.layoutOptions.conditionalReading, controller::ConditionalReading::Binary);
}

TEST(ConditionalReading, ARecordedExperimentWithoutTheKeyWasWrittenBeforeItAndReadsRaw)
{
    json recorded = storage::toJson(storage::parseExperiment(storage::presetJson("layered"), "layered"));
    recorded["layoutOptions"].erase("conditionalReading");  // what every manifest before the key holds
    const ExperimentConfig old = storage::recordedExperimentFromJson(recorded, "manifest.json: experiment");
    EXPECT_EQ(old.layoutOptions.conditionalReading, controller::ConditionalReading::Raw);
    EXPECT_FALSE(evolution::planStage(old, 2).layout.layers[0].inputs[2].threshold);
    EXPECT_EQ(evolution::planStage(old, 2).layout.layers, controller::l1l2l3Layout().layers);
    // Written again, it says so; and a recorded "binary" stays binary.
    EXPECT_EQ(storage::toJson(old)["layoutOptions"]["conditionalReading"], "raw");
    recorded["layoutOptions"]["conditionalReading"] = "binary";
    EXPECT_EQ(storage::recordedExperimentFromJson(recorded, "m").layoutOptions.conditionalReading,
              controller::ConditionalReading::Binary);
    // The same document as a user's file takes the v3 default.
    recorded["layoutOptions"].erase("conditionalReading");
    EXPECT_EQ(storage::experimentFromJson(recorded, "mine.json").layoutOptions.conditionalReading,
              controller::ConditionalReading::Binary);
}

TEST(ConditionalReading, SetRawIsTheLabelledVariantAndAnInvalidValueNamesTheKey)
{
    json doc = presetDocument("layered");
    storage::applySetting(doc, R"(layoutOptions.conditionalReading="raw")");
    const ExperimentConfig raw = storage::experimentFromJson(doc, "layered with the command line's settings");
    EXPECT_EQ(raw.layoutOptions.conditionalReading, controller::ConditionalReading::Raw);
    EXPECT_EQ(evolution::planStage(raw, 2).layout.layers, controller::l1l2l3Layout().layers);
    json bad = presetDocument("layered");
    storage::applySetting(bad, R"(layoutOptions.conditionalReading="half")");
    EXPECT_EQ(
        errorOf([&] { storage::experimentFromJson(bad, "--experiment layered with the command line's settings"); }),
        "--experiment layered with the command line's settings: layoutOptions.conditionalReading: expected "
        "\"binary\" or \"raw\", got \"half\"");
}

TEST(ConditionalReading, RawAndBinaryDifferOnALearningTrialOfTheFullStack)
{
    json doc = presetDocument("layered");
    const ExperimentConfig binary = storage::experimentFromJson(doc, "binary");
    storage::applySetting(doc, R"(layoutOptions.conditionalReading="raw")");
    const ExperimentConfig raw = storage::experimentFromJson(doc, "raw");
    const evolution::StagePlan b = evolution::planStage(binary, 2);
    const evolution::StagePlan r = evolution::planStage(raw, 2);
    common::Rng rng(5);
    controller::ControllerGenome genome;
    for (const controller::LayerSpec& spec : b.layout.layers)
        genome.layers.push_back(evolution::randomLayer(spec.shape, rng));
    const controller::Controller binaryController = controller::Controller::build(b.layout, genome, binary.plasticity);
    const controller::Controller rawController = controller::Controller::build(r.layout, genome, raw.plasticity);
    int differ = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const evolution::TrialResult x = evolution::runTrial(binaryController, b.context, seed);
        const evolution::TrialResult y = evolution::runTrial(rawController, r.context, seed);
        EXPECT_EQ(x.target, y.target);  // the same trial
        if (x.meanDistance != y.meanDistance) ++differ;
    }
    EXPECT_EQ(differ, 3);
    // Stages without a layer-to-layer input run the same layout under both readings.
    EXPECT_EQ(evolution::planStage(binary, 0).layout, evolution::planStage(raw, 0).layout);
}

TEST(ApplySetting, NestedAndArrayPaths)
{
    json doc = presetDocument("layered");
    storage::applySetting(doc, "ga.mutationRate=0.02");
    storage::applySetting(doc, "stages.1.generations=50");
    storage::applySetting(doc, "world.collisionMode=slide");
    storage::applySetting(doc, "stages.0.retests.0.trials=20");
    storage::applySetting(doc, "stages.2.frozen=[\"phototaxis\"]");
    storage::applySetting(doc, "name=2");
    storage::applySetting(doc, "description=with = sign");
    const ExperimentConfig e = storage::experimentFromJson(doc, "layered");
    EXPECT_EQ(e.ga.mutationRate, 0.02);
    EXPECT_EQ(e.stages[0].generations, 100);
    EXPECT_EQ(e.stages[1].generations, 50);
    EXPECT_EQ(e.stages[2].generations, 100);
    EXPECT_EQ(e.world.collisionMode, sim::CollisionMode::Slide);
    EXPECT_EQ(e.stages[0].retests[0].trials, 20);
    EXPECT_EQ(e.stages[2].frozen, std::vector<std::string>{"phototaxis"});
    EXPECT_EQ(e.name, "2");
    EXPECT_EQ(e.description, "with = sign");
}

TEST(ApplySetting, DefaultsThatDependOnOtherKeysStayDefaults)
{
    // The task has no "steps": changing its kind must change the default steps with it.
    json doc = json::parse(R"({"stages": [{"name": "s", "controller": "L1+L2+L3", "task": {"kind": "phototaxis"}}]})");
    storage::applySetting(doc, "stages.0.task.kind=learning");
    EXPECT_FALSE(doc["stages"][0]["task"].contains("steps"));
    EXPECT_EQ(storage::experimentFromJson(doc, "d").stages[0].task.steps, 400);
    storage::applySetting(doc, "stages.0.stopRule={\"threshold\": 3, \"generations\": 2}");
    EXPECT_EQ(storage::experimentFromJson(doc, "d").stages[0].stopRule->generations, 2);
}

TEST(ApplySetting, UnknownPathsAreErrors)
{
    json doc = presetDocument("layered");
    const json before = doc;
    EXPECT_EQ(errorOf([&] { storage::applySetting(doc, "stages.7.generations=50"); }),
              "--set stages.7.generations: no such key (stages has 3 entries)");
    EXPECT_EQ(errorOf([&] { storage::applySetting(doc, "ga.mutationrate=0.1"); }),
              "--set ga.mutationrate: no such key (ga has keys aggregation, connectionAddFactor, elites, mutationRate, "
              "population, trials, weightSigma)");
    EXPECT_EQ(errorOf([&] { storage::applySetting(doc, "stages.x.generations=1"); }),
              "--set stages.x.generations: no such key (stages has 3 entries)");
    EXPECT_EQ(errorOf([&] { storage::applySetting(doc, "runs.3=1"); }), "--set runs.3: no such key (runs is 10)");
    EXPECT_EQ(errorOf([&] { storage::applySetting(doc, "stages.0.stopRule.threshold=1"); }),
              "--set stages.0.stopRule.threshold: no such key (stages.0.stopRule is null)");
    EXPECT_EQ(errorOf([&] { storage::applySetting(doc, "runs"); }),
              "--set runs: expected KEY=VALUE, e.g. ga.mutationRate=0.02");
    EXPECT_EQ(doc, before);
}

}  // namespace
