// evolution/reference_layers.h: the searching follower (L1) and the skirting avoidance layer (L2), hand-built
// references of the paper's shapes beside followerLayer() and avoidanceReflexLayer(); their default weights were
// picked by the search of `analyze reference-search` (docs/TASK_CHECK.md) and are shipped as layer files too
// (assets/layers/reference-*.json).
#pragma once

#include <string>
#include <vector>

#include "controller/genome.h"

namespace evolution {

/// The free weights of the searching follower: L1's gene layout of followerLayer() with new output weights.
struct SearchingParams {
    double gain = 2.0;    ///< left wheel weight on h1 + h2 (the target's signal), [-2, 2]
    double offset = 1.8;  ///< left wheel weight on the constant unit h3, [-2, 2] (the follower: 1.6)
    double right = 2.0;   ///< right wheel weight on h3, [-2, 2] (the follower: 2)
};

/// L1 (4/3/2, fixed): a light follower that, while its target's sensor is dark, drives on along a left circle
/// instead of turning nearly on the spot (so a robot stuck at an obstacle or a light hidden behind one is left
/// behind), and curves in when the target is ahead. Hidden units as followerLayer(); the search preferred a small
/// step from the follower (a circle of ~1.8 cm radius at 0.35 v_max, against ~1.2 cm at 0.3 v_max): wider circles
/// lose the light behind the robot for longer (docs/TASK_CHECK.md). Throws common::Error if a weight leaves [-2, 2].
controller::LayerGenome searchingFollowerLayer(const SearchingParams& params = {});

/// The free weights of the skirting layer.
struct SkirtingParams {
    double side = 1.0;       ///< wheel weight on the left / right IR: the wheel on that side speeds up, the other
                             ///< slows down, so the robot turns away from the nearer side
    double centre = 2.0;     ///< centre IR: turns left (L1's search direction) when the obstacle is dead ahead
    double forward = 0.3;    ///< both wheels' bias: keeps driving forward while turning
    double gate = 2.0;       ///< subsume gate weight on each IR
    double gateBias = -0.5;  ///< subsume gate bias: with -0.5 the layer takes over once the IR sum exceeds ~0.52
};

/// L2 (4/0/3, fixed, the shape of avoidanceReflexLayer()): a gated Braitenberg layer. Takes the wheels when the
/// IR sum is high enough (tanh(gate (l + c + r) + gateBias) > 0.5), turns away from the nearer side while still
/// driving forward, so it skirts an obstacle instead of spinning in front of it. Throws common::Error if a weight
/// leaves [-2, 2].
controller::LayerGenome skirtingLayer(const SkirtingParams& params = {});

/// The candidates of the reference search (`analyze reference-search`), in a fixed order.
std::vector<SearchingParams> searchingCandidates();
std::vector<SkirtingParams> skirtingCandidates();

/// "gain=1.5 offset=2 right=2" etc., for the search's table.
std::string describe(const SearchingParams& params);
std::string describe(const SkirtingParams& params);

}  // namespace evolution
