// tests/storage/json_io_test.cpp: experiments, settings, controllers, layers and checkpoints as JSON.
#include "storage/json_io.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "common/error.h"
#include "common/rng.h"
#include "controller/paper_layouts.h"
#include "storage/atomic_file.h"
#include "storage/presets.h"

namespace {

using nlohmann::json;
using evolution::ExperimentConfig;

// ---- helpers -------------------------------------------------------------------------------------

/// The error message of `f`, or "" if it did not throw common::Error.
template <typename F>
std::string errorOf(F&& f)
{
    try {
        f();
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

bool sameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

/// Bit-identical, or both NaN (JSON stores NaN as null, read back as the canonical quiet NaN).
bool sameValue(double a, double b) { return sameBits(a, b) || (std::isnan(a) && std::isnan(b)); }

#define EXPECT_SAME(a, b) EXPECT_TRUE(sameValue((a), (b))) << #a << " = " << (a) << " vs " << (b)

std::string tempPath(const std::string& name)
{
    return (std::filesystem::temp_directory_path() / ("le-json-io-" + std::to_string(::getpid()) + "-" + name)).string();
}

/// A finite double with random bits (every exponent, subnormals included).
double randomFinite(common::Rng& rng)
{
    for (;;) {
        const double value = std::bit_cast<double>(rng.nextU64());
        if (std::isfinite(value)) return value;
    }
}

/// A weight in [-2, 2], sometimes one of the awkward values (the ends, -0, a subnormal).
double randomWeight(common::Rng& rng)
{
    constexpr std::array<double, 6> kSpecial{-2.0, 2.0, -0.0, 0.0, 4.9406564584124654e-324, 0.1};
    if (rng.bernoulli(0.1)) return kSpecial[rng.below(kSpecial.size())];
    return rng.uniform(-2.0, 2.0);
}

controller::LayerGenome randomLayer(const controller::LayerShape& shape, common::Rng& rng)
{
    controller::LayerGenome layer;
    layer.shape = shape;
    for (int i = 0; i < controller::synapseCount(shape); ++i) {
        controller::SynapseGene g;
        g.plastic = shape.kind == controller::SynapseKind::Plastic ||
                    (shape.kind == controller::SynapseKind::Hybrid && rng.bernoulli(0.5));
        g.weight = randomWeight(rng);
        g.sign = rng.bernoulli(0.5) ? 1 : -1;
        g.rule = static_cast<controller::PlasticRule>(rng.below(4));
        g.rateIndex = static_cast<std::uint8_t>(rng.below(4));
        layer.synapses.push_back(g);
    }
    return layer;
}

/// A genome for `layout`, with a few random connections on each of its connection pairs.
controller::ControllerGenome randomGenome(const controller::ControllerLayout& layout, common::Rng& rng)
{
    controller::ControllerGenome genome;
    for (const auto& spec : layout.layers) genome.layers.push_back(randomLayer(spec.shape, rng));
    for (const auto& [from, to] : layout.connectionPairs) {
        controller::ConnectionLayer c;
        c.fromLayer = from;
        c.toLayer = to;
        const auto ends = controller::connectionEndpoints(layout, from, to);
        const auto count = rng.below(7);
        for (std::uint64_t k = 0; k < count; ++k) {
            c.connections.push_back(controller::Connection{static_cast<int>(rng.below(static_cast<std::uint64_t>(ends.sourceUnits))),
                                                           static_cast<int>(rng.below(static_cast<std::uint64_t>(ends.targetUnits))),
                                                           randomWeight(rng)});
        }
        genome.connectionLayers.push_back(c);
    }
    return genome;
}

void expectSameGenome(const controller::ControllerGenome& a, const controller::ControllerGenome& b)
{
    EXPECT_EQ(a, b);
    ASSERT_EQ(a.layers.size(), b.layers.size());
    for (std::size_t l = 0; l < a.layers.size(); ++l) {
        ASSERT_EQ(a.layers[l].synapses.size(), b.layers[l].synapses.size());
        for (std::size_t i = 0; i < a.layers[l].synapses.size(); ++i) {
            EXPECT_TRUE(sameBits(a.layers[l].synapses[i].weight, b.layers[l].synapses[i].weight)) << l << "/" << i;
        }
    }
    ASSERT_EQ(a.connectionLayers.size(), b.connectionLayers.size());
    for (std::size_t l = 0; l < a.connectionLayers.size(); ++l) {
        ASSERT_EQ(a.connectionLayers[l].connections.size(), b.connectionLayers[l].connections.size());
        for (std::size_t i = 0; i < a.connectionLayers[l].connections.size(); ++i) {
            EXPECT_TRUE(sameBits(a.connectionLayers[l].connections[i].weight, b.connectionLayers[l].connections[i].weight));
        }
    }
}

void expectSameTask(const evolution::TaskConfig& a, const evolution::TaskConfig& b)
{
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_EQ(a.obstacles, b.obstacles);
    EXPECT_SAME(a.targetAProbability, b.targetAProbability);
}

/// Every field of the experiment, one by one.
void expectSameExperiment(const ExperimentConfig& a, const ExperimentConfig& b)
{
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.paperSection, b.paperSection);
    EXPECT_EQ(a.description, b.description);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.runs, b.runs);
    EXPECT_EQ(a.ga.population, b.ga.population);
    EXPECT_EQ(a.ga.elites, b.ga.elites);
    EXPECT_EQ(a.ga.trials, b.ga.trials);
    EXPECT_EQ(a.ga.aggregation, b.ga.aggregation);
    EXPECT_SAME(a.ga.mutationRate, b.ga.mutationRate);
    EXPECT_SAME(a.ga.weightSigma, b.ga.weightSigma);
    EXPECT_SAME(a.ga.connectionAddFactor, b.ga.connectionAddFactor);
    const sim::WorldConfig& w = a.world;
    const sim::WorldConfig& v = b.world;
    EXPECT_SAME(w.arenaWidth, v.arenaWidth);
    EXPECT_SAME(w.arenaHeight, v.arenaHeight);
    EXPECT_SAME(w.robotRadius, v.robotRadius);
    EXPECT_SAME(w.wheelBase, v.wheelBase);
    EXPECT_SAME(w.maxWheelSpeed, v.maxWheelSpeed);
    EXPECT_SAME(w.controlPeriod, v.controlPeriod);
    EXPECT_EQ(w.physicsSubsteps, v.physicsSubsteps);
    EXPECT_EQ(w.velocityIterations, v.velocityIterations);
    EXPECT_EQ(w.positionIterations, v.positionIterations);
    EXPECT_EQ(w.continuousPhysics, v.continuousPhysics);
    EXPECT_EQ(w.collisionMode, v.collisionMode);
    EXPECT_EQ(w.haltSteps, v.haltSteps);
    EXPECT_EQ(w.obstacleCount, v.obstacleCount);
    EXPECT_SAME(w.obstacleMinSide, v.obstacleMinSide);
    EXPECT_SAME(w.obstacleMaxSide, v.obstacleMaxSide);
    EXPECT_EQ(w.placementAttempts, v.placementAttempts);
    EXPECT_SAME(w.irRange, v.irRange);
    EXPECT_SAME(w.irAngle, v.irAngle);
    EXPECT_SAME(w.lightFalloff, v.lightFalloff);
    EXPECT_SAME(w.lightSensorOffsetDeg, v.lightSensorOffsetDeg);
    EXPECT_EQ(w.lightOcclusion, v.lightOcclusion);
    EXPECT_SAME(w.lightClearance, v.lightClearance);
    EXPECT_SAME(w.lightSeparation, v.lightSeparation);
    EXPECT_SAME(w.robotClearance, v.robotClearance);
    EXPECT_SAME(w.robotLightDistance, v.robotLightDistance);
    EXPECT_SAME(w.touchMargin, v.touchMargin);
    EXPECT_SAME(w.sensorNoise, v.sensorNoise);
    EXPECT_SAME(w.motorNoise, v.motorNoise);
    EXPECT_EQ(a.plasticity.activity, b.plasticity.activity);
    EXPECT_SAME(a.plasticity.weightScale, b.plasticity.weightScale);
    EXPECT_SAME(a.plasticity.initialWeightMax, b.plasticity.initialWeightMax);
    EXPECT_EQ(a.layoutOptions.monoConditionalInFeedbackSlot, b.layoutOptions.monoConditionalInFeedbackSlot);
    EXPECT_EQ(a.layoutOptions.l2Bias, b.layoutOptions.l2Bias);
    EXPECT_EQ(a.layoutOptions.l2Hidden, b.layoutOptions.l2Hidden);
    EXPECT_EQ(a.layoutOptions.l3Kind, b.layoutOptions.l3Kind);
    EXPECT_EQ(a.layoutOptions.monoKind, b.layoutOptions.monoKind);
    ASSERT_EQ(a.stages.size(), b.stages.size());
    for (std::size_t s = 0; s < a.stages.size(); ++s) {
        const auto& x = a.stages[s];
        const auto& y = b.stages[s];
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.controller, y.controller);
        expectSameTask(x.task, y.task);
        EXPECT_EQ(x.generations, y.generations);
        EXPECT_EQ(x.inherit, y.inherit);
        EXPECT_EQ(x.frozen, y.frozen);
        EXPECT_EQ(x.connectionLayers, y.connectionLayers);
        ASSERT_EQ(x.stopRule.has_value(), y.stopRule.has_value());
        if (x.stopRule) {
            EXPECT_SAME(x.stopRule->threshold, y.stopRule->threshold);
            EXPECT_EQ(x.stopRule->generations, y.stopRule->generations);
        }
        ASSERT_EQ(x.retests.size(), y.retests.size());
        for (std::size_t r = 0; r < x.retests.size(); ++r) {
            EXPECT_EQ(x.retests[r].name, y.retests[r].name);
            expectSameTask(x.retests[r].task, y.retests[r].task);
            EXPECT_EQ(x.retests[r].trials, y.retests[r].trials);
            EXPECT_EQ(x.retests[r].lesion, y.retests[r].lesion);
        }
    }
}

