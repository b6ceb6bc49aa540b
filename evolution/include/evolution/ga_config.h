// evolution/ga_config.h: the genetic algorithm's parameters (SPEC section 3).
#pragma once

#include <string>

namespace evolution {

/// How a genome's trial fitnesses become its fitness.
enum class Aggregation {
    Min,   ///< [P] the worst of the trials
    Mean,  ///< sensitivity study
};

/// GA parameters with the SPEC's defaults.
struct GaConfig {
    int population = 30;  ///< [P] genomes
    int elites = 5;       ///< [P] the best `elites` are never mutated
    int trials = 5;       ///< [P] trials per genome per generation, shared by all genomes
    Aggregation aggregation = Aggregation::Min;
    double mutationRate = 0.05;      ///< [C] per-field probability p_m (SPEC A11)
    double weightSigma = 0.4;        ///< [C] Gaussian step of a mutated weight, then clamped to [-2, 2]
    double connectionAddFactor = 5;  ///< [P] add one connection with probability factor * p_m (SPEC section 6)

    /// Throws common::Error naming the field ("ga.population = 1: expected 2..100000", ...). Requires an
    /// even population (the worst half is replaced by clones of the best half), elites <= population,
    /// mutationRate in [0, 1] with connectionAddFactor * mutationRate <= 1.
    void validate() const;
};

Aggregation parseAggregation(const std::string& text);  ///< "min" / "mean"
const char* toString(Aggregation aggregation);

}  // namespace evolution
