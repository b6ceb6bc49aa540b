// study/src/neutral_drift.cpp: the connection layers' neutral-drift control (SPEC section 6).
#include "study/neutral_drift.h"

#include <algorithm>

#include "common/error.h"
#include "common/rng.h"
#include "evolution/ga.h"
#include "evolution/stage_plan.h"
#include "study/reference_scores.h"

namespace study {

using namespace evolution;

std::vector<double> neutralConnectionDrift(const ExperimentConfig& experiment, int stage, int replicates,
                                           std::uint64_t seed)
{
    if (stage < 0 || stage >= static_cast<int>(experiment.stages.size()))
        throw common::Error("neutral drift: no stage " + std::to_string(stage) + " in '" + experiment.name + "'");
    const StageConfig& config = experiment.stages[static_cast<std::size_t>(stage)];
    if (!config.connectionLayers)
        throw common::Error("neutral drift: stage " + std::to_string(stage) + " of '" + experiment.name +
                            "' evolves no connection layers");
    const StagePlan plan = planStage(experiment, stage);
    const controller::ControllerLayout& layout = plan.layout;
    const std::vector<bool>& mutableLayers = plan.mutableLayers;
    const int n = experiment.ga.population;
    std::vector<double> curve(static_cast<std::size_t>(config.generations), 0.0);
    for (int r = 0; r < replicates; ++r) {
        const std::uint64_t replicateSeed = common::deriveSeed({seed, static_cast<std::uint64_t>(r)});
        // N clones, connection layers empty: the merging stage's start (SPEC A20).
        const ReferenceController seedGenome = randomReference(layout, common::deriveSeed({replicateSeed, 0}));
        std::vector<controller::ControllerGenome> population(static_cast<std::size_t>(n), seedGenome.genome);
        common::Rng fitnessRng(common::deriveSeed({replicateSeed, 1}));
        for (int g = 0; g < config.generations; ++g) {
            double size = 0.0;
            int layers = 0;
            for (const controller::ControllerGenome& genome : population) {
                for (const controller::ConnectionLayer& c : genome.connectionLayers) {
                    size += static_cast<double>(c.connections.size());
                    ++layers;
                }
            }
            curve[static_cast<std::size_t>(g)] += layers > 0 ? size / layers : 0.0;
            std::vector<double> fitness(static_cast<std::size_t>(n));
            for (double& f : fitness) f = fitnessRng.uniform();
            breed(population, fitness, layout, mutableLayers, true, experiment.ga,
                  common::deriveSeed({replicateSeed, 2, static_cast<std::uint64_t>(g)}));
        }
    }
    for (double& v : curve) v /= std::max(replicates, 1);
    return curve;
}

}  // namespace study
