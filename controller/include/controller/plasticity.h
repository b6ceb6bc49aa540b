// controller/plasticity.h: the Floreano-Mondada rules as pure functions (SPEC section 5).
#pragma once

#include <string>

#include "controller/genome.h"

namespace controller {

/// How the rules read activities (SPEC section 5, "Adapting to tanh").
enum class ActivityConvention {
    Raw,     ///< the units' own values: tanh in [-1, 1], inputs as sensed (default)
    Mapped,  ///< tanh units and signed inputs mapped to [0, 1] by (x + 1) / 2 for the rules only
};

/// Network-wide plasticity options.
struct PlasticityConfig {
    ActivityConvention activity = ActivityConvention::Raw;
    double weightScale = 1.0;       ///< effective weight = weightScale * sign * w (SPEC `plastic_weight_scale`)
    double initialWeightMax = 0.1;  ///< w ~ U[0, initialWeightMax] at the start of each life
    /// Throws common::Error naming the field if out of range (weightScale in (0, 10], initialWeightMax in [0, 1]).
    void validate() const;
};

/// Covariance term F = tanh(4 (1 - |x - y|) - 2); positive exactly when |x - y| < 0.5.
double covarianceTerm(double pre, double post);

/// Δw for one rule, with w the current magnitude, x the presynaptic and y the postsynaptic activity.
double plasticDelta(PlasticRule rule, double w, double pre, double post);

/// One update: w + rate * Δw, clamped to [0, 1].
double plasticUpdate(PlasticRule rule, double rate, double w, double pre, double post);

/// Parses "raw" / "mapped"; throws common::Error otherwise.
ActivityConvention parseActivityConvention(const std::string& text);
const char* toString(ActivityConvention convention);

}  // namespace controller
