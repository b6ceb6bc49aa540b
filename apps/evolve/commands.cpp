// apps/evolve/commands.cpp: preparing and finishing a job (see commands.h).
#include "commands.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include <boost/program_options/errors.hpp>

#include "cli/command_line.h"
#include "cli/version.h"
#include "common/error.h"
#include "report/page.h"
#include "storage/experiment_file.h"
#include "storage/job.h"
#include "storage/json_text.h"
#include "storage/manifest.h"
#include "storage/summary_file.h"
#include "study/child_process.h"
#include "study/fitness_plot.h"

namespace evolve {

namespace {

// The runs a --fork-from job starts from, read and checked before its folder exists: a refused fork leaves nothing.
std::vector<evolution::RunState> forkedStates(const Options& options, const evolution::ExperimentConfig& target)
{
    const storage::Manifest source = storage::loadManifest(options.forkFrom);
    const evolution::ExperimentConfig sourceExperiment = storage::recordedExperimentFromJson(
        source.experiment, (std::filesystem::path(options.forkFrom) / "manifest.json").string() + ": experiment");
    if (source.endTime.empty()) throw common::Error("--fork-from " + options.forkFrom + ": the job has not finished");
    const int shared = storage::sharedStages(sourceExperiment, target);
    const int stages = options.forkStages.value_or(std::min(shared, static_cast<int>(target.stages.size()) - 1));
    return storage::forkStates(sourceExperiment, options.forkFrom, target, stages);
}

std::optional<PreparedJob> prepareNewJob(const Options& options, int threads, int ranks)
{
    const ResolvedExperiment resolved = resolveExperiment(options);
    if (options.dryRun) {
        std::printf("%s", storage::dumpReadable(storage::toJson(resolved.experiment)).c_str());
        return std::nullopt;
    }
    // Whatever can refuse the job is checked before its folder exists: a world without room for a task's
    // obstacles, lights or robot (a trial placement of each task), a fork that cannot be made.
    evolution::checkPlacements(resolved.experiment);
    std::vector<evolution::RunState> forked;
    if (!options.forkFrom.empty()) forked = forkedStates(options, resolved.experiment);

    const auto now = std::chrono::system_clock::now();
    PreparedJob job;
    job.dir = options.out.empty() ? storage::defaultOutputFolder(resolved.experiment.name, now) : options.out;
    if (!options.forkFrom.empty()) storage::checkForkTarget(options.forkFrom, job.dir);  // before anything is removed
    job.lock = storage::prepareOutputFolder(job.dir, options.force);
    if (options.out.empty() && !options.quiet) std::fprintf(stderr, "evolve: writing to %s\n", job.dir.c_str());

    storage::Manifest& manifest = job.manifest;
    manifest.experiment = storage::toJson(resolved.experiment);
    manifest.baseLayers = resolved.baseLayers;
    for (int r = 0; r < resolved.experiment.runs; ++r)
        manifest.runSeeds.push_back(evolution::runSeed(resolved.experiment.seed, r));
    manifest.version = cli::programVersion();
    manifest.gitCommit = cli::gitCommit();
    manifest.startTime = storage::utcTimestamp(now);
    manifest.threads = threads;
    manifest.ranks = ranks;
    manifest.commandLine = options.commandLine;
    storage::saveManifest(job.dir, manifest);
    // The source job's runs, after the stages the two experiments share, become this job's checkpoints. Killed
    // before they are all written, the job resumes by running those stages again: bit for bit the same runs.
    if (!options.forkFrom.empty()) storage::writeForkedRuns(resolved.experiment, forked, options.forkFrom, job.dir);
    job.experiment = resolved.experiment;
    job.baseLayers = resolved.baseLayers;
    job.states = storage::loadOrStartRuns(job.experiment, job.baseLayers, job.dir);
    return job;
}

PreparedJob prepareResumedJob(const Options& options, int threads, int ranks)
{
    PreparedJob job;
    job.dir = options.resume;
    if (!std::filesystem::is_directory(job.dir)) throw common::Error("--resume " + job.dir + ": no such folder");
    storage::checkResumable(job.dir);
    storage::loadManifest(job.dir);  // a job's folder: only then is anything written into it
    job.lock = storage::FolderLock(job.dir, "--resume " + job.dir);
    job.manifest = storage::loadManifest(job.dir);  // again, under the lock: the last job may have just ended
    // A job killed mid-write leaves its temporary behind; the file it was replacing is intact.
    storage::removeStaleTemporaries(job.dir);
    const std::string source = (std::filesystem::path(job.dir) / "manifest.json").string() + ": experiment";
    job.experiment = storage::recordedExperimentFromJson(job.manifest.experiment, source);
    storage::checkBaseLayers(job.experiment, job.manifest.baseLayers);
    job.baseLayers = job.manifest.baseLayers;
    job.states = storage::loadOrStartRuns(job.experiment, job.baseLayers, job.dir);
    // Recorded only once every checkpoint has been accepted: a refused resume leaves the manifest as it was.
    nlohmann::json resume{{"time", storage::utcTimestamp(std::chrono::system_clock::now())},
                          {"threads", threads},
                          {"commandLine", options.commandLine}};
    if (ranks > 1) resume["ranks"] = ranks;
    job.manifest.resumes.push_back(resume);
    storage::saveManifest(job.dir, job.manifest);
    return job;
}

}  // namespace

std::optional<PreparedJob> prepareJob(const Options& options, int threads, int ranks)
{
    return options.resume.empty() ? prepareNewJob(options, threads, ranks) : prepareResumedJob(options, threads, ranks);
}

ProgressMode progressMode(const Options& options)
{
    return options.quiet ? ProgressMode::Quiet : isatty(fileno(stderr)) ? ProgressMode::Terminal : ProgressMode::Lines;
}

int finishJob(const Options& options, PreparedJob& job, const std::vector<evolution::RunState>& states, bool complete,
              const ConsoleProgress& progress, const std::atomic<int>* stopRequest)
{
    if (!complete) {
        std::fprintf(stderr,
                     "evolve: stopped after %d generations (--stop-after-generations); continue with --resume %s\n",
                     options.stopAfterGenerations, study::shellWord(job.dir).c_str());
        return 3;
    }
    storage::writeSummary(job.dir, job.experiment, states);
    job.manifest.endTime = storage::utcTimestamp(std::chrono::system_clock::now());
    storage::saveManifest(job.dir, job.manifest);
    std::printf("%s", storage::summaryText(job.experiment, states).c_str());
    if (progress.nonFiniteCount() > 0)
        std::printf("warning: %d non-finite fitness values (see the warnings above and the non_finite column)\n",
                    progress.nonFiniteCount());
    // The job is complete either way; figures that failed (gnuplot's exit, a figure cut short by a full disk)
    // are reported and make the exit status 2, after the report is written.
    int status = 0;
    if (!options.noPlot) {
        // A gnuplot left by a job killed in this phase died with it (study/child_process.h), but may have written
        // a temporary after the resume's sweep: this job holds the lock and nothing of it writes now, so sweep again.
        storage::removeStaleTemporaries(job.dir);
        study::PlotOptions plotting;
        plotting.stopRequest = stopRequest;
        const study::PlotResult plot = study::plotFitness(job.dir, plotting);
        if (plot.interrupted) {
            // As during a generation: the job is complete, the figures and the report are not; a resume draws them.
            std::fprintf(stderr, "evolve: interrupted: continue with `evolve --resume %s`\n",
                         study::shellWord(job.dir).c_str());
            return 128 + plot.signal;
        }
        if (plot.failed) {
            std::fprintf(stderr, "evolve: %s\n", plot.message.c_str());
            status = 2;
        } else {
            std::printf("%s\n", plot.message.c_str());
        }
    }
    if (!options.noReport) {
        report::ReportOptions page;
        page.program = std::string("evolve ") + cli::programVersion();
        page.threads = std::max(1, job.manifest.threads);
        const std::string path = (std::filesystem::path(job.dir) / "report.html").string();
        std::vector<std::string> leftOut;
        const std::size_t bytes = report::writeReport({job.dir}, path, page, storage::PathOrigin::JobFolder, &leftOut);
        for (const std::string& why : leftOut) std::fprintf(stderr, "evolve: report: %s\n", why.c_str());
        std::printf("report: %s (%.2f MB; open it in any browser, it needs no network)\n", path.c_str(),
                    static_cast<double>(bytes) / 1e6);
    }
    std::printf("results: %s\n", job.dir.c_str());
    return status;
}

void printError(const std::exception& error)
{
    if (dynamic_cast<const std::bad_alloc*>(&error))
        cli::outOfMemory("evolve");
    else if (dynamic_cast<const boost::program_options::error*>(&error))
        std::fprintf(stderr, "evolve: %s (see --help)\n", error.what());
    else
        std::fprintf(stderr, "evolve: %s\n", error.what());
}

}  // namespace evolve
