// study/reference_search.h: the small search behind the default weights of the searching follower and the
// skirting layer (evolution/reference_layers.h), so that the choice can be re-run and checked.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "evolution/experiment.h"
#include "storage/controller_file.h"

namespace study {

/// Scores every candidate of evolution::skirtingCandidates() as L2 over the follower on PHOTO (the experiment's
/// world, `obstacles` obstacles, `trials` trials from deriveSeed({seed, t})), best first by mean + worst-of-5; then
/// every searchingCandidates() as L1 alone on PHOTO and as the oracle over the winning skirting layer on LEARN, best
/// first by that LEARN worst-of-5. Returns the tables with the winners named. Pick on a seed other than the one
/// results are reported on.
std::string referenceSearch(const evolution::ExperimentConfig& experiment, int obstacles, int trials,
                            std::uint64_t seed, int threads);

/// The hand-built reference layers as layer files (file name, content), as shipped in assets/layers/:
/// reference-follower.json, reference-searcher.json (L1), reference-avoidance-reflex.json, reference-skirting.json
/// (L2), reference-latch.json (L3); each wired as its layer in the paper layouts, so `evolve --base-layers` takes it.
std::vector<std::pair<std::string, storage::LayerFile>> referenceLayerFiles();

}  // namespace study
