// evolution/src/ga.cpp: ranking and breeding (SPEC section 3).
#include "evolution/ga.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

#include "common/rng.h"
#include "evolution/operators.h"

namespace evolution {

std::vector<int> rankPopulation(const std::vector<double>& fitness)
{
    std::vector<int> order(fitness.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        const bool finiteA = std::isfinite(fitness[a]);
        const bool finiteB = std::isfinite(fitness[b]);
        if (finiteA != finiteB) return finiteA;  // non-finite last
        return finiteA && fitness[a] > fitness[b];
    });
    return order;
}

BreedingRecord breed(std::vector<controller::ControllerGenome>& population, const std::vector<double>& fitness,
                     const controller::ControllerLayout& layout, const std::vector<bool>& mutableLayers,
                     bool mutateConnections, const GaConfig& ga, std::uint64_t breedSeed)
{
    const int n = static_cast<int>(population.size());
    assert(n % 2 == 0 && static_cast<int>(fitness.size()) == n);
    const std::vector<int> order = rankPopulation(fitness);
    const int half = n / 2;

    BreedingRecord record;
    record.parentOf.resize(static_cast<std::size_t>(n));
    record.mutated.assign(static_cast<std::size_t>(n), false);
    std::vector<controller::ControllerGenome> next(static_cast<std::size_t>(n));
    for (int rank = 0; rank < half; ++rank) {
        const int parent = order[static_cast<std::size_t>(rank)];
        next[static_cast<std::size_t>(rank)] = population[static_cast<std::size_t>(parent)];
        next[static_cast<std::size_t>(rank + half)] = population[static_cast<std::size_t>(parent)];
        record.parentOf[static_cast<std::size_t>(rank)] = parent;
        record.parentOf[static_cast<std::size_t>(rank + half)] = parent;
    }
    for (int i = ga.elites; i < n; ++i) {
        common::Rng rng(common::deriveSeed({breedSeed, static_cast<std::uint64_t>(i)}));
        mutateGenome(next[static_cast<std::size_t>(i)], layout, mutableLayers, mutateConnections, ga, rng);
        record.mutated[static_cast<std::size_t>(i)] = true;
    }
    population = std::move(next);
    return record;
}

}  // namespace evolution
