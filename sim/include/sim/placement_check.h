// sim/placement_check.h: how often the placement rule fails for a world: fresh layouts and light relocations
// (SPEC section 4.4, criterion (d): no placement failure in 10^5 layouts and relocations).
#pragma once

#include <cstdint>
#include <string>

#include "sim/world_config.h"

namespace sim {

/// The outcome of a placement check.
struct PlacementCheck {
    int layouts = 0;             ///< fresh layouts drawn (obstacles, lights, robot start), as World draws them
    int layoutFailures = 0;      ///< layouts whose first draw gave up (redrawn), or that no redraw placed
    int relocations = 0;         ///< light relocations drawn, each with the robot at touch distance of a light
    int relocationFailures = 0;  ///< relocations whose first draw gave up (placed by a relaxed retry)
    std::string firstFailure;    ///< the first failure's message, empty if none
};

/// Draws `layouts` layouts from seeds deriveSeed({seed, i}) exactly as World's constructor does (obstacles,
/// lights, robot) and, after each layout that placed, `relocationsPerLayout` relocations of both lights with
/// the robot's centre at touch distance (robotRadius + touchMargin) of light A or B in a random direction,
/// each relocation starting from the lights the previous one placed, as in a LEARN trial. Counts failures:
/// first draws that found no room (placement then redraws the layout or retries the relocation, so no job
/// ends; see sim/placement_stress.h for the fuller count). `config.obstacleCount` is used as given.
PlacementCheck checkPlacement(const WorldConfig& config, std::uint64_t seed, int layouts, int relocationsPerLayout);

} // namespace sim
