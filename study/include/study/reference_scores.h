// study/reference_scores.h: reference controllers and random genomes scored on fresh trials.
#pragma once

#include <cstdint>

#include "controller/layered_controller.h"
#include "evolution/reference_controllers.h"
#include "evolution/task.h"
#include "evolution/trial_score.h"

namespace study {

/// Runs `reference` on `trials` fresh trials seeded deriveSeed({seed, t}) over `threads` threads and scores them
/// (a shorter last group of 5 counts as a group); the result does not depend on `threads`.
evolution::TrialScore scoreReference(const evolution::ReferenceController& reference,
                                     const controller::PlasticityConfig& plasticity,
                                     const evolution::TrialContext& context, int trials, std::uint64_t seed,
                                     int threads);

/// A random genome of `layout` (every layer drawn as a fresh stage's would be), seeded by `seed`.
evolution::ReferenceController randomReference(const controller::ControllerLayout& layout, std::uint64_t seed);

}  // namespace study
