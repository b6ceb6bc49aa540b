// evolution/stage_plan.h: each stage of an experiment resolved once into the wiring its runs use.
#pragma once

#include <vector>

#include "controller/layered_controller.h"
#include "evolution/experiment.h"
#include "evolution/task.h"

namespace evolution {

/// One of a stage's re-tests, resolved: its trials' world and task, and the layers it disables.
struct RetestPlan {
    Retest config;               ///< the re-test as the experiment gives it (name, task, trials, lesion)
    TrialContext context;        ///< the experiment's world with the re-test's task
    std::vector<bool> lesioned;  ///< lesioned[i] = layer i of the stage's layout is disabled (config.lesion)
};

/// A stage as a run wires it: everything the run loop, the re-tests, the checks and the reports take from a stage,
/// built by planStages, the one place a stage's configuration becomes a layout.
struct StagePlan {
    int index = 0;       ///< the stage's index in ExperimentConfig::stages
    StageConfig config;  ///< the stage as the experiment gives it
    /// The layout the stage runs: its own `layout` compiled (with layoutOptions.conditionalReading alone), or its
    /// embedded controller's built with the experiment's layoutOptions; the connection pairs only if connectionLayers.
    controller::ControllerLayout layout;
    std::vector<bool> mutableLayers;  ///< mutableLayers[i] = layer i is not frozen in this stage
    TrialContext context;             ///< the experiment's world with the stage's task
    /// inheritedFrom[i] = the layer of the previous stage's layout that layer i is copied from under inherit
    /// "best" (same name and shape), or -1: the layer starts fresh (always -1 under "none"; unused under
    /// "population", where the whole population carries on).
    std::vector<int> inheritedFrom;
    /// The subsumption gates whose layer starts fresh in this stage (none under "population"): where
    /// StageConfig::initialGateBias applies.
    std::vector<controller::Subsumption> freshGates;
    std::vector<RetestPlan> retests;  ///< the stage's re-tests, in order
};

/// Every stage's plan, in order. Throws the layout's common::Error for a stage whose controller is not an embedded
/// layout's name or whose layout does not compile (ExperimentConfig::validate labels it with the stage).
std::vector<StagePlan> planStages(const ExperimentConfig& experiment);
/// planStages(experiment)[stageIndex], building only the layouts it needs (that stage's, and the previous stage's
/// under inherit "best").
StagePlan planStage(const ExperimentConfig& experiment, int stageIndex);

/// The world of `experiment` with `task`: a trial context for a task that is no stage's (reference controllers,
/// the task check's probes); a stage's own is StagePlan::context.
TrialContext trialContext(const ExperimentConfig& experiment, const TaskConfig& task);

}  // namespace evolution
