// sim/placement_stress.h: placement failures counted over many layouts and relocations (the task check's
// "no placement failure in 10^5 layouts and relocations", SPEC section 4.4).
#pragma once

#include <cstdint>

#include "sim/world_config.h"

namespace sim {

/// What placementStress counted. A "retry" is a placement whose first draw found no room and that was redrawn
/// (a layout from a derived seed, a relocation with a relaxed robot distance): before these redraws each one
/// ended the job. A "fallback" is a relocation that kept the trial's first pair after every retry.
struct PlacementStress {
    long long layouts = 0;              ///< trial layouts drawn (obstacles, lights, robot start)
    long long relocations = 0;          ///< relocations drawn with the robot at the positions robots reach
    long long layoutRetries = 0;        ///< layouts whose first draw failed (each redrawn from a derived seed)
    long long relocationRetries = 0;    ///< relocations whose first draw failed (placed by a relaxed retry)
    long long relocationFallbacks = 0;  ///< relocations that kept the first pair after every retry
    long long failures = 0;             ///< placements that threw (a job would end); 0 unless the world has no room

    /// Every placement that did not succeed at its first draw.
    long long firstDrawFailures() const { return layoutRetries + relocationRetries + relocationFallbacks + failures; }
};

/// Draws `layouts` trial layouts from seeds deriveSeed({seed, i}) with the world's own placement code, and in
/// each relocates the lights with the robot where robots end up: in the four corners and the centre, against
/// every obstacle (rim on the middle of one side), on each light (a touch), and along a chain of 8 relocations made on
/// the light just placed (many relocations in one life). Deterministic; no Box2D world is built.
PlacementStress placementStress(const WorldConfig& config, long long layouts, std::uint64_t seed);

}  // namespace sim