/// An experiment with every field away from its default (and still valid).
ExperimentConfig unusualExperiment()
{
    ExperimentConfig e = storage::parseExperiment(storage::presetJson("merging-connections"), "merging-connections");
    e.name = "unusual \"quoted\" \\ name";
    e.id = "X9";
    e.paperSection = "9.9";
    e.description = "every field changed; unicode \u00e9";
    e.seed = std::numeric_limits<std::uint64_t>::max();
    e.runs = 3;
    e.ga = {8, 3, 7, evolution::Aggregation::Mean, 0.1 / 3.0, 0.3, 2.5};
    sim::WorldConfig& w = e.world;
    w.arenaWidth = 120.5;
    w.arenaHeight = 80.25;
    w.robotRadius = 3.0;
    w.wheelBase = 5.0;
    w.maxWheelSpeed = 15.0;
    w.controlPeriod = 0.05;
    w.physicsSubsteps = 2;
    w.velocityIterations = 9;
    w.positionIterations = 4;
    w.continuousPhysics = !sim::WorldConfig{}.continuousPhysics;
    w.collisionMode = sim::CollisionMode::Slide;
    w.haltSteps = 3;
    w.obstacleCount = 7;
    w.obstacleMinSide = 2.5;
    w.obstacleMaxSide = 5.5;
    w.placementAttempts = 999;
    w.irRange = 4.5;
    w.irAngle = 0.9;
    w.lightFalloff = 90.0;
    w.lightSensorOffsetDeg = 10.0;
    w.lightOcclusion = false;
    w.lightClearance = 14.0;
    w.lightSeparation = 29.0;
    w.robotClearance = 1.5;
    w.robotLightDistance = 16.0;
    w.touchMargin = 2.5;
    w.sensorNoise = 0.01;
    w.motorNoise = 0.02;
    e.plasticity = {controller::ActivityConvention::Mapped, 2.0, 0.05};
    e.layoutOptions = {true, false, 2, controller::SynapseKind::Plastic, controller::SynapseKind::Fixed};
    e.stages[0].task = {evolution::TaskKind::Phototaxis, 123, 0, 0.25};
    e.stages[0].generations = 7;
    e.stages[0].stopRule = evolution::StopRule{0.75, 4};
    e.stages[1].retests[1].lesion = {"avoidance", "phototaxis"};
    e.stages[1].retests[1].trials = 50;
    return e;
}

