// evolution/src/reference_controllers.cpp: the hand-built reference controllers of SPEC section 7.
#include "evolution/reference_controllers.h"

#include <sstream>

#include "common/error.h"
#include "common/rng.h"
#include "controller/paper_layouts.h"
#include "evolution/operators.h"

namespace evolution {

namespace {

using controller::LayerGenome;
using controller::LayerShape;
using controller::SynapseGene;
using controller::SynapseKind;

SynapseGene fixedGene(double weight)
{
    SynapseGene gene;
    gene.weight = weight;
    return gene;
}

/// A layer whose synapses are all fixed, with the given weights in gene order (genome.h).
LayerGenome fixedLayer(const LayerShape& shape, const std::vector<double>& weights)
{
    LayerGenome layer;
    layer.shape = shape;
    for (double weight : weights) layer.synapses.push_back(fixedGene(weight));
    return layer;
}

/// The layout's shape of layer `index`, so the hand-built genomes always match the paper layouts.
LayerShape shapeOf(const controller::ControllerLayout& layout, int index)
{
    return layout.layers[static_cast<std::size_t>(index)].shape;
}

ReferenceController make(const std::string& name, const std::string& layoutName, std::vector<LayerGenome> layers,
                         ConditionalSource conditional = ConditionalSource::Task)
{
    ReferenceController reference;
    reference.name = name;
    reference.layoutName = layoutName;
    reference.layout = controller::paperLayout(layoutName);
    reference.genome.layers = std::move(layers);
    reference.conditional = conditional;
    return reference;
}

}  // namespace

std::vector<std::string> referenceControllerNames()
{
    return {"stationary", "random",         "follower", "follower-avoid", "learner",       "ideal-learner",
            "oracle",     "follower-skirt", "searcher", "searcher-avoid", "searcher-skirt"};
}

std::string defaultRandomLayout(const TaskConfig& task)
{
    if (task.kind == TaskKind::Learning) return controller::kL1L2L3Layout;
    return task.obstacles == 0 ? controller::kL1Layout : controller::kL1L2Layout;
}

LayerGenome followerLayer()
{
    // Inputs (light A, light B, conditional c, bias); gene order: hidden 1..3 by input, then left and right
    // wheel by hidden unit. Both light sensors face forward (SPEC section 4), so a reading says "how much the
    // light is ahead" (s = cos θ / (1 + (d/100)^2)), never "left or right": the controller spins one way (left)
    // until the target is ahead and goes forward while it stays there. That settles with the light slightly
    // to the left, where turning left and driving past the light balance, and it spirals in.
    //   h1 = tanh(sA - 2c): the target-A signal tanh(sA) when c = 0; held near -0.9 (tanh of -2..-1) when c = 1.
    //   h2 = tanh(sB + 2c - 2): the mirror image for B, so h1 + h2 = tanh(s_target) + ~-0.9 for either target
    //        (the non-target sensor moves the sum by at most 0.2, against 0.76 for the target's).
    //   h3 = tanh(2) = 0.96: a constant, since the outputs have no bias of their own.
    //   left  = tanh(2 (h1 + h2) + 1.6 h3): -0.3 when the target is dark (spin left on the spot), ~0.6 to 0.8
    //           when it is bright and close (curve in);
    //   right = tanh(2 h3) = 0.96: always forward.
    // The light weight 1 (not 2) keeps the suppressed unit's residual small; the output gains were chosen from a
    // scan over 50 PHOTO-free trials (left gain 1 or 2, offset 0.8..2, bias 0..0.5, light weight 1..2).
    // The conditional weights also work for the latch's ~0.05 / ~0.9 instead of 0 / 1.
    return fixedLayer(shapeOf(controller::l1Layout(), 0),
                      {
                          1.0, 0.0, -2.0, 0.0,  // h1: target-A signal
                          0.0, 1.0, 2.0, -2.0,  // h2: target-B signal
                          0.0, 0.0, 0.0, 2.0,   // h3: constant
                          2.0, 2.0, 1.6,        // left wheel
                          0.0, 0.0, 2.0,        // right wheel
                      });
}

LayerGenome avoidanceReflexLayer()
{
    // Inputs (IR left, centre, right, bias), straight to outputs (left wheel, right wheel, subsume gate).
    // IR reads 1 - d/4 within 4 cm of the rim. The gate tanh(2 (l + c + r)) > 0.5 once l + c + r > 0.275, i.e.
    // one sensor within ~2.9 cm: late enough that L1 steers in open space and near the lights (kept 15 cm
    // clear of obstacles), early enough to turn before contact. While it drives, the robot turns left on the
    // spot, whichever side the obstacle is on, until every sensor is clear. Left is L1's own search direction:
    // an avoider that turned right, away from an obstacle on the left, fought L1's left turn at walls and
    // trapped the robot along them and in corners (50 trials, seed 777: PHOTO-free 0.924 against L1 alone's
    // 0.946; turning left gives 0.947). Forward or backward biases, gains of 1, a gate bias of +-0.5 and
    // "away from the nearer side" all scored lower or no better over 50 PHOTO-obs trials.
    return fixedLayer(shapeOf(controller::l1l2Layout(), 1),
                      {
                          -2.0, -2.0, -2.0, 0.0,  // left wheel: backwards near anything
                          2.0, 2.0, 2.0, 0.0,     // right wheel: forwards near anything
                          2.0, 2.0, 2.0, 0.0,     // subsume gate
                      });
}

LayerGenome latchLayer()
{
    // SPEC section 5's latch, inputs (feedback, contact A, contact B, bias), 2 hidden, 1 output (L1's conditional):
    // h1 = tanh(-2 f + 2 cA + 2 cB + w), with w a plastic covariance synapse from the bias (sign +, rate 1.0).
    // Under raw activities F(1, h1) > 0 exactly when h1 > 0.5, so w is bistable: near 0 it decays, and after a
    // wrong touch (f = -1, one contact 1: h1 = tanh(4 + w) ~ 1) it jumps to ~1 and holds h1 = tanh(w) ~ 0.75.
    // A right touch (f = +1) gives h1 = tanh(w), so it never switches the latch. Output tanh(2 h1): ~0, then ~0.9.
    LayerGenome layer = fixedLayer(shapeOf(controller::l1l2l3Layout(), 2),
                                   {
                                       -2.0, 2.0, 2.0, 0.0,  // h1 (the bias synapse is made plastic below)
                                       0.0, 0.0, 0.0, 0.0,   // h2: unused
                                       2.0, 0.0,             // output
                                   });
    SynapseGene& bias = layer.synapses[3];
    bias.plastic = true;
    bias.weight = 0.0;
    bias.sign = 1;
    bias.rule = controller::PlasticRule::Covariance;
    bias.rateIndex = 3;  // kLearningRates[3] = 1.0
    return layer;
}

ReferenceController referenceController(const std::string& name, std::uint64_t seed, const std::string& randomLayout)
{
    if (name == "stationary") {
        // All weights 0: both wheels read tanh(0) = 0 every step.
        return make(name, controller::kL1Layout,
                    {fixedLayer(shapeOf(controller::l1Layout(), 0), std::vector<double>(18, 0.0))});
    }
    if (name == "random") {
        ReferenceController reference = make(name, randomLayout, {});
        common::Rng rng(seed);
        for (const controller::LayerSpec& spec : reference.layout.layers)
            reference.genome.layers.push_back(randomLayer(spec.shape, rng));
        return reference;
    }
    if (name == "follower") return make(name, controller::kL1Layout, {followerLayer()});
    if (name == "follower-avoid") return make(name, controller::kL1L2Layout, {followerLayer(), avoidanceReflexLayer()});
    if (name == "learner")
        return make(name, controller::kL1L2L3Layout, {followerLayer(), avoidanceReflexLayer(), latchLayer()});
    if (name == "ideal-learner") {
        // SPEC section 7's ideal learner in front of the follower and the reflex: no layer 3; the conditional
        // input is set by the last-touch rule, exactly 0 or 1 (the latch only reaches ~0.05 / ~0.9).
        return make(name, controller::kL1L2Layout, {followerLayer(), avoidanceReflexLayer()},
                    ConditionalSource::LastTouch);
    }
    // [C] SPEC section 7's oracle: told the target through the conditional input, also in LEARN where the task
    // gives 0.
    if (name == "oracle")
        return make(name, controller::kL1L2Layout, {followerLayer(), avoidanceReflexLayer()},
                    ConditionalSource::TrueTarget);
    if (name == "follower-skirt") return make(name, controller::kL1L2Layout, {followerLayer(), skirtingLayer()});
    if (name == "searcher") return make(name, controller::kL1Layout, {searchingFollowerLayer()});
    if (name == "searcher-avoid")
        return make(name, controller::kL1L2Layout, {searchingFollowerLayer(), avoidanceReflexLayer()});
    if (name == "searcher-skirt")
        return make(name, controller::kL1L2Layout, {searchingFollowerLayer(), skirtingLayer()});
    std::ostringstream message;
    message << "reference controller '" << name << "': expected one of";
    const std::vector<std::string> names = referenceControllerNames();
    for (std::size_t i = 0; i < names.size(); ++i) message << (i == 0 ? " " : ", ") << names[i];
    throw common::Error(message.str());
}

ReferenceController withIdealLearner(const std::string& name, const controller::ControllerLayout& layout,
                                     const controller::ControllerGenome& genome)
{
    bool reads = false;
    for (const controller::LayerSpec& spec : layout.layers)
        for (const controller::InputSource& source : spec.inputs)
            reads = reads ||
                (source.kind == controller::InputSource::Kind::External && source.index == controller::kConditional);
    if (!reads)
        throw common::Error(name +
                            ": no layer reads the external conditional input, so an ideal learner in front "
                            "of it changes nothing (expected a layout like L1 or L1+L2)");
    ReferenceController reference;
    reference.name = name;
    reference.layoutName = "custom";
    reference.layout = layout;
    reference.genome = genome;
    reference.conditional = ConditionalSource::LastTouch;
    return reference;
}

TrialResult runReferenceTrial(const ReferenceController& reference, const controller::PlasticityConfig& plasticity,
                              const TrialContext& context, std::uint64_t trialSeed, const std::vector<bool>& lesioned,
                              StepObserver* observer)
{
    const controller::Controller ctrl =
        controller::Controller::build(reference.layout, reference.genome, plasticity, lesioned);
    TrialContext withSource = context;
    withSource.conditional = reference.conditional;
    return runTrial(ctrl, withSource, trialSeed, observer);
}

}  // namespace evolution
