// apps/evolve/console_progress.cpp: progress lines, the live block and non-finite warnings.
#include "console_progress.h"

#include <cmath>
#include <cstdio>

#include "storage/csv.h"

namespace evolve {

using namespace evolution;

namespace {

std::string duration(double seconds)
{
    if (!std::isfinite(seconds) || seconds < 0) return "?";
    const long s = std::lround(seconds);
    char buffer[32];
    if (s >= 3600) std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, (s / 60) % 60);
    else if (s >= 60) std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
    else std::snprintf(buffer, sizeof buffer, "%lds", s);
    return buffer;
}

std::string fixed(double value, int decimals)
{
    if (!std::isfinite(value)) return storage::formatNumber(value);
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
    return buffer;
}

} // namespace

ConsoleProgress::ConsoleProgress(const ExperimentConfig& experiment, const std::vector<RunState>& states,
                                 ProgressMode mode, std::FILE* out)
    : m_experiment(experiment), m_mode(mode), m_out(out), m_start(std::chrono::steady_clock::now()), m_lastDraw(m_start)
{
    long perRun = 0;
    for (const StageConfig& stage : experiment.stages) perRun += stage.generations;
    for (const RunState& state : states) {
        m_total += perRun;
        // Stages a stop rule ended early do not count against the total.
        for (const StageResult& result : state.finished)
            m_total -= experiment.stages[static_cast<std::size_t>(result.stage)].generations - result.generations;
        m_done += static_cast<long>(state.completedGenerations);
    }
}

int ConsoleProgress::remainingGenerations(const RunState& state) const
{
    int remaining = 0;
    for (int s = state.stage; s < static_cast<int>(m_experiment.stages.size()); ++s)
        remaining += m_experiment.stages[static_cast<std::size_t>(s)].generations - (s == state.stage ? state.generation : 0);
    return remaining;
}

void ConsoleProgress::onGenerationStart(const RunState& state)
{
    if (m_mode != ProgressMode::Terminal) return;
    std::lock_guard<std::mutex> lock(m_mutex);
    if (!m_active.count(state.run)) {
        RunLine line;
        line.stage = state.stage;
        line.generation = state.generation;
        line.remaining = remainingGenerations(state);
        line.best = line.mean = std::nan("");
        m_active[state.run] = line;
        redraw(true);
    }
}

void ConsoleProgress::onEvaluated(const RunState& state, const std::vector<Evaluation>& evaluations)
{
    std::lock_guard<std::mutex> lock(m_mutex);
    for (std::size_t g = 0; g < evaluations.size(); ++g) {
        if (std::isfinite(evaluations[g].fitness)) continue;
        ++m_nonFinite;
        if (m_mode == ProgressMode::Quiet) continue;
        const std::string where = "warning: run " + std::to_string(state.run) + ", stage " + std::to_string(state.stage) +
                                  " '" + m_experiment.stages[static_cast<std::size_t>(state.stage)].name +
                                  "', generation " + std::to_string(state.generation) + ", genome " + std::to_string(g);
        bool named = false;
        const std::vector<TrialResult>& trials = evaluations[g].trials;
        for (std::size_t t = 0; t < trials.size(); ++t) {
            if (std::isfinite(trials[t].fitness)) continue;
            printPermanent(where + ", trial " + std::to_string(t) + ": non-finite fitness (" +
                           storage::formatNumber(trials[t].fitness) + ")");
            named = true;
        }
        if (!named) printPermanent(where + ": non-finite fitness (" + storage::formatNumber(evaluations[g].fitness) + ")");
    }
}

void ConsoleProgress::onGenerationEnd(const RunState& state, const GenerationStats& stats)
{
    if (m_mode == ProgressMode::Quiet) return;
    std::lock_guard<std::mutex> lock(m_mutex);
    ++m_done;
    ++m_doneHere;
    const StageConfig& stage = m_experiment.stages[static_cast<std::size_t>(stats.stage)];
    const std::int64_t trials = static_cast<std::int64_t>(m_experiment.ga.population) * m_experiment.ga.trials;
    RunLine line;
    line.stage = stats.stage;
    line.generation = stats.generation + 1;
    line.best = stats.best;
    line.mean = stats.mean;
    line.evaluationsPerSecond = stats.seconds > 0 ? static_cast<double>(trials) / stats.seconds : 0.0;
    line.secondsPerGeneration = stats.seconds;
    line.remaining = remainingGenerations(state);
    if (m_mode == ProgressMode::Lines) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
        const double eta = elapsed / static_cast<double>(m_doneHere) * static_cast<double>(m_total - m_done);
        std::fprintf(m_out, "run %d stage %d %s gen %d/%d best %s mean %s evals/s %s ETA %s\n", stats.run, stats.stage,
                     stage.name.c_str(), line.generation, stage.generations, fixed(stats.best, 4).c_str(),
                     fixed(stats.mean, 4).c_str(), fixed(line.evaluationsPerSecond, 0).c_str(), duration(eta).c_str());
        std::fflush(m_out);
    } else {
        if (state.done(m_experiment)) m_active.erase(stats.run);
        else m_active[stats.run] = line;
        redraw(false);
    }
    // onStageEnd comes before the stage's last onGenerationEnd; its line reads better after that generation.
    const auto pending = m_pendingStageLines.find(stats.run);
    if (pending != m_pendingStageLines.end()) {
        printPermanent(pending->second);
        m_pendingStageLines.erase(pending);
    }
}

