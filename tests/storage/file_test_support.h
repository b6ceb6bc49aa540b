// tests/storage/file_test_support.h: helpers the file-format tests share: error capture, bitwise
// comparison, random genomes and an experiment with every field away from its default.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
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

#include "storage/experiment_file.h"
#include "storage/json_text.h"

namespace storage_test {

using evolution::ExperimentConfig;
using nlohmann::json;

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

inline bool sameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

/// Bit-identical, or both NaN (JSON stores NaN as null, read back as the canonical quiet NaN).
inline bool sameValue(double a, double b) { return sameBits(a, b) || (std::isnan(a) && std::isnan(b)); }

#define EXPECT_SAME(a, b) EXPECT_TRUE(sameValue((a), (b))) << #a << " = " << (a) << " vs " << (b)

inline std::string tempPath(const std::string& name)
{
    return (std::filesystem::temp_directory_path() / ("le-json-io-" + std::to_string(::getpid()) + "-" + name))
        .string();
}

/// A finite double with random bits (every exponent, subnormals included).
inline double randomFinite(common::Rng& rng)
{
    for (;;) {
        const double value = std::bit_cast<double>(rng.nextU64());
        if (std::isfinite(value)) return value;
    }
}

/// A weight in [-2, 2], sometimes one of the awkward values (the ends, -0, a subnormal).
inline double randomWeight(common::Rng& rng)
{
    constexpr std::array<double, 6> kSpecial{-2.0, 2.0, -0.0, 0.0, 4.9406564584124654e-324, 0.1};
    if (rng.bernoulli(0.1)) return kSpecial[rng.below(kSpecial.size())];
    return rng.uniform(-2.0, 2.0);
}

inline controller::LayerGenome randomLayer(const controller::LayerShape& shape, common::Rng& rng)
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
inline controller::ControllerGenome randomGenome(const controller::ControllerLayout& layout, common::Rng& rng)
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
            c.connections.push_back(controller::Connection{
                static_cast<int>(rng.below(static_cast<std::uint64_t>(ends.sourceUnits))),
                static_cast<int>(rng.below(static_cast<std::uint64_t>(ends.targetUnits))), randomWeight(rng)});
        }
        genome.connectionLayers.push_back(c);
    }
    return genome;
}

inline void expectSameGenome(const controller::ControllerGenome& a, const controller::ControllerGenome& b)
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
            EXPECT_TRUE(
                sameBits(a.connectionLayers[l].connections[i].weight, b.connectionLayers[l].connections[i].weight));
        }
    }
}

inline void expectSameTask(const evolution::TaskConfig& a, const evolution::TaskConfig& b)
{
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_EQ(a.obstacles, b.obstacles);
    EXPECT_SAME(a.targetAProbability, b.targetAProbability);
}

/// Every field of the experiment, one by one.
inline void expectSameExperiment(const ExperimentConfig& a, const ExperimentConfig& b)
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
    EXPECT_EQ(w.haltSteps, v.haltSteps);  // no obstacleCount: the count is each stage's task.obstacles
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
    EXPECT_SAME(w.relocationDistance, v.relocationDistance);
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
    EXPECT_EQ(a.layoutOptions.conditionalReading, b.layoutOptions.conditionalReading);
    ASSERT_EQ(a.stages.size(), b.stages.size());
    for (std::size_t s = 0; s < a.stages.size(); ++s) {
        const auto& x = a.stages[s];
        const auto& y = b.stages[s];
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.controller, y.controller);
        EXPECT_EQ(x.layout, y.layout);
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
        ASSERT_EQ(x.initialGateBias.has_value(), y.initialGateBias.has_value());
        if (x.initialGateBias) {
            EXPECT_SAME(*x.initialGateBias, *y.initialGateBias);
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
inline ExperimentConfig unusualExperiment()
{
    ExperimentConfig e = storage::parseExperiment(storage::presetJson("merging-connections"), "merging-connections");
    e.name = "unusual.name_2-x";
    e.id = "X9";
    e.paperSection = "9.9";
    e.description = "every field changed; \"quoted\" \\ and unicode \u00e9";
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
    w.haltSteps = 3;  // (obstacleCount is no file's: the stages' task.obstacles are)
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
    w.relocationDistance = 17.0;
    w.touchMargin = 2.5;
    w.sensorNoise = 0.01;
    w.motorNoise = 0.02;
    e.plasticity = {controller::ActivityConvention::Mapped, 2.0, 0.05};
    // Raw: not what a user's file without the key reads (binary, SPEC A5 v3).
    e.layoutOptions = {true,
                       false,
                       2,
                       controller::SynapseKind::Plastic,
                       controller::SynapseKind::Fixed,
                       controller::ConditionalReading::Raw};
    e.stages[0].task = {evolution::TaskKind::Phototaxis, 123, 0, 0.25};
    e.stages[0].generations = 7;
    e.stages[0].stopRule = evolution::StopRule{0.75, 4};
    e.stages[1].retests[1].lesion = {controller::kAvoidanceLayer, controller::kPhototaxisLayer};
    e.stages[1].retests[1].trials = 50;
    return e;
}

inline json presetDocument(const std::string& name) { return json::parse(storage::presetJson(name)); }

}  // namespace storage_test
