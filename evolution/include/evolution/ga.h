// evolution/ga.h: ranking and one generation's breeding (SPEC section 3), independent of the tasks.
#pragma once

#include <cstdint>
#include <vector>

#include "controller/layered_controller.h"
#include "evolution/ga_config.h"

namespace evolution {

/// Indices of the population sorted best first: stable, higher fitness first, ties to the lower index,
/// non-finite fitness last.
std::vector<int> rankPopulation(const std::vector<double>& fitness);

/// What breeding did, for tests and logs.
struct BreedingRecord {
    std::vector<int> parentOf;  ///< new index -> old index it was copied from
    std::vector<bool> mutated;  ///< new index -> whether it was mutated
};

/// One generation's breeding: the population is re-ordered by rank; the worst half is replaced by
/// clones of the best half (rank i's clone takes rank i + N/2); every genome except the `elites` best
/// is mutated, genome i with an RNG seeded from (breedSeed, i). Returns what it did.
BreedingRecord breed(std::vector<controller::ControllerGenome>& population, const std::vector<double>& fitness,
                     const controller::ControllerLayout& layout, const std::vector<bool>& mutableLayers,
                     bool mutateConnections, const GaConfig& ga, std::uint64_t breedSeed);

}  // namespace evolution