json presetDocument(const std::string& name) { return json::parse(storage::presetJson(name)); }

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
    expectSameExperiment(back, storage::experimentFromJson(json::parse(storage::dumpReadable(storage::toJson(back))),
                                                              "readable"));
}

TEST(ExperimentJson, WritesEveryFieldWithDefaults)
{
    const json j = storage::toJson(storage::parseExperiment(R"({"stages": [{"name": "s"}]})", "min.json"));
    EXPECT_EQ(j["world"].size(), 28u);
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

TEST(ExperimentJson, UnknownKeyNamesThePath)
{
    json doc = presetDocument("layered");
    doc["stages"][1]["task"]["kindd"] = "learning";
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "layered.json"); }),
              "layered.json: stages[1].task.kindd: unknown key; expected one of kind, steps, obstacles, targetAProbability");
    doc = presetDocument("layered");
    doc["gaa"] = json::object();
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "layered.json"); }).rfind(
                  "layered.json: gaa: unknown key; expected one of name, id, ", 0),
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
    EXPECT_EQ(parseWith("/world/lightOcclusion", "yes"), "x.json: world.lightOcclusion: expected true or false, got \"yes\"");
    EXPECT_EQ(parseWith("/world/irRange", "4"), "x.json: world.irRange: expected a number, got \"4\"");
    EXPECT_EQ(parseWith("/ga/mutationRate", std::numeric_limits<double>::quiet_NaN()),
              "x.json: ga.mutationRate: expected a finite number, got NaN");
    EXPECT_EQ(parseWith("/ga/mutationRate", std::numeric_limits<double>::infinity()),
              "x.json: ga.mutationRate: expected a finite number, got infinity");
    EXPECT_EQ(parseWith("/stages/1/frozen", "phototaxis"), "x.json: stages[1].frozen: expected a list, got \"phototaxis\"");
    EXPECT_EQ(parseWith("/stages/1/frozen/0", 3), "x.json: stages[1].frozen[0]: expected a string, got 3");
    EXPECT_EQ(parseWith("/seed", -1), "x.json: seed: expected an unsigned 64-bit integer, got -1");
    EXPECT_EQ(parseWith("/stages/0/controller", "L2"),
              "x.json: stages[0].controller: expected one of \"mono\", \"mono-conditional\", \"L1\", \"L1+L2\", "
              "\"L1+L2+L3\", got \"L2\"");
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
    const std::string error = errorOf([] { storage::parseExperiment("{\n  \"runs\": 3,\n  \"ga\": {,}\n}", "bad.json"); });
    EXPECT_EQ(error.rfind("bad.json: not valid JSON: ", 0), 0u) << error;
    EXPECT_NE(error.find("line 3"), std::string::npos) << error;
}

TEST(ExperimentJson, SeedKeepsAllSixtyFourBits)
{
    json doc = presetDocument("layered");
    doc["seed"] = std::uint64_t{18446744073709551557ULL};
    const ExperimentConfig e = storage::experimentFromJson(json::parse(doc.dump()), "seed.json");
    EXPECT_EQ(e.seed, 18446744073709551557ULL);
    EXPECT_EQ(storage::toJson(e)["seed"].get<std::uint64_t>(), 18446744073709551557ULL);
}

// ---- settings ------------------------------------------------------------------------------------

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

// ---- controllers and layers ----------------------------------------------------------------------

storage::ControllerFile randomControllerFile(common::Rng& rng)
{
    storage::ControllerFile file;
    file.layout = controller::paperLayout("L1+L2+L3");
    file.layoutName = "L1+L2+L3";
    file.genome = randomGenome(file.layout, rng);
    file.frozen = {"phototaxis", "avoidance"};
    file.plasticity = {controller::ActivityConvention::Mapped, 2.0, 0.05};
    file.experiment = storage::toJson(storage::parseExperiment(storage::presetJson("layered"), "layered"));
    file.stage = 2;
    file.task = evolution::defaultTask(evolution::TaskKind::Learning, 10);
    file.fitness = randomFinite(rng);
    for (int i = 0; i < 5; ++i) {
        file.trialSeeds.push_back(i == 0 ? std::numeric_limits<std::uint64_t>::max() : rng.nextU64());
        evolution::TrialResult t;
        t.fitness = randomFinite(rng);
        t.meanDistance = rng.uniform(0.0, 141.0);
        t.rightTouches = static_cast<int>(rng.below(20));
        t.wrongTouches = static_cast<int>(rng.below(20));
        t.collisions = static_cast<int>(rng.below(100));
        t.target = rng.bernoulli(0.5) ? sim::LightId::A : sim::LightId::B;
        file.trials.push_back(t);
    }
    return file;
}

void expectSameControllerFile(const storage::ControllerFile& a, const storage::ControllerFile& b)
{
    EXPECT_EQ(a.layout, b.layout);
    EXPECT_EQ(a.layoutName, b.layoutName);
    expectSameGenome(a.genome, b.genome);
    EXPECT_EQ(a.frozen, b.frozen);
    EXPECT_EQ(a.plasticity.activity, b.plasticity.activity);
    EXPECT_SAME(a.plasticity.weightScale, b.plasticity.weightScale);
    EXPECT_SAME(a.plasticity.initialWeightMax, b.plasticity.initialWeightMax);
    EXPECT_EQ(a.experiment, b.experiment);
    EXPECT_EQ(a.stage, b.stage);
    expectSameTask(a.task, b.task);
    EXPECT_SAME(a.fitness, b.fitness);
    EXPECT_EQ(a.trialSeeds, b.trialSeeds);
    ASSERT_EQ(a.trials.size(), b.trials.size());
    for (std::size_t i = 0; i < a.trials.size(); ++i) {
        EXPECT_SAME(a.trials[i].fitness, b.trials[i].fitness);
        EXPECT_SAME(a.trials[i].meanDistance, b.trials[i].meanDistance);
        EXPECT_EQ(a.trials[i].rightTouches, b.trials[i].rightTouches);
        EXPECT_EQ(a.trials[i].wrongTouches, b.trials[i].wrongTouches);
        EXPECT_EQ(a.trials[i].collisions, b.trials[i].collisions);
        EXPECT_EQ(a.trials[i].target, b.trials[i].target);
    }
}

