// apps/evolve/commands.h: the steps of an evolve job, shared by the one-process and the MPI entry points.
#pragma once

#include <atomic>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "console_progress.h"
#include "evolution/experiment.h"
#include "evolution/run.h"
#include "options.h"
#include "storage/base_layers.h"
#include "storage/folder_lock.h"
#include "storage/output_folder.h"

namespace evolve {

/// A job ready to run: its folder and the lock on it, its manifest (already saved), the recorded experiment,
/// base layers and each run's starting state (storage::loadOrStartRuns).
struct PreparedJob {
    std::string dir;
    storage::FolderLock lock;  ///< held until the job (this object) ends: one job per folder
    storage::Manifest manifest;
    evolution::ExperimentConfig experiment;
    std::vector<storage::BaseLayer> baseLayers;
    std::vector<evolution::RunState> states;  ///< every run's state: its checkpoint, or a fresh start
};

/// A new job (resolve, check every task's placement and the fork, prepare the folder, save the manifest, write
/// the forked runs) or a resumed one (load the manifest and every checkpoint, then record the resume). `threads` (per rank) and `ranks` go into the manifest. Empty for --dry-run (the configuration
/// has been printed).
std::optional<PreparedJob> prepareJob(const Options& options, int threads, int ranks);

/// Terminal, plain lines or quiet, from --quiet and whether stderr is a terminal.
ProgressMode progressMode(const Options& options);

/// After the runs: the --stop-after-generations message (status 3), or the summary, the manifest's end time,
/// the figures and the closing lines (status 0; 2 if the figures failed, reported on stderr, the job being
/// complete). A non-zero `stopRequest` (the SIGINT/SIGTERM handler's) while gnuplot runs kills it and ends the
/// job as an interrupt: the resume line, status 128 + the signal, no figures or report. Returns the exit status.
int finishJob(const Options& options, PreparedJob& job, const std::vector<evolution::RunState>& states, bool complete,
              const ConsoleProgress& progress, const std::atomic<int>* stopRequest = nullptr);

/// Prints "evolve: <what>" for an error main caught (boost::program_options errors with "(see --help)").
void printError(const std::exception& error);

}  // namespace evolve
