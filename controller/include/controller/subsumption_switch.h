// controller/subsumption_switch.h: the subsumption switch: which layer's outputs drive the wheels this step.
#pragma once

#include <vector>

namespace controller {

/// "If layer `layer`'s output `gateOutput` > threshold, its outputs 0 and 1 drive the wheels."
/// Checked in list order; the first that fires wins. If none fires, `ControllerLayout::motorLayer` drives.
struct Subsumption {
    int layer = 1;
    int gateOutput = 2;
    double threshold = 0.5;  ///< [P] 0.5 on the tanh output (SPEC A25)

    bool operator==(const Subsumption&) const = default;
};

/// The pure switch over any accessor `outputOf(layer) -> const double*` (Controller's step passes its states, without
/// building a vector): the layer of the first of `subsumptions` (priority order) whose gate output > threshold, or
/// `motorLayer` when none fires.
template <typename OutputOf>
int switchDrivingLayer(const std::vector<Subsumption>& subsumptions, int motorLayer, OutputOf outputOf)
{
    for (const Subsumption& s : subsumptions) {
        if (outputOf(s.layer)[s.gateOutput] > s.threshold) return s.layer;
    }
    return motorLayer;
}

/// The same over one pointer per layer to its outputs (`outputs` covers every layer a subsumption names).
int selectDrivingLayer(const std::vector<Subsumption>& subsumptions, int motorLayer,
                       const std::vector<const double*>& outputs);

}  // namespace controller