TEST(ControllerJson, RandomFilesRoundTripBitwise)
{
    common::Rng rng(20260101);
    const std::string path = tempPath("controller.json");
    for (int trial = 0; trial < 20; ++trial) {
        const storage::ControllerFile file = randomControllerFile(rng);
        storage::saveController(path, file);
        const storage::ControllerFile back = storage::loadController(path);
        expectSameControllerFile(file, back);
        // Writing again gives the same bytes: the format is canonical.
        EXPECT_EQ(storage::dumpReadable(storage::toJson(back)), storage::readFile(path));
    }
    std::filesystem::remove(path);
}

TEST(ControllerJson, EveryPaperLayoutRoundTrips)
{
    common::Rng rng(7);
    for (const std::string& name : controller::paperLayoutNames()) {
        SCOPED_TRACE(name);
        const controller::ControllerLayout layout = controller::paperLayout(name);
        EXPECT_EQ(storage::layoutFromJson(json::parse(storage::toJson(layout).dump()), "layout.json"), layout);
        const controller::ControllerGenome genome = randomGenome(layout, rng);
        expectSameGenome(storage::genomeFromJson(json::parse(storage::toJson(genome).dump()), "genome.json"), genome);
    }
}

TEST(ControllerJson, SynapsesAreWrittenReadably)
{
    controller::ControllerGenome genome;
    controller::LayerGenome layer;
    layer.shape = {1, 0, 1, controller::SynapseKind::Hybrid, false};
    layer.synapses = {controller::SynapseGene{true, 1.25, -1, controller::PlasticRule::Covariance, 2}};
    genome.layers.push_back(layer);
    const json synapse = storage::toJson(genome)["layers"][0]["synapses"][0];
    EXPECT_EQ(synapse, json::parse(R"({"plastic": true, "weight": 1.25, "sign": -1, "rule": "cov", "rate": 0.7})"));
}

TEST(ControllerJson, WrongGeneCountNamesLayerAndCounts)
{
    common::Rng rng(3);
    json j = storage::toJson(randomControllerFile(rng));
    j["genome"]["layers"][1]["synapses"].erase(0);
    EXPECT_EQ(errorOf([&] { storage::controllerFromJson(j, "c.json"); }),
              "c.json: genome.layers[1]: expected 12 synapses, got 11");
}

TEST(ControllerJson, BadGenesAndMismatchesAreRefused)
{
    common::Rng rng(4);
    const json good = storage::toJson(randomControllerFile(rng));
    const auto errorWith = [&](const char* pointer, json value) {
        json j = good;
        j[json::json_pointer(pointer)] = std::move(value);
        return errorOf([&] { storage::controllerFromJson(j, "c.json"); });
    };
    EXPECT_EQ(errorWith("/genome/layers/0/synapses/3/rate", 0.5),
              "c.json: genome.layers[0].synapses[3].rate: expected one of 0, 0.3, 0.7, 1, got 0.5");
    EXPECT_EQ(errorWith("/genome/layers/0/synapses/3/weight", 2.5),
              "c.json: genome.layers[0].synapses[3].weight: expected a number in [-2, 2], got 2.5");
    EXPECT_EQ(errorWith("/genome/layers/0/synapses/3/sign", 0), "c.json: genome.layers[0].synapses[3].sign: expected -1 or 1, got 0");
    EXPECT_EQ(errorWith("/genome/layers/0/synapses/3/rule", "oja"),
              "c.json: genome.layers[0].synapses[3].rule: expected one of \"hebb\", \"post\", \"pre\", \"cov\", got \"oja\"");
    EXPECT_NE(errorWith("/genome/layers/0/synapses/3/plastic", true).find("c.json: genome.layers[0]: synapse 3"),
              std::string::npos);
    EXPECT_EQ(errorWith("/format", "layered-evolution-checkpoint"),
              "c.json: format: expected \"layered-evolution-controller\", got \"layered-evolution-checkpoint\" (not a file of "
              "this kind)");
    EXPECT_EQ(errorWith("/version", 2), "c.json: version: unsupported version 2; this build reads version 1");
    EXPECT_EQ(errorWith("/frozen/0", "learnin"), "c.json: frozen[0]: no layer named 'learnin' in the layout");
    EXPECT_EQ(errorWith("/genome/connectionLayers/0/connections", json::array({{{"source", 99}, {"target", 0}, {"weight", 1}}})),
              "c.json: genome.connectionLayers[0].connections[0].source: expected an integer in 0..5, got 99");
    EXPECT_EQ(errorWith("/genome/connectionLayers/0/fromLayer", 0),
              "c.json: genome.connectionLayers[0]: the layout allows no connection layer from layer 0 to layer 1");
    EXPECT_EQ(errorWith("/layout/layers/1/shape/kind", "hybrid"),
              "c.json: genome.layers[1].shape: differs from the shape of layout layer 1 'avoidance'");
    EXPECT_EQ(errorWith("/trials", json::array()), "c.json: trials: expected 5 entries (one per trial seed), got 0");
    EXPECT_EQ(errorWith("/genome/layers/2/synapsess", json::array()),
              "c.json: genome.layers[2].synapsess: unknown key; expected one of shape, synapses");
    const std::string layoutError = errorWith("/layout/motorLayer", 7);
    EXPECT_EQ(layoutError.rfind("c.json: layout: ", 0), 0u) << layoutError;
}

TEST(ControllerJson, LoadNamesTheFileOnTruncation)
{
    common::Rng rng(5);
    const std::string path = tempPath("truncated-controller.json");
    const std::string text = storage::dumpReadable(storage::toJson(randomControllerFile(rng)));
    storage::writeFileAtomic(path, text.substr(0, text.size() / 3));
    const std::string error = errorOf([&] { storage::loadController(path); });
    EXPECT_EQ(error.rfind(path + ": not valid JSON (truncated or corrupted?) at byte ", 0), 0u) << error;
    std::filesystem::remove(path);
    EXPECT_EQ(errorOf([&] { storage::loadController(path); }), "cannot read " + path + ": No such file or directory");
}

