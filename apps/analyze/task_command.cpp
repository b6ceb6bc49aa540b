// apps/analyze/task_command.cpp: `analyze task` (is the task well-posed?) and `analyze reference-search`.
#include "task_command.h"

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "cli/command_line.h"
#include "common/error.h"
#include "flags.h"
#include "storage/atomic_file.h"
#include "storage/controller_file.h"
#include "storage/experiment_source.h"
#include "study/reference_search.h"
#include "study/task_check.h"
#include "study/task_check_evolved.h"

namespace analyze {

namespace po = boost::program_options;

namespace {

const char* kTaskUsage =
    "usage: analyze task --experiment NAME | --config FILE [--world NAME|FILE] [--set KEY.PATH=VALUE ...] [--evolved "
    "FILE ...]\n"
    "                    [--json] [--write-json FILE]\n"
    "                    [--trials N] [--seed S] [--threads N] [further sizes below]\n"
    "       analyze task --from-job DIR [--stage S ...] [--json] [--write-json FILE] [--write-markdown FILE]\n"
    "                    [--trials N] [--seed S] [--threads N] [--random-genomes N] [--random-genome-trials N]\n"
    "Per stage: the chance level, the hand-built ceilings, the room the stage leaves its new layer, evolvability;\n"
    "then placement failures and the criteria (a)-(d) of SPEC 4.4, each PASS or FAIL.\n"
    "With --from-job: SPEC 4.4 v3 over each run's own evolved lower layers (the job's stage bests): the room over\n"
    "each evolved L1, the learners in front of each evolved L1+L2, pairwise selection, the learner criterion both\n"
    "absolute and relative to the run's latch; Markdown on stdout.\n"
    "Exit status: 0 every applicable criterion passes, 1 some fail, 2 bad input.\n";

}  // namespace

int taskCommand(int argc, const char* const* argv)
{
    storage::ExperimentSource source;
    study::TaskCheckOptions options;
    std::vector<std::string> evolved;
    std::string writeJson;
    std::string fromJob;
    std::string writeMarkdown;
    std::vector<int> stages;
    po::options_description flags("analyze task");
    flags.add_options()("help,h", "this text")("experiment", po::value<std::string>(&source.preset)->value_name("NAME"),
                                               "a compiled-in preset (evolve --list)")(
        "config", po::value<std::string>(&source.file)->value_name("FILE"), "an experiment file (the presets' format)")(
        "world", po::value<std::string>(&source.world)->value_name("NAME|FILE"),
        "a world profile NAME or FILE that replaces the experiment's world, before any --set")(
        "set", po::value<std::vector<std::string>>(&source.settings)->value_name("KEY.PATH=VALUE")->composing(),
        "KEY.PATH=VALUE as in evolve, e.g. world.haltSteps=50 (repeatable)")(
        "evolved", po::value<std::vector<std::string>>(&evolved)->value_name("FILE")->composing(),
        "a controller file (e.g. run-000/stage-1-best.json): the share of its single mutations that improve it "
        "(repeatable, one per stage)")("json", "print the check as JSON instead of tables")(
        "write-json", po::value<std::string>(&writeJson)->value_name("FILE"), "also write the check as JSON to FILE")(
        "trials", po::value<int>(&options.trials)->value_name("N"), "trials per hand-built controller (default 500)")(
        "seed", cli::seedValue("--seed", &options.seed),
        "seed of every trial and draw (default 2026)")("threads", po::value<int>(&options.threads)->value_name("N"),
                                                       "worker threads (default 1); results do not depend on it")(
        "random-genomes", po::value<int>(&options.randomGenomes)->value_name("N"),
        "chance level: random genomes (default 20)")("random-genome-trials",
                                                     po::value<int>(&options.randomGenomeTrials)->value_name("N"),
                                                     "trials of each (default 100)")(
        "evolvability-genomes", po::value<int>(&options.evolvabilityGenomes)->value_name("N"),
        "random new layers (default 50)")("evolvability-trials",
                                          po::value<int>(&options.evolvabilityTrials)->value_name("N"),
                                          "trials of each (default 50)")(
        "layouts", po::value<int>(&options.placementLayouts)->value_name("N"),
        "placement check: layouts, each with 25 relocations where robots reach (default 100000)")(
        "mutants", po::value<int>(&options.mutants)->value_name("N"),
        "single mutations of the --evolved layer (default 50)")("mutant-trials",
                                                                po::value<int>(&options.mutantTrials)->value_name("N"),
                                                                "re-test trials of each mutant (default 100)")(
        "photo-margin", po::value<double>(&options.photoMargin)->value_name("X"),
        "PHOTO: beats = better by more than this (default 0.005)")(
        "learn-margin", po::value<double>(&options.learnMargin)->value_name("X"),
        "LEARN: beats = better by more than this (default 0.1)")(
        "from-job", po::value<std::string>(&fromJob)->value_name("DIR"),
        "check over the evolved lower layers of the finished job DIR (instead of --experiment/--config)")(
        "stage", po::value<std::vector<int>>(&stages)->value_name("S")->composing(),
        "with --from-job: a stage index to check (repeatable; default every avoidance and learning stage)")(
        "write-markdown", po::value<std::string>(&writeMarkdown)->value_name("FILE"),
        "with --from-job: also write the Markdown report to FILE");
    po::variables_map vm;
    analyze::parseFlags(flags, argc, argv, vm, "task");
    if (vm.count("help")) {
        std::printf("%s\n", kTaskUsage);
        std::printf("%s",
                    [&] {
                        std::ostringstream o;
                        o << flags;
                        return o.str();
                    }()
                        .c_str());
        return 0;
    }
    if (!fromJob.empty()) {
        for (const char* other : {"experiment", "config", "world", "set", "evolved"})
            if (vm.count(other))
                throw common::Error("--from-job: the job's own experiment is checked; drop --" + std::string(other));
        study::EvolvedCheckOptions evolvedOptions;
        evolvedOptions.trials = options.trials;
        evolvedOptions.seed = options.seed;
        evolvedOptions.threads = options.threads;
        evolvedOptions.randomGenomes = options.randomGenomes;
        evolvedOptions.randomGenomeTrials = options.randomGenomeTrials;
        evolvedOptions.stages = stages;
        const study::EvolvedTaskCheck check = study::runEvolvedTaskCheck(fromJob, evolvedOptions);
        const std::string markdown = study::formatEvolvedTaskCheck(check);
        if (!writeJson.empty())
            storage::writeFileAtomic(writeJson, study::toJson(check).dump(2) + "\n", storage::PathOrigin::UserNamed);
        if (!writeMarkdown.empty()) storage::writeFileAtomic(writeMarkdown, markdown, storage::PathOrigin::UserNamed);
        if (vm.count("json"))
            std::printf("%s\n", study::toJson(check).dump(2).c_str());
        else
            std::printf("%s", markdown.c_str());
        return study::criteriaPass(check.criteria) ? 0 : 1;
    }
    if (!stages.empty()) throw common::Error("--stage: only with --from-job");
    if (!writeMarkdown.empty()) throw common::Error("--write-markdown: only with --from-job");
    options.validate();
    study::TaskCheckInput input;
    input.experiment = storage::resolveExperiment(source);
    for (const std::string& path : evolved) {
        try {
            input.evolved.push_back({storage::loadController(path), path});
        } catch (const common::Error& e) {
            throw common::Error("--evolved: " + std::string(e.what()));
        }
    }
    const study::TaskCheck check = study::runTaskCheck(input, options);
    if (!writeJson.empty())
        storage::writeFileAtomic(writeJson, study::toJson(check).dump(2) + "\n", storage::PathOrigin::UserNamed);
    if (vm.count("json"))
        std::printf("%s\n", study::toJson(check).dump(2).c_str());
    else
        std::printf("%s", study::formatTaskCheck(check).c_str());
    return study::criteriaPass(check.criteria) ? 0 : 1;
}

}  // namespace analyze

