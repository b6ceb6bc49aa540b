// study/src/reference_scores.cpp: reference controllers and random genomes on fresh trials.
#include "study/reference_scores.h"

#include <algorithm>
#include <thread>
#include <vector>

#include "common/rng.h"
#include "evolution/operators.h"

namespace study {

using namespace evolution;

TrialScore scoreReference(const ReferenceController& reference, const controller::PlasticityConfig& plasticity,
                          const TrialContext& context, int trials, std::uint64_t seed, int threads)
{
    std::vector<TrialResult> results(static_cast<std::size_t>(std::max(trials, 0)));
    const int workers = std::clamp(threads, 1, std::max(trials, 1));
    // Trial t always runs from deriveSeed({seed, t}) and lands in slot t, so the split does not matter.
    const auto work = [&](int first) {
        for (int t = first; t < trials; t += workers)
            results[static_cast<std::size_t>(t)] = runReferenceTrial(
                reference, plasticity, context, common::deriveSeed({seed, static_cast<std::uint64_t>(t)}));
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
    work(0);
    for (std::thread& thread : pool) thread.join();
    return scoreTrials(results, /*fullGroupsOnly=*/false);
}

ReferenceController randomReference(const controller::ControllerLayout& layout, std::uint64_t seed)
{
    ReferenceController reference;
    reference.name = "random";
    reference.layoutName = "custom";
    reference.layout = layout;
    common::Rng rng(seed);
    for (const controller::LayerSpec& spec : layout.layers)
        reference.genome.layers.push_back(randomLayer(spec.shape, rng));
    for (const auto& [from, to] : layout.connectionPairs) {
        controller::ConnectionLayer empty;
        empty.fromLayer = from;
        empty.toLayer = to;
        reference.genome.connectionLayers.push_back(empty);
    }
    return reference;
}

}  // namespace study
