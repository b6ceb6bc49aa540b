// apps/evolve/options.h: evolve's command line, and turning it into the configuration a job records.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evolution/experiment.h"
#include "storage/base_layers.h"

namespace evolve {

/// The parsed flags, before anything is read from disk.
struct Options {
    bool help = false;
    bool version = false;  ///< --version: print the version and the commit, and exit
    bool list = false;
    bool dryRun = false;
    bool quiet = false;
    bool force = false;
    bool noPlot = false;
    bool check = false;             ///< --check: run the task check (analyze task) before the job
    bool checkOnly = false;         ///< --check-only: run it and exit (0 pass, 1 fail)
    int checkTrials = 500;          ///< --check-trials N: trials per hand-built controller of the check
    bool noReport = false;          ///< --no-report: no report.html at the end
    std::string experiment;         ///< --experiment NAME (a preset)
    std::string config;             ///< --config FILE
    std::string out;                ///< --out DIR
    std::string resume;             ///< --resume DIR
    std::string forkFrom;           ///< --fork-from DIR: take over DIR's finished leading stages
    std::optional<int> forkStages;  ///< --fork-stages K (default: every shared stage but the last)
    std::optional<int> runs;
    std::optional<std::uint64_t> seed;
    std::optional<int> generations;  ///< every stage
    std::optional<int> population;
    std::optional<int> trials;
    std::optional<double> mutationRate;
    std::optional<int> retestTrials;      ///< every retest of every stage
    std::string world;                    ///< --world NAME|FILE: above the experiment's world, below --set
    std::vector<std::string> settings;    ///< --set key.path=value, in order
    std::vector<std::string> baseLayers;  ///< --base-layers FILE...
    int threads = 1;                      ///< --threads, default: all cores
    bool threadsGiven = false;            ///< --threads was on the command line (under MPI the default is
                                          ///< the node's cores shared by its ranks)
    std::string distribute = "auto";      ///< --distribute auto|runs|genomes (under MPI)
    int killRank = -1;                    ///< hidden test hook --kill-rank-after-batches RANK:N
    int killAfterBatches = 0;
    int stopAfterGenerations = 0;          ///< hidden test hook: stop as if killed
    std::vector<std::string> commandLine;  ///< argv
    std::string usage;                     ///< the --help text
};

/// Parses argv. Throws boost::program_options errors for unknown or malformed flags and common::Error for
/// combinations that make no sense (none or several of --experiment/--config/--list/--resume; configuration
/// flags with --resume; --threads out of range).
Options parseOptions(int argc, char** argv);

/// The configuration a new job records, and where it came from.
struct ResolvedExperiment {
    evolution::ExperimentConfig experiment;  ///< flags, --set and base layers applied, validated
    std::vector<storage::BaseLayer> baseLayers;
};

/// Reads the preset or file, applies the flags and every --set in order (storage::applySetting), parses
/// strictly and validates, then loads and checks the base layers. Errors name the flag, file or key path.
ResolvedExperiment resolveExperiment(const Options& options);

/// `evolve --list`: every preset with its ID, paper section and one-line description.
std::string presetList();

}  // namespace evolve
