// apps/evolve/main.cpp: `evolve` parses flags, resolves the experiment, and runs the job into its folder.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>

#include <boost/program_options/errors.hpp>

#include "common/error.h"
#include "evolution/console_progress.h"
#include "evolution/fitness_plot.h"
#include "evolution/job.h"
#include "evolution/json_io.h"
#include "evolution/output_folder.h"
#include "options.h"
#include "version.h"

namespace {

// Runs (or continues) every run of the job in `dir`, then writes the summary, the manifest's end time and
// the figures. Returns the exit status.
int runJob(const evolve::Options& options, const std::string& dir, evolution::Manifest& manifest,
           const evolution::ExperimentConfig& experiment, const std::vector<evolution::BaseLayer>& baseLayers)
{
    std::vector<evolution::RunState> states = evolution::loadOrStartRuns(experiment, baseLayers, dir);
    const evolution::ProgressMode mode = options.quiet          ? evolution::ProgressMode::Quiet
                                         : isatty(fileno(stderr)) ? evolution::ProgressMode::Terminal
                                                                  : evolution::ProgressMode::Lines;
    evolution::ConsoleProgress progress(experiment, states, mode, stderr);
    evolution::JobOptions job;
    job.threads = options.threads;
    job.stopAfterGenerations = options.stopAfterGenerations;
    job.progress = &progress;
    const bool complete = evolution::runJob(experiment, baseLayers, dir, states, job);
    progress.finish();
    if (!complete) {
        std::fprintf(stderr, "evolve: stopped after %d generations (--stop-after-generations); continue with --resume %s\n",
                     options.stopAfterGenerations, dir.c_str());
        return 3;
    }
    evolution::writeSummary(dir, experiment, states);
    manifest.endTime = evolution::utcTimestamp(std::chrono::system_clock::now());
    evolution::saveManifest(dir, manifest);
    std::printf("%s", evolution::summaryText(experiment, states).c_str());
    if (progress.nonFiniteCount() > 0)
        std::printf("warning: %d non-finite fitness values (see the warnings above and the non_finite column)\n",
                    progress.nonFiniteCount());
    if (!options.noPlot) {
        const evolution::PlotResult plot = evolution::plotFitness(dir);
        std::printf("%s\n", plot.message.c_str());
    }
    std::printf("results: %s\n", dir.c_str());
    return 0;
}

int newJob(const evolve::Options& options)
{
    const evolve::ResolvedExperiment resolved = evolve::resolveExperiment(options);
    if (options.dryRun) {
        std::printf("%s", evolution::dumpReadable(evolution::toJson(resolved.experiment)).c_str());
        return 0;
    }
    const auto now = std::chrono::system_clock::now();
    const std::string dir = options.out.empty() ? evolution::defaultOutputFolder(resolved.experiment.name, now) : options.out;
    evolution::prepareOutputFolder(dir, options.force);
    if (options.out.empty() && !options.quiet) std::fprintf(stderr, "evolve: writing to %s\n", dir.c_str());

    evolution::Manifest manifest;
    manifest.experiment = evolution::toJson(resolved.experiment);
    manifest.baseLayers = resolved.baseLayers;
    for (int r = 0; r < resolved.experiment.runs; ++r) manifest.runSeeds.push_back(evolution::runSeed(resolved.experiment.seed, r));
    manifest.version = build_info::kProgramVersion;
    manifest.gitCommit = build_info::kGitCommit;
    manifest.startTime = evolution::utcTimestamp(now);
    manifest.threads = options.threads;
    manifest.commandLine = options.commandLine;
    evolution::saveManifest(dir, manifest);
    if (!options.forkFrom.empty()) {
        // The source job's runs, after the stages the two experiments share, become this job's checkpoints.
        const evolution::Manifest source = evolution::loadManifest(options.forkFrom);
        const evolution::ExperimentConfig sourceExperiment = evolution::experimentFromJson(
            source.experiment, (std::filesystem::path(options.forkFrom) / "manifest.json").string() + ": experiment");
        if (source.endTime.empty()) throw common::Error("--fork-from " + options.forkFrom + ": the job has not finished");
        const int shared = evolution::sharedStages(sourceExperiment, resolved.experiment);
        const int stages = options.forkStages.value_or(
            std::min(shared, static_cast<int>(resolved.experiment.stages.size()) - 1));
        evolution::forkRuns(sourceExperiment, options.forkFrom, resolved.experiment, stages, dir);
    }
    return runJob(options, dir, manifest, resolved.experiment, resolved.baseLayers);
}

int resumeJob(const evolve::Options& options)
{
    const std::string& dir = options.resume;
    if (!std::filesystem::is_directory(dir)) throw common::Error("--resume " + dir + ": no such folder");
    evolution::Manifest manifest = evolution::loadManifest(dir);
    const std::string source = (std::filesystem::path(dir) / "manifest.json").string() + ": experiment";
    const evolution::ExperimentConfig experiment = evolution::experimentFromJson(manifest.experiment, source);
    evolution::checkBaseLayers(experiment, manifest.baseLayers);
    manifest.resumes.push_back({{"time", evolution::utcTimestamp(std::chrono::system_clock::now())},
                                {"threads", options.threads},
                                {"commandLine", options.commandLine}});
    evolution::saveManifest(dir, manifest);
    return runJob(options, dir, manifest, experiment, manifest.baseLayers);
}

} // namespace

int main(int argc, char** argv)
{
    try {
        const evolve::Options options = evolve::parseOptions(argc, argv);
        if (options.help) {
            std::printf("%s", options.usage.c_str());
            return 0;
        }
        if (options.list) {
            std::printf("%s", evolve::presetList().c_str());
            return 0;
        }
        return options.resume.empty() ? newJob(options) : resumeJob(options);
    } catch (const common::Error& e) {
        std::fprintf(stderr, "evolve: %s\n", e.what());
    } catch (const boost::program_options::error& e) {
        std::fprintf(stderr, "evolve: %s (see --help)\n", e.what());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "evolve: %s\n", e.what());
    }
    return 2;
}
