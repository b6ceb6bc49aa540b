// apps/evolve/options.cpp: flag parsing (Boost.Program_options) and resolving the experiment.
#include "options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "cli/command_line.h"
#include "cli/version.h"
#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/experiment_file.h"
#include "storage/presets.h"
#include "storage/user_file.h"
#include "storage/world_profile.h"

namespace evolve {

namespace po = boost::program_options;

namespace {

template <typename T>
void copyIfGiven(const po::variables_map& vm, const char* name, std::optional<T>& out)
{
    if (vm.count(name)) out = vm[name].as<T>();
}

// "key.path=value" with the value printed as JSON, for the flags that are shorthands for --set.
std::string assignment(const std::string& path, const nlohmann::json& value) { return path + "=" + value.dump(); }

}  // namespace

Options parseOptions(int argc, char** argv)
{
    Options options;
    std::uint64_t seed = 0;
    const unsigned cores = std::thread::hardware_concurrency();
    po::options_description visible(
        "evolve: evolve the paper's controllers into an output folder\n\n"
        "usage: evolve --experiment NAME | --config FILE | --resume DIR | --list [flags]\n\nflags");
    visible.add_options()("help,h", "this text")("version", cli::kVersionHelp)(
        "experiment", po::value<std::string>(&options.experiment)->value_name("NAME"),
        "run a compiled-in preset (see --list)")("config", po::value<std::string>(&options.config)->value_name("FILE"),
                                                 "run an experiment file (the presets' format)")(
        "list", "list the presets with their paper section and description")(
        "runs", po::value<int>()->value_name("N"), "independent runs (default: the experiment's)")(
        "seed", cli::seedValue("--seed", &seed), "experiment seed; run r uses a seed derived from (seed, r)")(
        "threads",
        po::value<int>(&options.threads)->value_name("N")->default_value(cores == 0 ? 1 : static_cast<int>(cores)),
        "worker threads (default: all cores; under MPI per rank, default the node's cores shared by its ranks)")(
        "distribute", po::value<std::string>(&options.distribute)->value_name("MODE")->default_value("auto"),
        "under mpirun/srun: runs (whole runs per rank), genomes (each generation over all ranks) or auto "
        "(runs if there are at least as many unfinished runs as ranks)")(
        "generations", po::value<int>()->value_name("N"), "generations of every stage")(
        "population", po::value<int>()->value_name("N"), "population size (ga.population)")(
        "trials", po::value<int>()->value_name("N"), "trials per genome and generation (ga.trials)")(
        "mutation-rate", po::value<double>()->value_name("P"), "per-field mutation probability (ga.mutationRate)")(
        "retest-trials", po::value<int>()->value_name("N"), "trials of every stage's re-tests (retests.N.trials)")(
        "world", po::value<std::string>(&options.world)->value_name("NAME|FILE"),
        "world profile NAME (assets/worlds/NAME.json, compiled in) or profile FILE: replaces the experiment's world "
        "(its profile and overrides); --set world.KEY=VALUE still applies on top")(
        "set", po::value<std::vector<std::string>>(&options.settings)->value_name("KEY.PATH=VALUE")->composing(),
        "KEY.PATH=VALUE, e.g. stages.0.task.steps=40 (repeatable)")(
        "base-layers", po::value<std::vector<std::string>>(&options.baseLayers)->value_name("FILE...")->multitoken(),
        "layer files (layer-<name>.json) that replace and freeze the layers of those names in the first stage")(
        "out", po::value<std::string>(&options.out)->value_name("DIR"),
        "output folder (default: results/<experiment>-<UTC time>)")(
        "resume", po::value<std::string>(&options.resume)->value_name("DIR"),
        "continue the job in DIR from its checkpoints")(
        "fork-from", po::value<std::string>(&options.forkFrom)->value_name("DIR"),
        "start each run from the finished job DIR's run after the stages both experiments share (bit for bit what "
        "a run from scratch gives, without recomputing them)")(
        "fork-stages", po::value<int>()->value_name("N"),
        "with --fork-from: take over this many stages (default: all shared but the last)")(
        "force", "overwrite an existing output folder")("dry-run", "print the resolved configuration as JSON and exit")(
        "quiet", "print only errors and the final summary")("no-plot", "do not draw the figures at the end")(
        "check",
        "first run the task check of `analyze task` on the resolved experiment (seed 2026), print it and the "
        "criteria, then run the job whatever it found")(
        "check-only", "run the task check, print it and exit: 0 if every applicable criterion passes, 1 if not")(
        "check-trials", po::value<int>(&options.checkTrials)->value_name("N")->default_value(500),
        "trials per hand-built controller of --check / --check-only (below 500 the placement check shrinks with them)")(
        "no-report", "do not write report.html (the HTML report) at the end");
    po::options_description hidden;
    std::string kill;
    hidden.add_options()("stop-after-generations", po::value<int>(&options.stopAfterGenerations)->value_name("N"),
                         "test hook: stop as if killed after N generations")(
        "kill-rank-after-batches", po::value<std::string>(&kill)->value_name("RANK:N"),
        "test hook under MPI: RANK:N, rank RANK (> 0) kills itself after receiving N batches");
    po::options_description all;
    all.add(visible).add(hidden);

    po::variables_map vm;
    cli::store(argc, argv, all, vm);
    po::notify(vm);
    std::ostringstream usage;
    usage << visible;
    options.usage = usage.str();
    for (int i = 0; i < argc; ++i) options.commandLine.emplace_back(argv[i]);
    options.help = vm.count("help") > 0;
    options.version = vm.count("version") > 0;
    options.list = vm.count("list") > 0;
    options.dryRun = vm.count("dry-run") > 0;
    options.quiet = vm.count("quiet") > 0;
    options.force = vm.count("force") > 0;
    options.noPlot = vm.count("no-plot") > 0;
    options.checkOnly = vm.count("check-only") > 0;
    options.check = vm.count("check") > 0 || options.checkOnly;
    if (!vm["check-trials"].defaulted() && !options.check)
        throw common::Error("--check-trials needs --check or --check-only");
    if (options.checkTrials < 5 || options.checkTrials > 1000000)
        throw common::Error("--check-trials " + std::to_string(options.checkTrials) + ": expected 5..1000000");
    options.noReport = vm.count("no-report") > 0;
    copyIfGiven(vm, "runs", options.runs);
    if (vm.count("seed")) options.seed = seed;
    copyIfGiven(vm, "generations", options.generations);
    copyIfGiven(vm, "population", options.population);
    copyIfGiven(vm, "trials", options.trials);
    copyIfGiven(vm, "mutation-rate", options.mutationRate);
    // JSON has no NaN or infinity: in the --set the flag stands for, NaN would be written as null, and the
    // next setting (or the final parse) would report the broken document as its own error.
    if (options.mutationRate && !std::isfinite(*options.mutationRate))
        throw common::Error("--mutation-rate " + std::to_string(*options.mutationRate) +
                            ": expected a finite number in [0, 1]");
    copyIfGiven(vm, "retest-trials", options.retestTrials);
    copyIfGiven(vm, "fork-stages", options.forkStages);
    if (options.help || options.version) return options;

    const int sources =
        static_cast<int>(vm.count("experiment") + vm.count("config") + vm.count("list") + vm.count("resume"));
    if (sources != 1)
        throw common::Error(
            "expected exactly one of --experiment NAME, --config FILE, --resume DIR or --list (see --help)");
    if (options.threads < 1 || options.threads > 1024)
        throw common::Error("--threads " + std::to_string(options.threads) + ": expected 1..1024");
    options.threadsGiven = !vm["threads"].defaulted();
    {  // the MPI flags, checked even without MPI so a script fails the same everywhere
        if (options.distribute != "auto" && options.distribute != "runs" && options.distribute != "genomes")
            throw common::Error("--distribute " + options.distribute + ": expected auto, runs or genomes");
        if (vm.count("kill-rank-after-batches")) {
            int rank = 0, batches = 0;
            char extra = 0;
            if (std::sscanf(kill.c_str(), "%d:%d%c", &rank, &batches, &extra) != 2 || rank < 1 || batches < 1)
                throw common::Error("--kill-rank-after-batches " + kill +
                                    ": expected RANK:N with RANK >= 1 and N >= 1");
            options.killRank = rank;
            options.killAfterBatches = batches;
        }
    }
    if (vm.count("stop-after-generations") && options.stopAfterGenerations < 1)
        throw common::Error("--stop-after-generations " + std::to_string(options.stopAfterGenerations) +
                            ": expected >= 1");
    if (options.forkStages && options.forkFrom.empty()) throw common::Error("--fork-stages needs --fork-from DIR");
    if (!options.forkFrom.empty() && (!options.resume.empty() || !options.baseLayers.empty()))
        throw common::Error("--fork-from cannot be combined with --resume or --base-layers");
    if (!options.resume.empty()) {
        // A resumed job must finish as the uninterrupted one would, so its configuration is the manifest's.
        for (const auto& [name, value] : vm) {
            const bool allowed = name == "resume" || name == "threads" || name == "quiet" || name == "no-plot" ||
                name == "no-report" || name == "stop-after-generations" || name == "distribute" ||
                name == "kill-rank-after-batches";
            if (!allowed && !value.defaulted())
                throw common::Error("--" + name +
                                    " cannot be combined with --resume: the configuration is DIR/manifest.json's "
                                    "(only --threads, --distribute, --quiet, --no-plot and --no-report are allowed)");
        }
    }
    return options;
}

ResolvedExperiment resolveExperiment(const Options& options)
{
    const bool preset = !options.experiment.empty();
    const std::string source = preset ? "--experiment " + options.experiment : options.config;
    std::string text;
    try {
        text = preset ? storage::presetJson(options.experiment)
                      : storage::readUserFile(options.config, storage::FileKind::Experiment);
    } catch (const common::Error& e) {
        throw common::Error((preset ? "--experiment: " : "--config: ") + std::string(e.what()));
    }
    storage::parseExperiment(text, source);  // the file as given must be valid; errors name its line and key
    nlohmann::json document = nlohmann::json::parse(text);
    if (!preset) storage::resolveLayoutFiles(document, options.config);

    if (!options.world.empty()) storage::applyWorld(document, storage::resolveWorld(options.world));

    std::vector<std::string> settings;
    if (options.runs) settings.push_back(assignment("runs", *options.runs));
    if (options.seed) settings.push_back(assignment("seed", *options.seed));
    if (options.population) settings.push_back(assignment("ga.population", *options.population));
    if (options.trials) settings.push_back(assignment("ga.trials", *options.trials));
    if (options.mutationRate) settings.push_back(assignment("ga.mutationRate", *options.mutationRate));
    if (options.generations) {
        for (std::size_t s = 0; s < document["stages"].size(); ++s)
            settings.push_back(assignment("stages." + std::to_string(s) + ".generations", *options.generations));
    }
    if (options.retestTrials) {
        for (std::size_t s = 0; s < document["stages"].size(); ++s) {
            const nlohmann::json& stage = document["stages"][s];
            const std::size_t count = stage.contains("retests") ? stage["retests"].size() : 0;
            for (std::size_t k = 0; k < count; ++k)
                settings.push_back(
                    assignment("stages." + std::to_string(s) + ".retests." + std::to_string(k) + ".trials",
                               *options.retestTrials));
        }
    }
    settings.insert(settings.end(), options.settings.begin(), options.settings.end());
    for (const std::string& setting : settings) storage::applySetting(document, setting);

    ResolvedExperiment resolved;
    const std::string label =
        settings.empty() && options.world.empty() ? source : source + " with the command line's settings";
    resolved.experiment = storage::experimentFromJson(document, label);
    resolved.baseLayers = storage::loadBaseLayers(options.baseLayers);
    resolved.experiment = storage::withBaseLayers(resolved.experiment, resolved.baseLayers);
    return resolved;
}

std::string presetList()
{
    // In the paper's order, by experiment ID: E1, E1b, ..., E2, ..., E6a, E6b (the number, then the letters).
    std::vector<std::pair<const storage::Preset*, evolution::ExperimentConfig>> entries;
    for (const storage::Preset& preset : storage::presets())
        entries.emplace_back(&preset, storage::parseExperiment(preset.json, "preset " + preset.name));
    const auto key = [](const std::string& id) {
        const std::size_t digits = id.find_first_of("0123456789");
        const std::size_t end = digits == std::string::npos ? id.size() : id.find_first_not_of("0123456789", digits);
        const long number = digits == std::string::npos ? 0 : std::stol(id.substr(digits, end - digits));
        return std::make_tuple(id.substr(0, digits == std::string::npos ? id.size() : digits), number,
                               end == std::string::npos ? std::string() : id.substr(end));
    };
    std::stable_sort(entries.begin(), entries.end(),
                     [&](const auto& a, const auto& b) { return key(a.second.id) < key(b.second.id); });
    std::string text;
    for (const auto& [preset, e] : entries) {
        char line[512];
        std::snprintf(line, sizeof line, "%-34s %-5s section %-6s %s\n", preset->name.c_str(), e.id.c_str(),
                      e.paperSection.c_str(), e.description.c_str());
        text += line;
    }
    return text;
}

}  // namespace evolve
