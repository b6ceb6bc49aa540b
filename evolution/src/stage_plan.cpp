// evolution/src/stage_plan.cpp: the one place a stage's configuration becomes its layout and wiring.
#include "evolution/stage_plan.h"

#include <algorithm>

namespace evolution {

namespace {

controller::ControllerLayout stageLayout(const ExperimentConfig& experiment, int stageIndex)
{
    const StageConfig& stage = experiment.stages[static_cast<std::size_t>(stageIndex)];
    controller::ControllerLayout layout = stage.layout
        ? controller::compileLayout(*stage.layout, experiment.layoutOptions.conditionalReading)
        : controller::embeddedLayoutWithOptions(stage.controller, experiment.layoutOptions);
    if (!stage.connectionLayers) layout.connectionPairs.clear();
    return layout;
}

/// The plan of stage `stageIndex` with its layout already built; `previous` is the previous stage's layout (empty
/// for the first stage).
StagePlan makePlan(const ExperimentConfig& experiment, int stageIndex, controller::ControllerLayout layout,
                   const controller::ControllerLayout& previous)
{
    StagePlan plan;
    plan.index = stageIndex;
    plan.config = experiment.stages[static_cast<std::size_t>(stageIndex)];
    const StageConfig& stage = plan.config;
    plan.layout = std::move(layout);
    plan.context = trialContext(experiment, stage.task);
    for (const controller::LayerSpec& spec : plan.layout.layers) {
        const bool frozen = std::find(stage.frozen.begin(), stage.frozen.end(), spec.name) != stage.frozen.end();
        plan.mutableLayers.push_back(!frozen);
        // A layer is inherited from the previous stage's best when a layer of the same name and shape is there
        // (the last such, as names are unique).
        int from = -1;
        if (stage.inherit == Inherit::Best) {
            for (std::size_t k = 0; k < previous.layers.size(); ++k)
                if (previous.layers[k].name == spec.name && previous.layers[k].shape == spec.shape)
                    from = static_cast<int>(k);
        }
        plan.inheritedFrom.push_back(from);
    }
    if (stage.inherit != Inherit::Population) {
        for (const controller::Subsumption& gate : plan.layout.subsumptions)
            if (plan.inheritedFrom[static_cast<std::size_t>(gate.layer)] < 0) plan.freshGates.push_back(gate);
    }
    for (const Retest& retest : stage.retests) {
        RetestPlan r;
        r.config = retest;
        r.context = trialContext(experiment, retest.task);
        r.lesioned.assign(plan.layout.layers.size(), false);
        for (const std::string& name : retest.lesion) {
            for (std::size_t k = 0; k < plan.layout.layers.size(); ++k)
                if (plan.layout.layers[k].name == name) r.lesioned[k] = true;
        }
        plan.retests.push_back(std::move(r));
    }
    return plan;
}

}  // namespace

std::vector<StagePlan> planStages(const ExperimentConfig& experiment)
{
    std::vector<StagePlan> plans;
    const controller::ControllerLayout none;
    for (int s = 0; s < static_cast<int>(experiment.stages.size()); ++s)
        plans.push_back(makePlan(experiment, s, stageLayout(experiment, s), s > 0 ? plans.back().layout : none));
    return plans;
}

StagePlan planStage(const ExperimentConfig& experiment, int stageIndex)
{
    const StageConfig& stage = experiment.stages.at(static_cast<std::size_t>(stageIndex));
    controller::ControllerLayout previous;
    if (stage.inherit == Inherit::Best && stageIndex > 0) previous = stageLayout(experiment, stageIndex - 1);
    return makePlan(experiment, stageIndex, stageLayout(experiment, stageIndex), previous);
}

TrialContext trialContext(const ExperimentConfig& experiment, const TaskConfig& task)
{
    TrialContext context;
    context.world = experiment.world;
    context.task = task;
    return context;
}

}  // namespace evolution
