// apps/evolve/commands.h: the steps of an evolve job, shared by the one-process and the MPI entry points.
#pragma once

#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "storage/base_layers.h"
#include "console_progress.h"
#include "evolution/experiment.h"
#include "storage/folder_lock.h"
#include "storage/output_folder.h"
#include "evolution/run.h"
#include "options.h"

namespace evolve {

/// A job ready to run: its folder and the lock on it, its manifest (already saved), the recorded experiment
/// and base layers.
struct PreparedJob {
    std::string dir;
    storage::FolderLock lock;  ///< held until the job (this object) ends: one job per folder
    storage::Manifest manifest;
    evolution::ExperimentConfig experiment;
    std::vector<storage::BaseLayer> baseLayers;
};

/// A new job (resolve, prepare the folder, save the manifest) or a resumed one (load the manifest, record the
/// resume). `threads` (per rank) and `ranks` go into the manifest. Empty for --dry-run (the configuration
/// has been printed).
std::optional<PreparedJob> prepareJob(const Options& options, int threads, int ranks);

/// Terminal, plain lines or quiet, from --quiet and whether stderr is a terminal.
ProgressMode progressMode(const Options& options);

/// After the runs: the --stop-after-generations message (status 3), or the summary, the manifest's end time,
/// the figures and the closing lines (status 0). Returns the exit status.
int finishJob(const Options& options, PreparedJob& job, const std::vector<evolution::RunState>& states, bool complete,
              const ConsoleProgress& progress);

/// Prints "evolve: <what>" for an error main caught (boost::program_options errors with "(see --help)").
void printError(const std::exception& error);

} // namespace evolve