namespace analyze {

int referenceSearchCommand(int argc, const char* const* argv)
{
    storage::ExperimentSource source;
    int obstacles = 10;
    int trials = 100;
    std::uint64_t seed = 777;
    int threads = 1;
    std::string writeLayers;
    po::options_description flags("analyze reference-search");
    flags.add_options()("help,h", "this text")("experiment", po::value<std::string>(&source.preset)->value_name("NAME"),
                                               "a compiled-in preset whose world is used")(
        "config", po::value<std::string>(&source.file)->value_name("FILE"),
        "an experiment file")("world", po::value<std::string>(&source.world)->value_name("NAME|FILE"),
                              "a world profile NAME or FILE that replaces the experiment's world")(
        "set", po::value<std::vector<std::string>>(&source.settings)->value_name("KEY.PATH=VALUE")->composing(),
        "KEY.PATH=VALUE (repeatable)")("obstacles", po::value<int>(&obstacles)->value_name("N"),
                                       "obstacles of the PHOTO task (default 10)")(
        "trials", po::value<int>(&trials)->value_name("N"), "trials per candidate (default 100)")(
        "seed", cli::seedValue("--seed", &seed), "seed of the trials (default 777, kept apart from 2026)")(
        "threads", po::value<int>(&threads)->value_name("N"), "worker threads (default 1)")(
        "write-layers", po::value<std::string>(&writeLayers)->value_name("DIR"),
        "instead of searching, write the reference layers as layer files into DIR (assets/layers/reference-*.json)");
    po::variables_map vm;
    analyze::parseFlags(flags, argc, argv, vm, "reference-search");
    if (!writeLayers.empty()) {
        for (const auto& [name, layer] : study::referenceLayerFiles()) {
            storage::saveLayer(writeLayers + "/" + name, layer);
            std::printf("%s/%s\n", writeLayers.c_str(), name.c_str());
        }
        return 0;
    }
    if (vm.count("help")) {
        std::ostringstream o;
        o << flags;
        std::printf("%s", o.str().c_str());
        return 0;
    }
    if (trials < 5 || trials > 1000000)
        throw common::Error("--trials " + std::to_string(trials) + ": expected 5..1000000");
    if (obstacles < 0 || obstacles > 1000)
        throw common::Error("--obstacles " + std::to_string(obstacles) + ": expected 0..1000");
    if (threads < 1 || threads > 1024)
        throw common::Error("--threads " + std::to_string(threads) + ": expected 1..1024");
    const evolution::ExperimentConfig experiment = storage::resolveExperiment(source);
    std::printf("%s", study::referenceSearch(experiment, obstacles, trials, seed, threads).c_str());
    return 0;
}

}  // namespace analyze