TEST(LayerJson, RoundTripsBitwise)
{
    common::Rng rng(11);
    const controller::ControllerLayout layout = controller::paperLayout("L1+L2+L3");
    const std::string path = tempPath("layer.json");
    for (const auto& spec : layout.layers) {
        storage::LayerFile file;
        file.spec = spec;
        file.genome = randomLayer(spec.shape, rng);
        file.provenance = {{"experiment", "layered"}, {"run", 3}, {"fitness", 0.5}};
        storage::saveLayer(path, file);
        const storage::LayerFile back = storage::loadLayer(path);
        EXPECT_EQ(back.spec, file.spec);
        EXPECT_EQ(back.genome, file.genome);
        for (std::size_t i = 0; i < file.genome.synapses.size(); ++i) {
            EXPECT_TRUE(sameBits(back.genome.synapses[i].weight, file.genome.synapses[i].weight));
        }
        EXPECT_EQ(back.provenance, file.provenance);
    }
    json j = json::parse(storage::readFile(path));
    j["synapses"].push_back(j["synapses"][0]);
    EXPECT_EQ(errorOf([&] { storage::layerFromJson(j, "l.json"); }), "l.json: synapses: expected 10 synapses, got 11");
    j = json::parse(storage::readFile(path));
    j["inputs"].erase(0);
    EXPECT_EQ(errorOf([&] { storage::layerFromJson(j, "l.json"); }),
              "l.json: inputs: expected 3 entries (one per shape input), got 2");
    std::filesystem::remove(path);
}

// ---- checkpoints ---------------------------------------------------------------------------------

evolution::StageResult randomStageResult(const ExperimentConfig& e, int stage, common::Rng& rng)
{
    evolution::StageResult s;
    s.stage = stage;
    s.best = randomGenome(evolution::stageLayout(e, stage), rng);
    s.bestFitness = randomFinite(rng);
    s.finalMean = rng.uniform(-3.0, 3.0);
    for (int i = 0; i < 5; ++i) {
        evolution::TrialResult t;
        t.fitness = randomFinite(rng);
        t.meanDistance = randomFinite(rng);
        t.rightTouches = static_cast<int>(rng.below(9));
        t.target = i % 2 == 0 ? sim::LightId::B : sim::LightId::A;
        s.bestTrials.push_back(t);
        s.bestTrialSeeds.push_back(rng.nextU64());
    }
    s.generations = 100;
    s.retests.push_back({"learning", randomFinite(rng), randomFinite(rng), randomFinite(rng), randomFinite(rng),
                         randomFinite(rng), 500});
    return s;
}

evolution::RunState randomState(const ExperimentConfig& e, common::Rng& rng)
{
    evolution::RunState state;
    state.run = 7;
    state.seed = std::numeric_limits<std::uint64_t>::max() - 2;
    state.stage = 3;
    state.generation = 42;
    state.stopStreak = 2;
    state.evaluations = 123456789012345;
    for (int i = 0; i < 30; ++i) state.population.push_back(randomGenome(evolution::stageLayout(e, 3), rng));
    state.current = randomStageResult(e, 3, rng);
    for (int s = 0; s < 3; ++s) state.finished.push_back(randomStageResult(e, s, rng));
    for (int g = 0; g < 40; ++g) {
        evolution::GenerationStats h;
        h.run = 7;
        h.stage = g / 10;
        h.generation = g % 10;
        h.best = randomFinite(rng);
        h.mean = randomFinite(rng);
        h.median = randomFinite(rng);
        h.worst = randomFinite(rng);
        h.bestMeanDistance = randomFinite(rng);
        h.bestRightTouches = randomFinite(rng);
        h.bestWrongTouches = randomFinite(rng);
        h.bestCollisions = randomFinite(rng);
        h.nonFinite = static_cast<int>(rng.below(30));
        h.meanConnections = {randomFinite(rng), rng.uniform(0.0, 5.0)};
        h.evaluations = static_cast<std::int64_t>(rng.below(1000000000000ULL));
        h.seconds = rng.uniform(0.0, 10.0);
        state.history.push_back(h);
    }
    // A generation where every genome was non-finite: its statistics are NaN, stored as null.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    state.history.back().best = nan;
    state.history.back().mean = nan;
    state.history.back().median = nan;
    state.history.back().worst = nan;
    state.history.back().nonFinite = 30;
    return state;
}

void expectSameStageResult(const evolution::StageResult& a, const evolution::StageResult& b)
{
    EXPECT_EQ(a.stage, b.stage);
    expectSameGenome(a.best, b.best);
    EXPECT_SAME(a.bestFitness, b.bestFitness);
    EXPECT_SAME(a.finalMean, b.finalMean);
    ASSERT_EQ(a.bestTrials.size(), b.bestTrials.size());
    for (std::size_t i = 0; i < a.bestTrials.size(); ++i) {
        EXPECT_SAME(a.bestTrials[i].fitness, b.bestTrials[i].fitness);
        EXPECT_SAME(a.bestTrials[i].meanDistance, b.bestTrials[i].meanDistance);
        EXPECT_EQ(a.bestTrials[i].rightTouches, b.bestTrials[i].rightTouches);
        EXPECT_EQ(a.bestTrials[i].target, b.bestTrials[i].target);
    }
    EXPECT_EQ(a.bestTrialSeeds, b.bestTrialSeeds);
    EXPECT_EQ(a.generations, b.generations);
    ASSERT_EQ(a.retests.size(), b.retests.size());
    for (std::size_t i = 0; i < a.retests.size(); ++i) {
        EXPECT_EQ(a.retests[i].name, b.retests[i].name);
        EXPECT_SAME(a.retests[i].mean, b.retests[i].mean);
        EXPECT_SAME(a.retests[i].worstOf5Mean, b.retests[i].worstOf5Mean);
        EXPECT_SAME(a.retests[i].meanDistance, b.retests[i].meanDistance);
        EXPECT_SAME(a.retests[i].meanRightTouches, b.retests[i].meanRightTouches);
        EXPECT_SAME(a.retests[i].meanWrongTouches, b.retests[i].meanWrongTouches);
        EXPECT_EQ(a.retests[i].trials, b.retests[i].trials);
    }
}

