// apps/evolve/console_progress.cpp: progress lines, the live block and non-finite warnings.
#include "console_progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

#include "common/number_text.h"
#include "storage/csv.h"

namespace evolve {

using namespace evolution;

namespace {

std::string duration(double seconds)
{
    if (!std::isfinite(seconds) || seconds < 0) return "?";
    const long s = std::lround(seconds);
    char buffer[32];
    if (s >= 3600)
        std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, (s / 60) % 60);
    else if (s >= 60)
        std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
    else
        std::snprintf(buffer, sizeof buffer, "%lds", s);
    return buffer;
}

// `text` cut to at most `width` bytes, not inside a UTF-8 sequence.
std::string truncated(std::string text, std::size_t width)
{
    if (text.size() <= width) return text;
    std::size_t end = width;
    while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
    text.resize(end);
    return text;
}

// The fields joined by single spaces, dropping the most expendable (highest `first`) until the line fits in
// `width`, then cut: a live line longer than the terminal wraps, and the cursor-up redraw then garbles the block.
std::string fitted(std::vector<std::pair<int, std::string>> fields, std::size_t width)
{
    for (;;) {
        std::string line;
        for (const auto& field : fields) line += (line.empty() ? "" : " ") + field.second;
        auto drop = fields.end();
        for (auto f = fields.begin(); f != fields.end(); ++f)
            if (f->first > 0 && (drop == fields.end() || f->first > drop->first)) drop = f;
        if (line.size() <= width || drop == fields.end()) return truncated(line, width);
        fields.erase(drop);
    }
}

// A generation as generations.csv numbers it (0-based within its stage), "-" before the first.
std::string generationText(int generation) { return generation < 0 ? "-" : std::to_string(generation); }

}  // namespace

ConsoleProgress::ConsoleProgress(const ExperimentConfig& experiment, const std::vector<RunState>& states,
                                 ProgressMode mode, std::FILE* out, int width)
    : m_experiment(experiment), m_mode(mode), m_out(out), m_width(width), m_start(std::chrono::steady_clock::now()),
      m_lastDraw(m_start)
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
        remaining +=
            m_experiment.stages[static_cast<std::size_t>(s)].generations - (s == state.stage ? state.generation : 0);
    return remaining;
}

