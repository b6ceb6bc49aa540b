// controller/src/connection_layer.cpp: mutation of the merging experiment's connection layers (SPEC section 6).
#include "controller/connection_layer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"
#include "controller/genome.h"

namespace controller {

void ConnectionMutation::validate() const
{
    if (!std::isfinite(probability) || probability < 0.0 || probability > 1.0) {
        throw common::Error("connection mutation probability = " + std::to_string(probability) + " outside [0, 1]");
    }
    if (!std::isfinite(addFactor) || addFactor < 0.0 || addFactor * probability > 1.0) {
        throw common::Error("connection mutation addFactor = " + std::to_string(addFactor) +
                            ": needs addFactor >= 0 and addFactor * probability <= 1");
    }
    if (!std::isfinite(weightSigma) || weightSigma < 0.0) {
        throw common::Error("connection mutation weightSigma = " + std::to_string(weightSigma) + " must be >= 0");
    }
}

void mutateConnections(ConnectionLayer& layer, const ConnectionEndpoints& endpoints, const ConnectionMutation& mutation,
                       common::Rng& rng)
{
    mutation.validate();
    const double p = mutation.probability;
    std::vector<Connection>& c = layer.connections;

    // (1) Delete: one draw per connection, in order.
    std::erase_if(c, [&](const Connection&) { return rng.bernoulli(p); });

    // (2) Perturb each survivor.
    for (Connection& conn : c) {
        if (rng.bernoulli(p)) {
            conn.weight = std::clamp(conn.weight + rng.normal(0.0, mutation.weightSigma), -kMaxWeight, kMaxWeight);
        }
    }

    // (3) Add one with probability addFactor * p.
    if (rng.bernoulli(mutation.addFactor * p) && endpoints.sourceUnits > 0 && endpoints.targetUnits > 0) {
        Connection conn;
        conn.source = static_cast<int>(rng.below(static_cast<std::uint64_t>(endpoints.sourceUnits)));
        conn.target = static_cast<int>(rng.below(static_cast<std::uint64_t>(endpoints.targetUnits)));
        conn.weight = rng.uniform(-kMaxWeight, kMaxWeight);
        c.push_back(conn);
    }
}

double neutralExpectedSize(double start, int events, const ConnectionMutation& mutation)
{
    // E[n'] = (1 - p) n + addFactor p, so n_k - addFactor shrinks by (1 - p) per event. Written as
    // start q + addFactor (1 - q) so that from empty it is exactly SPEC section 6's addFactor (1 - (1 - p)^k).
    const double q = std::pow(1.0 - mutation.probability, events);
    return start * q + mutation.addFactor * (1.0 - q);
}

}  // namespace controller
