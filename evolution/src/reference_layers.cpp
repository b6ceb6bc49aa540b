// evolution/src/reference_layers.cpp: the searching follower and the skirting avoidance layer (reference_layers.h).
#include "evolution/reference_layers.h"

#include <cmath>
#include <sstream>

#include "common/error.h"
#include "controller/paper_layouts.h"

namespace evolution {

namespace {

controller::LayerGenome fixedLayer(const controller::LayerShape& shape, const std::vector<double>& weights,
                                   const char* what)
{
    controller::LayerGenome layer;
    layer.shape = shape;
    for (double weight : weights) {
        if (!(std::abs(weight) <= controller::kMaxWeight))
            throw common::Error(std::string(what) + ": weight " + std::to_string(weight) + " outside [-2, 2]");
        controller::SynapseGene gene;
        gene.weight = weight;
        layer.synapses.push_back(gene);
    }
    return layer;
}

}  // namespace

controller::LayerGenome searchingFollowerLayer(const SearchingParams& p)
{
    // followerLayer()'s hidden units (h1 + h2 = tanh(s_target) - ~0.9 for either target, h3 = tanh(2) = 0.96), so
    // left = tanh(gain (h1 + h2) + offset h3), right = tanh(right h3). With the target dark (h1 + h2 ~ -0.96) the
    // default gives left = tanh(-0.19) = -0.19 against right tanh(1.44) = 0.89: the centre moves at 0.35 v_max on a
    // circle of ~1.8 cm radius, where the follower's -0.36 / 0.96 turns at 0.3 v_max on ~1.2 cm. With the target
    // ahead (s = 0.5) left rises to ~0.86 and the robot curves in as the follower does. Chosen by
    // `analyze reference-search` out of 24 candidates (searchingCandidates()) on seed 777, docs/TASK_CHECK.md.
    return fixedLayer(controller::paperLayout("L1").layers[0].shape,
                      {
                          1.0, 0.0, -2.0, 0.0,       // h1: target-A signal
                          0.0, 1.0, 2.0, -2.0,       // h2: target-B signal
                          0.0, 0.0, 0.0, 2.0,        // h3: constant
                          p.gain, p.gain, p.offset,  // left wheel
                          0.0, 0.0, p.right,         // right wheel
                      },
                      "searching follower");
}

controller::LayerGenome skirtingLayer(const SkirtingParams& p)
{
    // Inputs (IR left, centre, right, bias) straight to (left wheel, right wheel, gate). An obstacle on the left
    // speeds the left wheel up and slows the right one (a right turn, away from it), one on the right the mirror
    // image, one ahead turns left; the forward bias keeps the robot moving, so it curves along the obstacle and
    // L1 takes over again as soon as the sensors clear: it skirts instead of turning on the spot. The default
    // (left = tanh(2 l - 2 c - 2 r + 0.6), right the mirror, gate tanh(2 (l + c + r) + 0.5)) was chosen by
    // `analyze reference-search` out of 72 candidates (skirtingCandidates()) on seed 777, docs/TASK_CHECK.md.
    return fixedLayer(controller::paperLayout("L1+L2").layers[1].shape,
                      {
                          p.side, -p.centre, -p.side, p.forward,  // left wheel
                          -p.side, p.centre, p.side, p.forward,   // right wheel
                          p.gate, p.gate, p.gate, p.gateBias,     // subsume gate
                      },
                      "skirting layer");
}

std::vector<SearchingParams> searchingCandidates()
{
    std::vector<SearchingParams> out;
    for (double gain : {1.0, 1.5, 2.0})
        for (double offset : {1.4, 1.6, 1.8, 2.0})
            for (double right : {1.5, 2.0}) out.push_back({gain, offset, right});
    return out;
}

std::vector<SkirtingParams> skirtingCandidates()
{
    std::vector<SkirtingParams> out;
    for (double side : {1.0, 1.5, 2.0})
        for (double centre : {0.5, 1.0, 2.0})
            for (double forward : {0.3, 0.6, 1.0, 1.5, 2.0})
                for (double gate : {1.0, 2.0})
                    for (double gateBias : {-1.0, -0.5, 0.0, 0.5})
                        out.push_back({side, centre, forward, gate, gateBias});
    return out;
}

std::string describe(const SearchingParams& p)
{
    std::ostringstream out;
    out << "gain=" << p.gain << " offset=" << p.offset << " right=" << p.right;
    return out.str();
}

std::string describe(const SkirtingParams& p)
{
    std::ostringstream out;
    out << "side=" << p.side << " centre=" << p.centre << " forward=" << p.forward << " gate=" << p.gate
        << " gateBias=" << p.gateBias;
    return out.str();
}

}  // namespace evolution
