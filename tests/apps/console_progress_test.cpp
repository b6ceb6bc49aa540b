// tests/apps/console_progress_test.cpp: evolve's progress reporter: plain lines and non-finite warnings.
#include "console_progress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "storage/generations_csv.h"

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
        // The last generation as generations.csv numbers it: stage generations 0..2.
        EXPECT_NE(text.find("run 0 stage 0 phototaxis gen 2/2 best 0.5000 mean 0.2500"), std::string::npos) << text;
    }
}

// The lines a terminal shows: the cursor movements and clears of the live block taken out.
std::vector<std::string> screenLines(const std::string& text)
{
    std::string plain;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] == '\x1b' && i + 1 < text.size() && text[i + 1] == '[') {
            i += 2;
            while (i < text.size() && !std::isalpha(static_cast<unsigned char>(text[i]))) ++i;
            continue;
        }
        if (text[i] != '\r') plain += text[i];
    }
    std::vector<std::string> lines;
    std::istringstream in(plain);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

// A live block of three runs side by side (one with a stage name longer than any column) through two stages.
std::string liveBlock(int width)
{
    evolution::ExperimentConfig experiment = twoStages();
    experiment.stages[0].name = "phototaxis-with-a-name-longer-than-the-column";
    experiment.stages[0].generations = 1000;
    experiment.ga.population = 30;
    experiment.ga.trials = 5;
    std::vector<evolution::RunState> states(3);
    for (int r = 0; r < 3; ++r) states[static_cast<std::size_t>(r)].run = r + 98;
    std::FILE* out = std::tmpfile();
    EXPECT_NE(out, nullptr);
    evolve::ConsoleProgress progress(experiment, states, evolve::ProgressMode::Terminal, out, width);
    for (int g = 0; g < 1003; ++g) {
        for (evolution::RunState& state : states) {
            evolution::GenerationStats stats;
            stats.run = state.run;
            stats.stage = g < 1000 ? 0 : 1;
            stats.generation = g < 1000 ? g : g - 1000;
            state.stage = stats.stage;
            state.generation = stats.generation;
            progress.onGenerationStart(state);
            stats.best = -12345.6789;
            stats.mean = -98765.4321;
            stats.seconds = 1e-6;
            state.generation = stats.generation + 1;
            if (g == 999) {
                // Its line, printed above the block, forces a redraw (a fast job's redraws are otherwise throttled).
                evolution::StageResult result;
                result.stage = 0;
                result.generations = 1000;
                progress.onStageEnd(state, result);
            }
            progress.onGenerationEnd(state, stats);
        }
    }
    progress.finish();
    const std::string text = readAll(out);
    std::fclose(out);
    return text;
}

TEST(ConsoleProgress, NoLiveLineIsLongerThanTheTerminalIsWide)
{
    for (const int width : {120, 80, 40, 20}) {
        const std::vector<std::string> lines = screenLines(liveBlock(width));
        ASSERT_GT(lines.size(), 10u);
        for (const std::string& line : lines) {
            // A stage's line is printed above the block once and may wrap; only the redrawn block must fit.
            if (line.find("' done after ") != std::string::npos) continue;
            ASSERT_LT(line.size(), static_cast<std::size_t>(width)) << "width " << width << ": '" << line << "'";
        }
        // What matters survives down to 40 columns: the run, the stage and the generation.
        if (width >= 40) {
            EXPECT_NE(std::find_if(lines.begin(), lines.end(),
                                   [](const std::string& l) {
                                       return l.rfind("run ", 0) == 0 && l.find(" 98 ") != std::string::npos &&
                                           l.find("gen 999/999") != std::string::npos;
                                   }),
                      lines.end())
                << "width " << width;
        }
    }
}

TEST(ConsoleProgress, CountsGenerationsAsGenerationsCsvDoes)
{
    const evolution::ExperimentConfig experiment = twoStages();
    evolution::RunState state;
    for (const evolve::ProgressMode mode : {evolve::ProgressMode::Lines, evolve::ProgressMode::Terminal}) {
        for (int g = 0; g < 3; ++g) {
            std::FILE* out = std::tmpfile();
            ASSERT_NE(out, nullptr);
            evolve::ConsoleProgress progress(experiment, {state}, mode, out, 200);
            evolution::GenerationStats stats;
            stats.stage = 1;
            stats.generation = g;
            stats.seconds = 0.1;
            evolution::RunState running = state;
            running.stage = 1;
            running.generation = g;
            progress.onGenerationStart(running);
            running.generation = g + 1;
            // The live block is redrawn at most 10 times a second.
            if (mode == evolve::ProgressMode::Terminal) std::this_thread::sleep_for(std::chrono::milliseconds(120));
            progress.onGenerationEnd(running, stats);
            const std::string text = readAll(out);
            std::fclose(out);
            // generations.csv's row for these statistics: run, stage, stage_name, generation, ...
            std::string row = storage::generationsCsvRow(experiment, stats);
            std::vector<std::string> cells;
            std::istringstream in(row);
            for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
            ASSERT_GT(cells.size(), 3u);
            const std::string shown = "gen " + cells[3] + "/2";
            EXPECT_NE(text.find(shown), std::string::npos) << "expected '" << shown << "' in " << text;
        }
    }
}

}  // namespace