void ConsoleProgress::onGenerationStart(const RunState& state)
{
    if (m_mode != ProgressMode::Terminal) return;
    std::lock_guard<std::mutex> lock(m_mutex);
    if (!m_active.count(state.run)) {
        RunLine line;
        line.stage = state.stage;
        line.generation = state.generation - 1;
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
        const std::string where = "warning: run " + std::to_string(state.run) + ", stage " +
            std::to_string(state.stage) + " '" + m_experiment.stages[static_cast<std::size_t>(state.stage)].name +
            "', generation " + std::to_string(state.generation) + ", genome " + std::to_string(g);
        bool named = false;
        const std::vector<TrialResult>& trials = evaluations[g].trials;
        for (std::size_t t = 0; t < trials.size(); ++t) {
            if (std::isfinite(trials[t].fitness)) continue;
            printPermanent(where + ", trial " + std::to_string(t) + ": non-finite fitness (" +
                           storage::formatNumber(trials[t].fitness) + ")");
            named = true;
        }
        if (!named)
            printPermanent(where + ": non-finite fitness (" + storage::formatNumber(evaluations[g].fitness) + ")");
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
    line.generation = stats.generation;  // as generations.csv numbers it
    line.best = stats.best;
    line.mean = stats.mean;
    line.evaluationsPerSecond = stats.seconds > 0 ? static_cast<double>(trials) / stats.seconds : 0.0;
    line.secondsPerGeneration = stats.seconds;
    line.remaining = remainingGenerations(state);
    if (m_mode == ProgressMode::Lines) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
        const double eta = elapsed / static_cast<double>(m_doneHere) * static_cast<double>(m_total - m_done);
        std::fprintf(m_out, "run %d stage %d %s gen %d/%d best %s mean %s evals/s %s ETA %s\n", stats.run, stats.stage,
                     stage.name.c_str(), line.generation, stage.generations - 1,
                     common::fixedOrWord(stats.best, 4).c_str(), common::fixedOrWord(stats.mean, 4).c_str(),
                     common::fixedOrWord(line.evaluationsPerSecond, 0).c_str(), duration(eta).c_str());
        std::fflush(m_out);
    } else {
        if (state.done(m_experiment))
            m_active.erase(stats.run);
        else
            m_active[stats.run] = line;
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
    std::string text = "run " + std::to_string(state.run) + " stage " + std::to_string(result.stage) + " '" +
        stage.name + "' done after " + std::to_string(result.generations) + " generations: best " +
        common::fixedOrWord(result.bestFitness, 4) + ", mean " + common::fixedOrWord(result.finalMean, 4);
    for (const RetestResult& retest : result.retests)
        text += "; retest " + retest.name + ": mean " + common::fixedOrWord(retest.mean, 4) + " over " +
            std::to_string(retest.trials) + " trials";
    m_pendingStageLines[state.run] = text;
}

void ConsoleProgress::finish()
{
    std::lock_guard<std::mutex> lock(m_mutex);
    clearBlock();
    m_active.clear();
    // A stage that ended with no generation after it (the last stage skipped: nothing to evolve) still has its line.
    for (const auto& [run, text] : m_pendingStageLines)
        if (m_mode != ProgressMode::Quiet) std::fprintf(m_out, "%s\n", text.c_str());
    m_pendingStageLines.clear();
    std::fflush(m_out);
}

int ConsoleProgress::nonFiniteCount() const
{
    std::lock_guard<std::mutex> lock(m_mutex);
    return m_nonFinite;
}

int ConsoleProgress::width() const
{
    if (m_width > 0) return m_width;
    winsize size{};
    if (ioctl(fileno(m_out), TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
    if (const char* columns = std::getenv("COLUMNS")) {
        const int value = std::atoi(columns);
        if (value > 0) return value;
    }
    return 80;
}

std::string ConsoleProgress::runLineText(int run, const RunLine& line, int width) const
{
    const StageConfig& stage = m_experiment.stages[static_cast<std::size_t>(line.stage)];
    // The generation and its stage's last as generations.csv numbers them (0-based), so "gen 99/99" is its last row.
    const std::string generation = generationText(line.generation) + "/" + std::to_string(stage.generations - 1);
    const std::string eta = duration(line.secondsPerGeneration * line.remaining);
    // The last column stays free: some terminals wrap a line that fills the width.
    const std::size_t room = static_cast<std::size_t>(std::max(1, width - 1));
    char buffer[256];
    std::snprintf(buffer, sizeof buffer, "run %3d  stage %d %-12.12s gen %-9s best %8s  mean %8s  %7s evals/s  ETA %s",
                  run, line.stage, stage.name.c_str(), generation.c_str(), common::fixedOrWord(line.best, 4).c_str(),
                  common::fixedOrWord(line.mean, 4).c_str(), common::fixedOrWord(line.evaluationsPerSecond, 0).c_str(),
                  eta.c_str());
    if (std::string(buffer).size() <= room) return buffer;
    // Narrower: single spaces, and the least telling fields go first (evaluations/s, mean, stage name, ETA, best).
    return fitted({{0, "run " + std::to_string(run)},
                   {0, "stage " + std::to_string(line.stage)},
                   {3, truncated(stage.name, 12)},
                   {0, "gen " + generation},
                   {1, "best " + common::fixedOrWord(line.best, 4)},
                   {4, "mean " + common::fixedOrWord(line.mean, 4)},
                   {5, common::fixedOrWord(line.evaluationsPerSecond, 0) + " evals/s"},
                   {2, "ETA " + eta}},
                  room);
}

std::string ConsoleProgress::barText(int width) const
{
    const double fraction = m_total > 0 ? static_cast<double>(m_done) / static_cast<double>(m_total) : 1.0;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    const double eta = m_doneHere > 0
        ? elapsed / static_cast<double>(m_doneHere) * static_cast<double>(m_total - m_done)
        : std::nan("");
    const std::size_t room = static_cast<std::size_t>(std::max(1, width - 1));
    const std::string percent = common::fixedOrWord(100.0 * fraction, 0) + "%";
    const std::string count = std::to_string(m_done) + "/" + std::to_string(m_total) + " generations";
    // Longest first; the bar itself shrinks (to 10 cells, then none) only once the words are short.
    const std::string tails[] = {percent + "  " + count + "  elapsed " + duration(elapsed) + "  ETA " + duration(eta),
                                 percent + "  " + count + "  ETA " + duration(eta), percent + " ETA " + duration(eta)};
    auto bar = [&](int cells) {
        const int filled = static_cast<int>(fraction * cells);
        std::string text(1, '[');
        text.append(static_cast<std::size_t>(filled), '#');
        text.append(static_cast<std::size_t>(cells - filled), '-');
        return text + "] ";
    };
    for (const std::string& tail : tails)
        if (bar(30).size() + tail.size() <= room) return bar(30) + tail;
    const std::string& shortest = tails[2];
    if (bar(10).size() + shortest.size() <= room) {
        const int cells = static_cast<int>(std::min<std::size_t>(30, room - shortest.size() - 3));
        return bar(cells) + shortest;
    }
    return truncated(shortest, room);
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
    const int columns = width();
    for (const auto& [run, line] : m_active) {
        std::fprintf(m_out, "%s\n", runLineText(run, line, columns).c_str());
        ++m_drawnLines;
    }
    std::fprintf(m_out, "%s\n", barText(columns).c_str());
    ++m_drawnLines;
    std::fflush(m_out);
}

}  // namespace evolve
