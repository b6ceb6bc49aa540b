// tests/apps/console_progress_test.cpp: evolve's progress reporter: plain lines and non-finite warnings.
#include "console_progress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace {

evolution::ExperimentConfig twoStages()
{
    evolution::ExperimentConfig experiment;
    experiment.name = "test";
    experiment.stages.resize(2);
    experiment.stages[0].name = "phototaxis";
    experiment.stages[1].name = "avoidance";
    experiment.stages[0].generations = 3;
    experiment.stages[1].generations = 3;
    return experiment;
}

std::string readAll(std::FILE* file)
{
    std::rewind(file);
    std::string text;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, file)) text += buffer;
    return text;
}

TEST(ConsoleProgress, NamesRunStageGenerationGenomeAndTrialOfANonFiniteFitness)
{
    const evolution::ExperimentConfig experiment = twoStages();
    evolution::RunState state;
    state.run = 4;
    state.stage = 1;
    state.generation = 2;
    std::FILE* out = std::tmpfile();
    ASSERT_NE(out, nullptr);
    evolve::ConsoleProgress progress(experiment, {state}, evolve::ProgressMode::Lines, out);
    std::vector<evolution::Evaluation> evaluations(3);
    for (evolution::Evaluation& e : evaluations) e.trials.resize(2);
    evaluations[1].fitness = std::nan("");
    evaluations[1].trials[1].fitness = std::nan("");
    progress.onEvaluated(state, evaluations);
    const std::string text = readAll(out);
    std::fclose(out);
    EXPECT_EQ(text, "warning: run 4, stage 1 'avoidance', generation 2, genome 1, trial 1: non-finite fitness (nan)\n");
    EXPECT_EQ(progress.nonFiniteCount(), 1);
}

TEST(ConsoleProgress, PrintsOnePlainLinePerGenerationAndNothingWhenQuiet)
{
    const evolution::ExperimentConfig experiment = twoStages();
    evolution::RunState state;
    evolution::GenerationStats stats;
    stats.best = 0.5;
    stats.mean = 0.25;
    stats.seconds = 0.1;
    for (const evolve::ProgressMode mode : {evolve::ProgressMode::Lines, evolve::ProgressMode::Quiet}) {
        std::FILE* out = std::tmpfile();
        ASSERT_NE(out, nullptr);
        evolve::ConsoleProgress progress(experiment, {state}, mode, out);
        for (int g = 0; g < 3; ++g) {
            stats.generation = g;
            state.generation = g + 1;
            progress.onGenerationEnd(state, stats);
        }
        const std::string text = readAll(out);
        std::fclose(out);
        if (mode == evolve::ProgressMode::Quiet) {
            EXPECT_EQ(text, "");
            continue;
        }
        EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3) << text;
        EXPECT_NE(text.find("run 0 stage 0 phototaxis gen 3/3 best 0.5000 mean 0.2500"), std::string::npos) << text;
    }
}

} // namespace