void expectSameState(const evolution::RunState& a, const evolution::RunState& b)
{
    EXPECT_EQ(a.run, b.run);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.stage, b.stage);
    EXPECT_EQ(a.generation, b.generation);
    EXPECT_EQ(a.stopStreak, b.stopStreak);
    EXPECT_EQ(a.evaluations, b.evaluations);
    ASSERT_EQ(a.population.size(), b.population.size());
    for (std::size_t i = 0; i < a.population.size(); ++i) expectSameGenome(a.population[i], b.population[i]);
    ASSERT_EQ(a.current.has_value(), b.current.has_value());
    if (a.current) expectSameStageResult(*a.current, *b.current);
    ASSERT_EQ(a.finished.size(), b.finished.size());
    for (std::size_t i = 0; i < a.finished.size(); ++i) expectSameStageResult(a.finished[i], b.finished[i]);
    ASSERT_EQ(a.history.size(), b.history.size());
    for (std::size_t i = 0; i < a.history.size(); ++i) {
        const auto& x = a.history[i];
        const auto& y = b.history[i];
        EXPECT_EQ(x.run, y.run);
        EXPECT_EQ(x.stage, y.stage);
        EXPECT_EQ(x.generation, y.generation);
        EXPECT_SAME(x.best, y.best);
        EXPECT_SAME(x.mean, y.mean);
        EXPECT_SAME(x.median, y.median);
        EXPECT_SAME(x.worst, y.worst);
        EXPECT_SAME(x.bestMeanDistance, y.bestMeanDistance);
        EXPECT_SAME(x.bestRightTouches, y.bestRightTouches);
        EXPECT_SAME(x.bestWrongTouches, y.bestWrongTouches);
        EXPECT_SAME(x.bestCollisions, y.bestCollisions);
        EXPECT_EQ(x.nonFinite, y.nonFinite);
        ASSERT_EQ(x.meanConnections.size(), y.meanConnections.size());
        for (std::size_t k = 0; k < x.meanConnections.size(); ++k) EXPECT_SAME(x.meanConnections[k], y.meanConnections[k]);
        EXPECT_EQ(x.evaluations, y.evaluations);
        EXPECT_SAME(x.seconds, y.seconds);
    }
}

class CheckpointJson : public ::testing::Test {
protected:
    void SetUp() override { m_path = tempPath("checkpoint-" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name())); }
    void TearDown() override { std::filesystem::remove(m_path); }

    ExperimentConfig m_experiment =
        storage::parseExperiment(storage::presetJson("merging-connections"), "merging-connections");
    common::Rng m_rng{99};
    std::string m_path;
};

TEST_F(CheckpointJson, RoundTripsBitwise)
{
    const evolution::RunState state = randomState(m_experiment, m_rng);
    storage::saveCheckpoint(m_path, state, m_experiment);
    const evolution::RunState back = storage::loadCheckpoint(m_path, m_experiment);
    expectSameState(state, back);
    EXPECT_TRUE(std::isnan(back.history.back().best));
    EXPECT_EQ(storage::checkpointToJson(back, m_experiment), storage::checkpointToJson(state, m_experiment));
}

TEST_F(CheckpointJson, FreshStateRoundTrips)
{
    evolution::RunState state;
    state.seed = 5;
    storage::saveCheckpoint(m_path, state, m_experiment);
    const evolution::RunState back = storage::loadCheckpoint(m_path, m_experiment);
    expectSameState(state, back);
    EXPECT_FALSE(back.current.has_value());
}

TEST_F(CheckpointJson, FlippedDigitIsRefusedByTheChecksum)
{
    storage::saveCheckpoint(m_path, randomState(m_experiment, m_rng), m_experiment);
    std::string text = storage::readFile(m_path);
    const std::size_t state = text.find("\"state\"");
    ASSERT_NE(state, std::string::npos);
    const std::size_t weight = text.find("\"weight\":", state);
    ASSERT_NE(weight, std::string::npos);
    const std::size_t digit = text.find_first_of("0123456789", weight);
    // Up one (9 down to 8): never a leading zero, so the text stays valid JSON.
    text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
    storage::writeFileAtomic(m_path, text);
    EXPECT_EQ(errorOf([&] { storage::loadCheckpoint(m_path, m_experiment); }),
              m_path + ": checksum mismatch: the checkpoint is corrupted; it was not used");
}

TEST_F(CheckpointJson, TruncatedFileIsRefused)
{
    storage::saveCheckpoint(m_path, randomState(m_experiment, m_rng), m_experiment);
    const std::string text = storage::readFile(m_path);
    storage::writeFileAtomic(m_path, text.substr(0, text.size() / 2));
    const std::string error = errorOf([&] { storage::loadCheckpoint(m_path, m_experiment); });
    EXPECT_EQ(error.rfind(m_path + ": not valid JSON (truncated or corrupted?) at byte ", 0), 0u) << error;
}

TEST_F(CheckpointJson, AnotherExperimentIsRefused)
{
    storage::saveCheckpoint(m_path, randomState(m_experiment, m_rng), m_experiment);
    ExperimentConfig other = m_experiment;
    other.ga.mutationRate = 0.02;
    EXPECT_EQ(errorOf([&] { storage::loadCheckpoint(m_path, other); }),
              m_path + ": written for a different experiment configuration");
}

TEST_F(CheckpointJson, UnknownVersionIsRefused)
{
    json j = storage::checkpointToJson(randomState(m_experiment, m_rng), m_experiment);
    j["version"] = 2;
    EXPECT_EQ(errorOf([&] { storage::checkpointFromJson(j, m_experiment, "ck.json"); }),
              "ck.json: version: unsupported version 2; this build reads version 1");
    j = storage::checkpointToJson(randomState(m_experiment, m_rng), m_experiment);
    j["format"] = "layered-evolution-controller";
    EXPECT_EQ(errorOf([&] { storage::checkpointFromJson(j, m_experiment, "ck.json"); }).rfind("ck.json: format: ", 0), 0u);
}

TEST_F(CheckpointJson, HeaderHoldsHexHashes)
{
    const json j = storage::checkpointToJson(evolution::RunState{}, m_experiment);
    char expected[17];
    std::snprintf(expected, sizeof expected, "%016llx",
                  static_cast<unsigned long long>(storage::fnv1a64(storage::toJson(m_experiment).dump())));
    EXPECT_EQ(j["experimentHash"], std::string(expected));
    std::snprintf(expected, sizeof expected, "%016llx", static_cast<unsigned long long>(storage::fnv1a64(j["state"].dump())));
    EXPECT_EQ(j["checksum"], std::string(expected));
    EXPECT_EQ(j["format"], "layered-evolution-checkpoint");
    EXPECT_EQ(j["version"], storage::kCheckpointFormatVersion);
}

