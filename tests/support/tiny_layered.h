// tests/support/tiny_layered.h: the paper's three-stage layered schedule (phototaxis, avoidance over the frozen
// L1, learning over the frozen L1+L2, each inheriting the best) at a test's scale.
#pragma once

#include <cstdint>
#include <string>

#include "controller/paper_layouts.h"
#include "evolution/experiment.h"
#include "evolution/task.h"

namespace testing_support {

struct TinyScale {
    std::uint64_t seed = 1;
    int runs = 1;
    int population = 10;
    int trials = 3;
    int generations = 3;     // per stage
    int steps = 60;          // phototaxis stages
    int learningSteps = 80;  // the learning stage and its re-test
    int retestTrials = 10;
};

inline evolution::ExperimentConfig tinyLayered(const std::string& name, const TinyScale& scale)
{
    using namespace evolution;
    ExperimentConfig experiment;
    experiment.name = name;
    experiment.seed = scale.seed;
    experiment.runs = scale.runs;
    experiment.ga.population = scale.population;
    experiment.ga.elites = 2;
    experiment.ga.trials = scale.trials;
    StageConfig photo;
    photo.name = "phototaxis";
    photo.controller = controller::kL1Layout;
    photo.task = defaultTask(TaskKind::Phototaxis, 0);
    photo.task.steps = scale.steps;
    photo.generations = scale.generations;
    StageConfig avoid = photo;
    avoid.name = "avoidance";
    avoid.controller = controller::kL1L2Layout;
    avoid.task.obstacles = 10;
    avoid.inherit = Inherit::Best;
    avoid.frozen = {controller::kPhototaxisLayer};
    StageConfig learn;
    learn.name = "learning";
    learn.controller = controller::kL1L2L3Layout;
    learn.task = defaultTask(TaskKind::Learning, 10);
    learn.task.steps = scale.learningSteps;
    learn.generations = scale.generations;
    learn.inherit = Inherit::Best;
    learn.frozen = {controller::kPhototaxisLayer, controller::kAvoidanceLayer};
    Retest retest;
    retest.name = "learning";
    retest.task = learn.task;
    retest.trials = scale.retestTrials;
    learn.retests.push_back(retest);
    experiment.stages = {photo, avoid, learn};
    return experiment;
}

}  // namespace testing_support
