// evolution/operators.h: random genomes and mutation (SPEC section 3, "Genome" and "Mutation operator").
#pragma once

#include <vector>

#include "common/rng.h"
#include "controller/layered_controller.h"
#include "evolution/ga_config.h"

namespace evolution {

/// A random layer: weight ~ U[-2, 2], sign/rule/rate uniform, type 50/50 in hybrid nets (pinned otherwise).
/// Draw order per synapse: weight, sign, rule, rate, type.
controller::LayerGenome randomLayer(const controller::LayerShape& shape, common::Rng& rng);

/// Sets the bias weight of output `gateOutput` of a fixed layer without hidden units (its last input synapse).
/// Throws common::Error if the layer has hidden units, no bias, is not fixed, or has no such output.
void setGateBias(controller::LayerGenome& layer, int gateOutput, double bias);

/// Mutates each field of each synapse independently with probability p_m: weight += N(0, sigma^2) then
/// clamp; sign and type flip (type only in hybrid nets); rule and rate redraw from the other 3 values.
/// Fields not in use drift too (neutrally). Returns the number of fields changed.
int mutateLayer(controller::LayerGenome& layer, const GaConfig& ga, common::Rng& rng);

/// Mutates the layers with `mutableLayers[i]` true and, if `mutateConnections`, every connection layer
/// (SPEC section 6). Frozen layers are not touched at all, so they stay byte-identical.
void mutateGenome(controller::ControllerGenome& genome, const controller::ControllerLayout& layout,
                  const std::vector<bool>& mutableLayers, bool mutateConnections, const GaConfig& ga, common::Rng& rng);

}  // namespace evolution