void ConsoleProgress::onStageEnd(const RunState& state, const StageResult& result)
{
    if (m_mode == ProgressMode::Quiet) return;
    std::lock_guard<std::mutex> lock(m_mutex);
    const StageConfig& stage = m_experiment.stages[static_cast<std::size_t>(result.stage)];
    m_total -= stage.generations - result.generations;
    std::string text = "run " + std::to_string(state.run) + " stage " + std::to_string(result.stage) + " '" + stage.name +
                       "' done after " + std::to_string(result.generations) + " generations: best " +
                       fixed(result.bestFitness, 4) + ", mean " + fixed(result.finalMean, 4);
    for (const RetestResult& retest : result.retests)
        text += "; retest " + retest.name + ": mean " + fixed(retest.mean, 4) + " over " + std::to_string(retest.trials) + " trials";
    m_pendingStageLines[state.run] = text;
}

void ConsoleProgress::finish()
{
    std::lock_guard<std::mutex> lock(m_mutex);
    clearBlock();
    m_active.clear();
}

int ConsoleProgress::nonFiniteCount() const
{
    std::lock_guard<std::mutex> lock(m_mutex);
    return m_nonFinite;
}

std::string ConsoleProgress::runLineText(int run, const RunLine& line) const
{
    const StageConfig& stage = m_experiment.stages[static_cast<std::size_t>(line.stage)];
    char buffer[256];
    std::snprintf(buffer, sizeof buffer, "run %3d  stage %d %-12.12s gen %4d/%-4d best %8s  mean %8s  %7s evals/s  ETA %s",
                  run, line.stage, stage.name.c_str(), line.generation, stage.generations,
                  fixed(line.best, 4).c_str(), fixed(line.mean, 4).c_str(), fixed(line.evaluationsPerSecond, 0).c_str(),
                  duration(line.secondsPerGeneration * line.remaining).c_str());
    return buffer;
}

std::string ConsoleProgress::barText() const
{
    constexpr int kWidth = 30;
    const double fraction = m_total > 0 ? static_cast<double>(m_done) / static_cast<double>(m_total) : 1.0;
    const int filled = static_cast<int>(fraction * kWidth);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    const double eta = m_doneHere > 0 ? elapsed / static_cast<double>(m_doneHere) * static_cast<double>(m_total - m_done)
                                      : std::nan("");
    std::string bar(1, '[');
    bar.append(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kWidth - filled), '-');
    bar += "] ";
    bar += fixed(100.0 * fraction, 0) + "%  " + std::to_string(m_done) + "/" + std::to_string(m_total) +
           " generations  elapsed " + duration(elapsed) + "  ETA " + duration(eta);
    return bar;
}

void ConsoleProgress::clearBlock()
{
    if (m_drawnLines > 0) std::fprintf(m_out, "\x1b[%dA\r\x1b[J", m_drawnLines);
    m_drawnLines = 0;
}

void ConsoleProgress::printPermanent(const std::string& text)
{
    if (m_mode == ProgressMode::Quiet) return;
    if (m_mode == ProgressMode::Terminal) clearBlock();
    std::fprintf(m_out, "%s\n", text.c_str());
    if (m_mode == ProgressMode::Terminal) redraw(true);
    std::fflush(m_out);
}

void ConsoleProgress::redraw(bool force)
{
    if (m_mode != ProgressMode::Terminal) return;
    const auto now = std::chrono::steady_clock::now();
    // Redrawing every generation of a fast job would cost more than the job; 10 frames a second is plenty.
    if (!force && m_drawnLines > 0 && now - m_lastDraw < std::chrono::milliseconds(100)) return;
    m_lastDraw = now;
    clearBlock();
    for (const auto& [run, line] : m_active) {
        std::fprintf(m_out, "%s\n", runLineText(run, line).c_str());
        ++m_drawnLines;
    }
    std::fprintf(m_out, "%s\n", barText().c_str());
    ++m_drawnLines;
    std::fflush(m_out);
}

} // namespace evolve
