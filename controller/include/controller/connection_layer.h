// controller/connection_layer.h: higher-to-lower connection layers of the merging experiment (SPEC section 6).
#pragma once

#include <vector>

#include "common/rng.h"

namespace controller {

/// One connection: target's net input += weight * source's activation, in the same step.
/// Unit numbering in the upper net (source): inputs 0..in-1 (bias excluded), then hidden, then outputs.
/// In the lower net (target): hidden units 0..h-1, then outputs h..h+o-1.
struct Connection {
    int source = 0;
    int target = 0;
    double weight = 0.0;  ///< [-2, 2]

    bool operator==(const Connection&) const = default;
};

/// The connections from layer `fromLayer` down to layer `toLayer` (indices into the controller's layers).
struct ConnectionLayer {
    int fromLayer = 0;
    int toLayer = 0;
    std::vector<Connection> connections;

    bool operator==(const ConnectionLayer&) const = default;
};

/// Sizes of the end-point ranges, from the two layers' shapes.
struct ConnectionEndpoints {
    int sourceUnits = 0;  ///< upper net: inputs + hidden + outputs (bias excluded)
    int targetUnits = 0;  ///< lower net: hidden + outputs
};

/// Mutation parameters of SPEC section 6.
struct ConnectionMutation {
    double probability = 0.05;  ///< p_m: delete each; perturb each survivor; add one with addFactor * p_m
    double addFactor = 5.0;     ///< the paper's "five times the mutation rate"; addFactor * p_m <= 1
    double weightSigma = 0.4;   ///< Gaussian step of a perturbed weight, then clamped to [-2, 2]

    /// Throws common::Error naming the field: probability in [0, 1], addFactor >= 0 with
    /// addFactor * probability <= 1, weightSigma >= 0 (all finite).
    void validate() const;
};

/// One mutation event: (1) delete each connection with p; (2) perturb each survivor's weight with p;
/// (3) with probability addFactor * p add one with uniform end-points and weight ~ U[-2, 2].
/// Draw order: one bernoulli per connection (delete); one bernoulli per survivor, then a normal if it
/// fires (perturb); one bernoulli (add), then source, target and weight if it fires. New connections go
/// at the end. Validates `mutation`; adding needs both end-point ranges non-empty (else nothing is added).
void mutateConnections(ConnectionLayer& layer, const ConnectionEndpoints& endpoints, const ConnectionMutation& mutation,
                       common::Rng& rng);

/// Neutral expectation of the size after k mutation events from `start`: the fixed point is addFactor.
///   E[n_k] = addFactor + (start - addFactor) * (1 - p)^k; from empty, addFactor * (1 - (1 - p)^k) (SPEC section 6)
double neutralExpectedSize(double start, int events, const ConnectionMutation& mutation);

}  // namespace controller
