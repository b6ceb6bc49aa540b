// tests/cluster/wire_test.cpp: genomes and trial results survive the byte layout exactly; bad messages fail.
#include "cluster/wire.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/rng.h"
#include "evolution/experiment.h"
#include "evolution/operators.h"
#include "evolution/stage_plan.h"
#include "storage/experiment_file.h"
#include "storage/presets.h"

namespace {

// The merging stage: three layers (fixed, plastic and hybrid synapses) and connection layers.
controller::ControllerLayout mergingLayout()
{
    const evolution::ExperimentConfig e =
        storage::parseExperiment(storage::presetJson("merging-connections"), "preset");
    return evolution::planStage(e, 3).layout;
}

std::vector<controller::ControllerGenome> randomGenomes(const controller::ControllerLayout& layout, int count,
                                                        std::uint64_t seed)
{
    common::Rng rng(seed);
    std::vector<controller::ControllerGenome> genomes(static_cast<std::size_t>(count));
    for (std::size_t g = 0; g < genomes.size(); ++g) {
        for (const controller::LayerSpec& spec : layout.layers)
            genomes[g].layers.push_back(evolution::randomLayer(spec.shape, rng));
        for (const auto& [from, to] : layout.connectionPairs) {
            controller::ConnectionLayer c;
            c.fromLayer = from;
            c.toLayer = to;
            for (std::size_t k = 0; k < g % 4; ++k)  // 0..3 connections: empty layers travel too
                c.connections.push_back({static_cast<int>(k), static_cast<int>(2 * k + 1), rng.uniform(-2.0, 2.0)});
            genomes[g].connectionLayers.push_back(c);
        }
    }
    return genomes;
}

std::string errorOf(const std::function<void()>& f)
{
    try {
        f();
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(WireGenomes, RoundTripExactlyIncludingEveryGeneField)
{
    const controller::ControllerLayout layout = mergingLayout();
    const std::vector<controller::ControllerGenome> genomes = randomGenomes(layout, 7, 11);
    int plastic = 0;
    for (const controller::LayerGenome& l : genomes[0].layers)
        for (const controller::SynapseGene& s : l.synapses) plastic += s.plastic ? 1 : 0;
    ASSERT_GT(plastic, 0);  // the plastic fields are exercised
    cluster::ByteWriter out;
    cluster::putGenomes(out, layout, genomes, 2, 6);
    cluster::ByteReader in(out.bytes().data(), out.bytes().size(), "test");
    const std::vector<controller::ControllerGenome> back = cluster::getGenomes(in, layout, 4);
    EXPECT_TRUE(in.atEnd());
    ASSERT_EQ(back.size(), 4u);
    for (std::size_t g = 0; g < back.size(); ++g) EXPECT_EQ(back[g], genomes[g + 2]) << g;
}

TEST(WireGenomes, SizeIsWeightsAsDoublesPlusFourBytesOfDiscreteGenes)
{
    const controller::ControllerLayout layout = mergingLayout();
    std::vector<controller::ControllerGenome> genomes = randomGenomes(layout, 1, 3);
    for (controller::ConnectionLayer& c : genomes[0].connectionLayers) c.connections.clear();
    std::size_t synapses = 0;
    for (const controller::LayerGenome& l : genomes[0].layers) synapses += l.synapses.size();
    cluster::ByteWriter out;
    cluster::putGenomes(out, layout, genomes, 0, 1);
    const std::size_t expected =
        layout.layers.size() * 4 + synapses * cluster::kSynapseBytes + 4 + layout.connectionPairs.size() * 12;
    EXPECT_EQ(out.bytes().size(), expected);
}

TEST(WireGenomes, AGenomeWhoseShapeIsNotTheLayoutsIsRefused)
{
    const controller::ControllerLayout layout = mergingLayout();
    std::vector<controller::ControllerGenome> genomes = randomGenomes(layout, 2, 5);
    genomes[1].layers[1].shape.hidden += 1;
    cluster::ByteWriter out;
    EXPECT_NE(errorOf([&] {
                  cluster::putGenomes(out, layout, genomes, 0, 2);
              }).find("genome 1, layer '" + layout.layers[1].name + "'"),
              std::string::npos);
}

TEST(WireGenomes, ATruncatedMessageFailsNamingWhatWasRead)
{
    const controller::ControllerLayout layout = mergingLayout();
    const std::vector<controller::ControllerGenome> genomes = randomGenomes(layout, 2, 7);
    cluster::ByteWriter out;
    cluster::putGenomes(out, layout, genomes, 0, 2);
    cluster::ByteReader in(out.bytes().data(), out.bytes().size() - 3, "genomes from rank 0");
    EXPECT_NE(errorOf([&] { cluster::getGenomes(in, layout, 2); }).find("genomes from rank 0: message truncated"),
              std::string::npos);
}

TEST(WireTrialResults, RoundTripBitForBitIncludingNaN)
{
    evolution::TrialResult a;
    a.fitness = 1.0 / 3.0;
    a.meanDistance = 12.345678901234567;
    a.rightTouches = 7;
    a.wrongTouches = -2;
    a.collisions = 1234567;
    a.target = sim::LightId::B;
    a.countedDriverSteps = 321;
    evolution::TrialResult b;
    b.fitness = std::numeric_limits<double>::quiet_NaN();
    cluster::ByteWriter out;
    cluster::putTrialResult(out, a);
    cluster::putTrialResult(out, b);
    EXPECT_EQ(out.bytes().size(), 2 * cluster::kTrialResultBytes);
    cluster::ByteReader in(out.bytes().data(), out.bytes().size(), "test");
    const evolution::TrialResult a2 = cluster::getTrialResult(in);
    const evolution::TrialResult b2 = cluster::getTrialResult(in);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a2.fitness), std::bit_cast<std::uint64_t>(a.fitness));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a2.meanDistance), std::bit_cast<std::uint64_t>(a.meanDistance));
    EXPECT_EQ(a2.rightTouches, 7);
    EXPECT_EQ(a2.wrongTouches, -2);
    EXPECT_EQ(a2.collisions, 1234567);
    EXPECT_EQ(a2.target, sim::LightId::B);
    EXPECT_EQ(a2.countedDriverSteps, 321);
    EXPECT_TRUE(std::isnan(b2.fitness));
    EXPECT_TRUE(in.atEnd());
}

}  // namespace