// ---- hostile input ---------------------------------------------------------------------------------

TEST(HostileInput, AbsurdSizesAreRefusedNamingTheFieldAndTheRange)
{
    json doc = presetDocument("layered");
    doc["ga"]["population"] = 1000000000;
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: ga.population = 1e+09: expected an even number in 2..100000");
    doc = presetDocument("layered");
    doc["ga"]["trials"] = 1000000000;
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: ga.trials = 1e+09: expected 1..100000");
    doc = presetDocument("layered");
    doc["stages"][2]["generations"] = 2000000000;
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: stages[2] 'learning'.generations = 2000000000: expected 1..1000000");
    doc = presetDocument("layered");
    doc["stages"][0]["retests"][0]["trials"] = 1000000000;
    EXPECT_NE(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }).find("'photo-free'.trials: expected 1..1000000"),
              std::string::npos);
    doc = presetDocument("layered");
    doc["stages"][0]["task"]["steps"] = 1e12;
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }).rfind("x.json: stages[0].task.steps: expected an integer", 0), 0u);
}

TEST(HostileInput, AMillionLayersAreRefusedBeforeAnyIsRead)
{
    common::Rng rng(3);
    storage::ControllerFile file;
    file.layout = controller::paperLayout("L1", {});
    file.genome = randomGenome(file.layout, rng);
    json j = storage::toJson(file);
    j["genome"]["layers"] = json::array();
    for (int i = 0; i < 1000000; ++i) j["genome"]["layers"].push_back(nullptr);  // not one valid layer
    EXPECT_EQ(errorOf([&] { storage::controllerFromJson(j, "c.json"); }),
              "c.json: genome.layers: expected at most 1000 entries, got 1000000");
}

TEST(HostileInput, NonFiniteNumbersAreRefusedAndNamedAsSuch)
{
    // JSON has no literal for infinity or NaN; a number beyond a double's range is a syntax error.
    EXPECT_EQ(errorOf([] { storage::parseExperiment(R"({"ga": {"mutationRate": 1e999}, "stages": [{}]})", "x.json"); }),
              "x.json: not valid JSON: number overflow parsing '1e999'");
    EXPECT_EQ(errorOf([] { storage::parseController(R"({"format": -1e400})", "c.json"); }),
              "c.json: not valid JSON: number overflow parsing '-1e400'");
    // The fuzzer's first finding: nlohmann reports this as out_of_range, which escaped every file reader.
    EXPECT_EQ(errorOf([] { storage::parseLayer(R"({"synapses": [{"weight": 3e308e1}]})", "l.json"); }).rfind(
                  "l.json: not valid JSON", 0),
              0u);
    EXPECT_EQ(errorOf([] { storage::parseLayer(R"({"synapses": [{"weight": 1e309}]})", "l.json"); }),
              "l.json: not valid JSON: number overflow parsing '1e309'");
    const ExperimentConfig tiny = storage::parseExperiment(storage::presetJson("monolithic"), "monolithic");
    EXPECT_EQ(errorOf([&] { storage::parseCheckpoint(R"({"state": {"seed": 1e999}})", tiny, "ck.json"); }),
              "ck.json: not valid JSON: number overflow parsing '1e999'");
    EXPECT_NE(errorOf([] { storage::parseExperiment(R"({"ga": {"mutationRate": NaN}, "stages": [{}]})", "x.json"); })
                  .find("x.json: not valid JSON"),
              std::string::npos);
    // As a --set value it is not JSON, so it is the string "1e999", which is not a number.
    json doc = presetDocument("layered");
    EXPECT_EQ(errorOf([&] {
                  storage::applySetting(doc, "ga.weightSigma=1e999");
                  storage::experimentFromJson(doc, "--set");
              }),
              "--set: ga.weightSigma: expected a number, got \"1e999\"");
    // A document built in code can hold them; they are named, not printed as null.
    doc = presetDocument("layered");
    doc["ga"]["mutationRate"] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: ga.mutationRate: expected a finite number, got infinity");
    doc["ga"]["mutationRate"] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: ga.mutationRate: expected a finite number, got NaN");
    doc = presetDocument("layered");
    doc["runs"] = -std::numeric_limits<double>::infinity();
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: runs: expected an integer in 1..100000, got -infinity");
}

TEST(HostileInput, DeepNestingIsRefusedBeforeParsing)
{
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    EXPECT_EQ(errorOf([&] { storage::parseExperiment(deep, "deep.json"); }),
              "deep.json: nested deeper than 64 levels of lists and objects at byte 65 (no file of this project is)");
    EXPECT_EQ(errorOf([&] { storage::parseController(deep, "deep.json"); }),
              "deep.json: nested deeper than 64 levels of lists and objects at byte 65 (no file of this project is)");
    json doc = presetDocument("layered");
    EXPECT_EQ(errorOf([&] { storage::applySetting(doc, "description=" + deep); }),
              "--set description: nested deeper than 64 levels of lists and objects at byte 65 (no file of this project is)");
    // Brackets inside strings do not count; 64 levels do.
    const std::string quoted = "{\"stages\": [{\"name\": \"" + std::string(1000, '[') + "\\\"\"}]}";
    EXPECT_EQ(storage::parseExperiment(quoted, "q.json").stages[0].name, std::string(1000, '[') + "\"");
    const std::string sixtyFour = std::string(64, '[') + std::string(64, ']');
    EXPECT_NO_THROW(storage::parseJsonText(sixtyFour, "ok.json"));
    EXPECT_THROW(storage::parseJsonText("[" + sixtyFour + "]", "deep.json"), common::Error);
}

class ResumableCheckpoint : public ::testing::Test {
protected:
    std::string errorFor(const evolution::RunState& state) const
    {
        return errorOf([&] { storage::checkpointFromJson(storage::checkpointToJson(state, m_experiment), m_experiment, "ck.json"); });
    }

    ExperimentConfig m_experiment =
        storage::parseExperiment(storage::presetJson("merging-connections"), "merging-connections");
    common::Rng m_rng{5};
};

