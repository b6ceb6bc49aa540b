// study/neutral_drift.h: the neutral-drift control of the connection layers (SPEC section 6).
#pragma once

#include <cstdint>
#include <vector>

#include "evolution/experiment.h"

namespace study {

/// The neutral-drift control of SPEC section 6: stage `stage` of `experiment` (which must evolve connection
/// layers) run with the real breeding operator but a random fitness (uniform, fresh each generation), from N
/// clones with empty connection layers. Returns, per generation 0..G-1, the mean connection-layer size over the
/// population and the connection layers, averaged over `replicates` replicates (generation g is the population
/// evaluated in generation g, as generations.csv's mean_connections). The closed-form expectation is
/// controller::neutralExpectedSize. Throws common::Error for a missing stage or one without connection layers.
std::vector<double> neutralConnectionDrift(const evolution::ExperimentConfig& experiment, int stage, int replicates,
                                           std::uint64_t seed);

}  // namespace study
