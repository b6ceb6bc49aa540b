// storage/job.h: all runs of an experiment in one output folder, side by side or one after another.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "evolution/experiment.h"
#include "evolution/run.h"
#include "storage/base_layers.h"

namespace storage {

/// How a job is run. None of it changes results: every seed is derived (SPEC section 3, "RNG").
struct JobOptions {
    int threads = 1;  ///< worker threads, >= 1
    /// Test hook (evolve --stop-after-generations): stop, as if killed, once this many generations have been
    /// run in this call, counted over all runs. 0: never.
    int stopAfterGenerations = 0;
    /// If set, the job stops once it holds a non-zero value (evolve's SIGINT/SIGTERM handler stores the signal):
    /// each run finishes the generation in progress and its files, so nothing is left half-written. Not owned.
    const std::atomic<int>* stopRequest = nullptr;
    evolution::Reporter* progress =
        nullptr;  ///< shared by every run, called from worker threads (must be thread-safe); may be null
    /// If set, every run goes one after another on the calling thread with this evaluator (e.g.
    /// cluster::MpiEvaluator, which must be called from the thread that initialised MPI); `threads` is then
    /// the evaluator's business. Not owned; may be null.
    evolution::Evaluator* evaluator = nullptr;
};

/// Each run's starting state: its checkpoint in DIR/run-<r>/checkpoint.json if there is one (validated
/// against `recorded`), else a fresh start (with the base layers).
std::vector<evolution::RunState> loadOrStartRuns(const evolution::ExperimentConfig& recorded,
                                                 const std::vector<BaseLayer>& baseLayers, const std::string& dir);

/// How many leading stages `source` and `target` share, run for run: 0 unless seed, runs, GA, world, plasticity,
/// layout options and retestAt are equal; then the count of leading stages whose configurations are equal. The
/// conditional reading (layoutOptions.conditionalReading) may differ: a stage is shared only if its layout is the same
/// under both.
int sharedStages(const evolution::ExperimentConfig& source, const evolution::ExperimentConfig& target);

/// The runs of a new job forked from a finished one (evolve --fork-from), read and checked without writing
/// anything: each run's state is SRC's run after its first `stages` stages (results, best genomes, the count of their rows of SRC's
/// generations.csv, which must be there),
/// about to start stage `stages` of `target`. Since every seed is derived, the forked runs end bit for bit where
/// `target` run from scratch would. Throws common::Error "--fork-from SRC: ..." saying why there is nothing to
/// take over (the first setting the experiments differ at; a target whose stages are all shared) or that
/// `stages` is not in 1..min(sharedStages, target stages - 1), or naming the checkpoint that cannot be used.
std::vector<evolution::RunState> forkStates(const evolution::ExperimentConfig& source, const std::string& sourceDir,
                                            const evolution::ExperimentConfig& target, int stages);

/// Writes the forked runs' files into DIR: each run's stage-<k>-best.json (k < its stage), generations.csv (the
/// taken-over stages' rows of SRC's) and checkpoint.json, from which the job starts (and resumes).
void writeForkedRuns(const evolution::ExperimentConfig& target, const std::vector<evolution::RunState>& states,
                     const std::string& sourceDir, const std::string& dir);

/// Refuses a fork whose new folder `outDir` is its source `sourceDir`, by any path (`X`, `./X`, `X/`, a
/// symbolic link to X: compared after resolving links), or holds it (`--out` a parent of the source, whose
/// run-<r>/ folders `--force` would remove): common::Error "--fork-from SRC and --out DIR are the same folder"
/// (or "--out DIR holds the --fork-from folder SRC"). Called before the new folder is touched, so the source job
/// is never removed by its own fork.
void checkForkTarget(const std::string& sourceDir, const std::string& outDir);

/// forkStates, then writeForkedRuns into DIR.
std::vector<evolution::RunState> forkRuns(const evolution::ExperimentConfig& source, const std::string& sourceDir,
                                          const evolution::ExperimentConfig& target, int stages,
                                          const std::string& dir);

/// Runs every unfinished run in `states` to the end, writing DIR/run-<r>/ (generations.csv, checkpoint.json,
/// stage-<k>-best.json, best.json, layer-<name>.json) through reporters. At a run's first generation here its
/// generations.csv is cut back to the rows its state records (CsvReporter::open). With `options.evaluator` set, runs
/// go one after another on it. Otherwise, with at least `threads` unfinished runs, `threads` runs go side by
/// side, each with a serial evaluator; with fewer they go one after another on a thread-pool evaluator.
/// Returns true if every run finished (false: stopped by stopAfterGenerations or stopRequest).
/// An error in any run stops the others and is re-thrown.
bool runJob(const evolution::ExperimentConfig& recorded, const std::string& dir,
            std::vector<evolution::RunState>& states, const JobOptions& options);

}  // namespace storage