TEST_F(ResumableCheckpoint, AConsistentStateIsAccepted)
{
    EXPECT_EQ(errorFor(randomState(m_experiment, m_rng)), "");
}

TEST_F(ResumableCheckpoint, FinishedStagesMustBeTheEarlierOnesInOrder)
{
    evolution::RunState state = randomState(m_experiment, m_rng);
    state.finished.pop_back();
    EXPECT_EQ(errorFor(state), "ck.json: state.finished: expected 3 entries (one per stage before state.stage 3), got 2");
    state = randomState(m_experiment, m_rng);
    state.stage = 1;  // the population is still stage 3's: the stage's layout is checked first
    state.finished.resize(1);
    state.current.reset();
    state.population.clear();
    state.generation = 0;
    EXPECT_EQ(errorFor(state), "");
    state.finished[0] = randomState(m_experiment, m_rng).finished[1];
    EXPECT_EQ(errorFor(state), "ck.json: state.finished[0].stage: expected 0, got 1");
}

TEST_F(ResumableCheckpoint, APopulationOfTheWrongSizeIsRefused)
{
    evolution::RunState state = randomState(m_experiment, m_rng);
    state.population.pop_back();
    EXPECT_EQ(errorFor(state), "ck.json: state.population: expected 30 genomes (ga.population), got 29");
    state.population.clear();
    EXPECT_EQ(errorFor(state), "ck.json: state.population: expected 30 genomes (ga.population), got 0");
}

TEST_F(ResumableCheckpoint, CurrentAndGenerationMustAgree)
{
    evolution::RunState state = randomState(m_experiment, m_rng);
    state.current.reset();
    EXPECT_EQ(errorFor(state), "ck.json: state.current: missing after generation 41");
    state = randomState(m_experiment, m_rng);
    state.generation = 100;
    EXPECT_EQ(errorFor(state), "ck.json: state.generation: expected 0..99 (stage 3 has 100 generations), got 100");
}

TEST_F(ResumableCheckpoint, AGenomeThatCannotBuildIsRefusedNamingIt)
{
    evolution::RunState state = randomState(m_experiment, m_rng);
    ASSERT_FALSE(state.population[4].connectionLayers.empty());
    state.population[4].connectionLayers.push_back(state.population[4].connectionLayers.front());
    const std::string error = errorFor(state);
    EXPECT_EQ(error.rfind("ck.json: state.population[4]: ", 0), 0u) << error;
}

TEST(Fnv1a64, KnownValues)
{
    EXPECT_EQ(storage::fnv1a64(""), 0xcbf29ce484222325ULL);
    EXPECT_EQ(storage::fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
    EXPECT_EQ(storage::fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(DumpReadable, KeepsScalarContainersOnOneLine)
{
    const json j = json::parse(R"({"a": [1, 2, 3], "b": {"c": {"d": true, "e": 0.1}}, "f": [[1, 0], [2, 1]], "g": []})");
    EXPECT_EQ(storage::dumpReadable(j),
              "{\n  \"a\": [1, 2, 3],\n  \"b\": {\n    \"c\": {\"d\": true, \"e\": 0.1}\n  },\n"
              "  \"f\": [\n    [1, 0],\n    [2, 1]\n  ],\n  \"g\": []\n}\n");
    EXPECT_EQ(json::parse(storage::dumpReadable(j)), j);
}

} // namespace

// ---- evaluation batch settings (what cluster::MpiEvaluator ships) ----------------------------------

TEST(BatchSettingsJson, RoundTripsEveryFieldBitExactly)
{
    const ExperimentConfig e = storage::parseExperiment(storage::presetJson("merging-connections"), "preset");
    const controller::ControllerLayout layout = evolution::stageLayout(e, 3);
    evolution::EvaluationBatch batch;
    batch.layout = &layout;
    batch.plasticity.activity = controller::ActivityConvention::Mapped;
    batch.plasticity.weightScale = 0.1 + 0.2;  // not a short decimal: must come back to the same bits
    batch.context = evolution::stageContext(e, e.stages[2].task);
    batch.context.world.sensorNoise = 1.0 / 3.0;
    batch.context.world.collisionMode = sim::CollisionMode::Slide;
    batch.aggregation = evolution::Aggregation::Mean;
    batch.lesioned = {false, true, false};
    const storage::BatchSettings back =
        storage::batchSettingsFromJson(json::parse(storage::batchSettingsToJson(batch).dump()), "test");
    EXPECT_EQ(back.layout, layout);
    EXPECT_EQ(back.plasticity.activity, controller::ActivityConvention::Mapped);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.plasticity.weightScale), std::bit_cast<std::uint64_t>(0.1 + 0.2));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.context.world.sensorNoise), std::bit_cast<std::uint64_t>(1.0 / 3.0));
    EXPECT_EQ(back.context.world.collisionMode, sim::CollisionMode::Slide);
    EXPECT_EQ(back.context.world.obstacleCount, batch.context.world.obstacleCount);
    EXPECT_EQ(back.context.task.kind, evolution::TaskKind::Learning);
    EXPECT_EQ(back.context.task.steps, batch.context.task.steps);
    EXPECT_EQ(back.aggregation, evolution::Aggregation::Mean);
    EXPECT_EQ(back.lesioned, batch.lesioned);
    // The same settings give the same text, so the evaluator can tell a change by comparing texts.
    EXPECT_EQ(storage::batchSettingsToJson(batch).dump(), storage::batchSettingsToJson(batch).dump());
}

TEST(BatchSettingsJson, AnUnknownKeyOrAForeignFormatIsRefusedNamingIt)
{
    const ExperimentConfig e = storage::parseExperiment(storage::presetJson("layered"), "preset");
    const controller::ControllerLayout layout = evolution::stageLayout(e, 0);
    evolution::EvaluationBatch batch;
    batch.layout = &layout;
    json document = storage::batchSettingsToJson(batch);
    document["world"]["arenaWidht"] = 3;
    EXPECT_NE(errorOf([&] { storage::batchSettingsFromJson(document, "from rank 0"); }).find("from rank 0: world.arenaWidht: unknown key"),
              std::string::npos);
    document = storage::batchSettingsToJson(batch);
    document["format"] = "something-else";
    EXPECT_NE(errorOf([&] { storage::batchSettingsFromJson(document, "from rank 0"); }).find("format"), std::string::npos);
}
