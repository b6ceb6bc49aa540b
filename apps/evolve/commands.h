// apps/evolve/commands.h: the steps of an evolve job, shared by the one-process and the MPI entry points.
#pragma once

#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "evolution/base_layers.h"
#include "evolution/console_progress.h"
#include "evolution/experiment.h"
#include "evolution/output_folder.h"
#include "evolution/run.h"
#include "options.h"

namespace evolve {

/// A job ready to run: its folder, its manifest (already saved), the recorded experiment and base layers.
struct PreparedJob {
    std::string dir;
    evolution::Manifest manifest;
    evolution::ExperimentConfig experiment;
    std::vector<evolution::BaseLayer> baseLayers;
};

/// A new job (resolve, prepare the folder, save the manifest) or a resumed one (load the manifest, record the
/// resume). `threads` (per rank) and `ranks` go into the manifest. Empty for --dry-run (the configuration
/// has been printed).
std::optional<PreparedJob> prepareJob(const Options& options, int threads, int ranks);

/// Terminal, plain lines or quiet, from --quiet and whether stderr is a terminal.
evolution::ProgressMode progressMode(const Options& options);

/// After the runs: the --stop-after-generations message (status 3), or the summary, the manifest's end time,
/// the figures and the closing lines (status 0). Returns the exit status.
int finishJob(const Options& options, PreparedJob& job, const std::vector<evolution::RunState>& states, bool complete,
              const evolution::ConsoleProgress& progress);

/// Prints "evolve: <what>" for an error main caught (boost::program_options errors with "(see --help)").
void printError(const std::exception& error);

} // namespace evolve
