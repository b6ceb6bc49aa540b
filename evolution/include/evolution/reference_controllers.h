// evolution/reference_controllers.h: hand-built controllers that give each task its chance level and ceiling
// (SPEC section 7). They are ordinary layouts and genomes, scored by the same trial runner as evolved ones.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "controller/layered_controller.h"
#include "controller/paper_layouts.h"
#include "evolution/reference_layers.h"
#include "evolution/task.h"
#include "sim/types.h"

namespace evolution {

/// One reference controller: a paper layout, a genome of it, and where its conditional input comes from.
struct ReferenceController {
    std::string name;        ///< e.g. "follower-avoid"
    std::string layoutName;  ///< the paper layout it uses (controller::kL1Layout, ...), or "custom"
    controller::ControllerLayout layout;
    controller::ControllerGenome genome;
    /// Task for most; LastTouch for the ideal learner; TrueTarget for the oracle (told the target, also in LEARN).
    ConditionalSource conditional = ConditionalSource::Task;
    std::vector<bool> lesioned;  ///< empty, or one per layer: layers off (a stack without its new layer)
};

/// "stationary", "random", "follower", "follower-avoid", "learner" (the latch), "ideal-learner", "oracle", and the
/// searching and skirting variants of reference_layers.h: "follower-skirt", "searcher", "searcher-avoid",
/// "searcher-skirt".
std::vector<std::string> referenceControllerNames();

/// The reference named `name`. "random" draws a genome of `randomLayout` (a paper layout name) from an Rng
/// seeded with `seed`; the others are fixed and ignore both. Throws common::Error listing the names.
ReferenceController referenceController(const std::string& name, std::uint64_t seed = 1,
                                        const std::string& randomLayout = controller::kL1L2Layout);

/// The paper layout a random reference uses by default for a task: L1 for PHOTO-free, L1+L2 for PHOTO-obs,
/// L1+L2+L3 for LEARN.
std::string defaultRandomLayout(const TaskConfig& task);

/// L1 (4/3/2, fixed): the reactive light follower. Turns left on the spot while the target's sensor is dim and
/// drives forward, curving left, when it is bright (weights and reasoning in the .cpp).
controller::LayerGenome followerLayer();
/// L2 (4/0/3, fixed): the IR reflex. Takes the wheels within ~3 cm of an obstacle or wall and turns left on the
/// spot (L1's search direction) until every IR sensor is clear.
controller::LayerGenome avoidanceReflexLayer();
/// L3 (4/2/1, hybrid): the latch of SPEC section 5. Outputs ~0 (go to A) until the first wrong touch, then ~0.9.
controller::LayerGenome latchLayer();

/// `layout` and `genome` (e.g. an evolved L1+L2) with the ideal learner in front: the conditional input follows
/// the last touch and its feedback. Throws common::Error if no layer reads the external conditional input.
ReferenceController withIdealLearner(const std::string& name, const controller::ControllerLayout& layout,
                                     const controller::ControllerGenome& genome);

/// Runs one trial of `reference` (with `lesioned` layers off): runTrial itself, with the reference's conditional
/// source.
TrialResult runReferenceTrial(const ReferenceController& reference, const controller::PlasticityConfig& plasticity,
                              const TrialContext& context, std::uint64_t trialSeed,
                              const std::vector<bool>& lesioned = {}, StepObserver* observer = nullptr);

}  // namespace evolution
