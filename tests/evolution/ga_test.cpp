// Tests for evolution/ga.h and evolution/operators.h: ranking, breeding counts, mutation.
#include "evolution/ga.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "controller/paper_layouts.h"
#include "evolution/operators.h"

namespace evolution {
namespace {

using controller::ControllerGenome;

std::vector<ControllerGenome> randomPopulation(const controller::ControllerLayout& layout, int n, std::uint64_t seed)
{
    common::Rng rng(seed);
    std::vector<ControllerGenome> population(static_cast<std::size_t>(n));
    for (ControllerGenome& genome : population)
        for (const controller::LayerSpec& spec : layout.layers) genome.layers.push_back(randomLayer(spec.shape, rng));
    return population;
}

TEST(RankPopulation, StableHigherFirstNonFiniteLast)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<int> order = rankPopulation({0.5, nan, 0.9, 0.5, 0.1});
    EXPECT_EQ(order, (std::vector<int>{2, 0, 3, 4, 1}));
}

TEST(Breed, ElitesClonesAndMutationCounts)
{
    const controller::ControllerLayout layout = controller::l1Layout();
    std::vector<ControllerGenome> population = randomPopulation(layout, 30, 7);
    const std::vector<ControllerGenome> before = population;
    std::vector<double> fitness(30);
    for (int i = 0; i < 30; ++i)
        fitness[static_cast<std::size_t>(i)] = static_cast<double>((i * 7) % 30);  // a permutation
    GaConfig ga;
    ga.mutationRate = 0.5;  // so every mutated genome really changes
    const BreedingRecord record = breed(population, fitness, layout, {true}, false, ga, 99);

    const std::vector<int> order = rankPopulation(fitness);
    int mutated = 0;
    int unchangedElites = 0;
    for (int i = 0; i < 30; ++i) {
        const int rank = i < 15 ? i : i - 15;
        EXPECT_EQ(record.parentOf[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(rank)]) << i;
        if (record.mutated[static_cast<std::size_t>(i)]) ++mutated;
        const ControllerGenome& parent = before[static_cast<std::size_t>(record.parentOf[static_cast<std::size_t>(i)])];
        if (i < 5) {
            EXPECT_FALSE(record.mutated[static_cast<std::size_t>(i)]);
            if (population[static_cast<std::size_t>(i)] == parent) ++unchangedElites;
        } else {
            EXPECT_NE(population[static_cast<std::size_t>(i)], parent) << "genome " << i << " was not mutated";
        }
    }
    EXPECT_EQ(mutated, 25);
    EXPECT_EQ(unchangedElites, 5);
    // The worst 15 by rank are gone: every survivor's parent is in the best half.
    for (int parent : record.parentOf) {
        const auto rank = std::find(order.begin(), order.end(), parent) - order.begin();
        EXPECT_LT(rank, 15);
    }
}

TEST(Breed, FrozenLayersStayByteIdentical)
{
    const controller::ControllerLayout layout = controller::l1l2Layout();
    std::vector<ControllerGenome> population = randomPopulation(layout, 30, 3);
    // Every genome shares one frozen layer 0, as in a layered stage.
    for (ControllerGenome& genome : population) genome.layers[0] = population[0].layers[0];
    const controller::LayerGenome frozen = population[0].layers[0];
    GaConfig ga;
    ga.mutationRate = 0.3;
    std::vector<double> fitness(30);
    for (int generation = 0; generation < 20; ++generation) {
        for (int i = 0; i < 30; ++i) fitness[static_cast<std::size_t>(i)] = std::sin(generation * 31.0 + i);
        breed(population, fitness, layout, {false, true}, false, ga, 1000 + static_cast<std::uint64_t>(generation));
    }
    bool layer1Changed = false;
    for (const ControllerGenome& genome : population) {
        ASSERT_EQ(genome.layers[0].synapses.size(), frozen.synapses.size());
        EXPECT_EQ(0,
                  std::memcmp(genome.layers[0].synapses.data(), frozen.synapses.data(),
                              frozen.synapses.size() * sizeof(controller::SynapseGene)));
        layer1Changed = layer1Changed || genome.layers[1] != population[0].layers[1];
    }
    EXPECT_TRUE(layer1Changed);
}

TEST(MutateLayer, RateControlsChangedFields)
{
    controller::LayerShape shape{8, 6, 2, controller::SynapseKind::Hybrid, true};  // Mono-9: 8 sensors + bias
    common::Rng rng(5);
    GaConfig ga;
    ga.mutationRate = 0.05;
    long changed = 0;
    const int repeats = 20000;
    for (int r = 0; r < repeats; ++r) {
        controller::LayerGenome layer = randomLayer(shape, rng);
        changed += mutateLayer(layer, ga, rng);
    }
    // 66 synapses x 5 fields x 0.05 = 16.5 expected field changes per mutation; the count's standard
    // deviation is sqrt(330 * 0.05 * 0.95) = 4.0, so the mean of 20000 has a standard error of 0.03.
    EXPECT_NEAR(static_cast<double>(changed) / repeats, 16.5, 0.15);
}

TEST(MutateLayer, WeightsStayInRangeAndDiscreteGenesRedrawToOtherValues)
{
    controller::LayerShape shape{3, 2, 1, controller::SynapseKind::Hybrid, true};
    common::Rng rng(11);
    GaConfig ga;
    ga.mutationRate = 1.0;
    ga.weightSigma = 5.0;
    controller::LayerGenome layer = randomLayer(shape, rng);
    for (int r = 0; r < 200; ++r) {
        const controller::LayerGenome before = layer;
        mutateLayer(layer, ga, rng);
        for (std::size_t k = 0; k < layer.synapses.size(); ++k) {
            const auto& a = before.synapses[k];
            const auto& b = layer.synapses[k];
            EXPECT_LE(std::abs(b.weight), 2.0);
            EXPECT_EQ(b.sign, -a.sign);
            EXPECT_NE(b.rule, a.rule);
            EXPECT_NE(b.rateIndex, a.rateIndex);
            EXPECT_NE(b.plastic, a.plastic);
        }
    }
}

TEST(RandomLayer, FixedNetsPinTheTypeGene)
{
    common::Rng rng(1);
    controller::LayerGenome fixed = randomLayer({3, 0, 3, controller::SynapseKind::Fixed, true}, rng);
    controller::LayerGenome plastic = randomLayer({3, 0, 3, controller::SynapseKind::Plastic, true}, rng);
    GaConfig ga;
    ga.mutationRate = 1.0;
    mutateLayer(fixed, ga, rng);
    mutateLayer(plastic, ga, rng);
    for (const auto& gene : fixed.synapses) EXPECT_FALSE(gene.plastic);
    for (const auto& gene : plastic.synapses) EXPECT_TRUE(gene.plastic);
}

}  // namespace
}  // namespace evolution
