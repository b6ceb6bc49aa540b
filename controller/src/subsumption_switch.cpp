// controller/src/subsumption_switch.cpp: the switch over a vector of layer outputs.
#include "controller/subsumption_switch.h"

#include <cassert>
#include <cstddef>

namespace controller {

int selectDrivingLayer(const std::vector<Subsumption>& subsumptions, int motorLayer,
                       const std::vector<const double*>& outputs)
{
    return switchDrivingLayer(subsumptions, motorLayer, [&](int layer) {
        assert(layer >= 0 && static_cast<std::size_t>(layer) < outputs.size());
        return outputs[static_cast<std::size_t>(layer)];
    });
}

}  // namespace controller
