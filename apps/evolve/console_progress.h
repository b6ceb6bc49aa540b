// apps/evolve/console_progress.h: progress of a job on the console, as a (thread-safe) Reporter plug-in.
#pragma once

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "evolution/experiment.h"
#include "evolution/run.h"

namespace evolve {

/// How progress is shown.
enum class ProgressMode {
    Terminal,  ///< a live block, redrawn in place: one line per active run, then a bar for the whole job
    Lines,     ///< one plain line per generation (logs, pipes)
    Quiet,     ///< nothing (errors and the final summary are the app's business)
};

/// Reports generations, finished stages and non-finite fitness values. Safe to share between runs that go
/// side by side: every call takes one lock.
class ConsoleProgress : public evolution::Reporter {
public:
    /// `states` are the runs' starting states (a resumed run's completed generations count as done); `experiment` must
    /// outlive the reporter; output goes to `out` (stderr in evolve). `width`: the columns a live line may take, 0 to
    /// ask the terminal `out` is at each redraw (TIOCGWINSZ, else $COLUMNS, else 80), so a resized window is followed.
    ConsoleProgress(const evolution::ExperimentConfig& experiment, const std::vector<evolution::RunState>& states,
                    ProgressMode mode, std::FILE* out, int width = 0);

    void onGenerationStart(const evolution::RunState& state) override;
    /// Prints a warning per non-finite fitness: run, stage, generation, genome index and trial.
    void onEvaluated(const evolution::RunState& state, const std::vector<evolution::Evaluation>& evaluations) override;
    void onGenerationEnd(const evolution::RunState& state, const evolution::GenerationStats& stats) override;
    void onStageEnd(const evolution::RunState& state, const evolution::StageResult& result) override;

    /// Clears the live block (call before printing anything else at the end of the job).
    void finish();
    /// Non-finite genome fitness values seen so far.
    int nonFiniteCount() const;

private:
    struct RunLine {
        int stage = 0;
        int generation =
            -1;  ///< generations.csv's `generation` of the stage's last finished one (0-based), -1: none yet
        double best = 0.0;
        double mean = 0.0;
        double evaluationsPerSecond = 0.0;
        double secondsPerGeneration = 0.0;
        int remaining = 0;  ///< generations left in the run
    };

    std::string runLineText(int run, const RunLine& line, int width) const;
    std::string barText(int width) const;
    int width() const;
    void printPermanent(const std::string& text);  // above the live block
    void redraw(bool force);
    void clearBlock();
    int remainingGenerations(const evolution::RunState& state) const;

    const evolution::ExperimentConfig& m_experiment;
    ProgressMode m_mode;
    std::FILE* m_out;
    int m_width = 0;
    mutable std::mutex m_mutex;
    std::chrono::steady_clock::time_point m_start;
    std::chrono::steady_clock::time_point m_lastDraw;
    long m_total = 0;     ///< generations in the job (shrinks when a stop rule ends a stage early)
    long m_done = 0;      ///< generations done, including those before a resume
    long m_doneHere = 0;  ///< generations done since this reporter was made (for the ETA)
    int m_drawnLines = 0;
    int m_nonFinite = 0;
    std::map<int, RunLine> m_active;
    std::map<int, std::string> m_pendingStageLines;  ///< per run: printed after the generation that ended the stage
};

}  // namespace evolve
