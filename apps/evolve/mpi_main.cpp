// apps/evolve/mpi_main.cpp: the MPI entry point of evolve (see mpi_main.h and docs/MPI.md).
#include "mpi_main.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <thread>

#include "cli/version.h"
#include "cluster/distributed_job.h"
#include "cluster/mpi_session.h"
#include "commands.h"
#include "console_progress.h"
#include "options.h"
#include "storage/job.h"
#include "study/child_process.h"

namespace evolve {

namespace {

// Rank 0: the whole job, with the other ranks in cluster::serveJob.
int coordinate(const cluster::MpiSession& session, const Options& options, const cluster::RankOptions& rankOptions)
{
    cluster::Coordinator coordinator(session, cluster::parseDistribution(options.distribute), rankOptions);
    try {
        std::optional<PreparedJob> job = prepareJob(options, rankOptions.threads, session.size());
        if (!job) {
            coordinator.cancel(0);
            return 0;
        }
        std::vector<evolution::RunState>& states = job->states;
        // Under Slurm (scancel, --time, a lost node) the way back is srun or the batch script, not mpirun.
        const std::string launcher = std::getenv("SLURM_JOB_ID") != nullptr ? "srun --mpi=pmix" : "mpirun";
        cluster::sayOnTermination(
            "\nevolve: the MPI job is being ended from outside (a rank died, or the job was cancelled);\n"
            "evolve: every run's checkpoint is its last finished generation: continue with\n"
            "evolve:   " +
            launcher + " ... evolve --resume " + study::shellWord(job->dir) + "\n");
        const std::vector<int> own = coordinator.plan(job->experiment, job->dir, states);
        std::vector<evolution::RunState> shown;  // the progress block shows the runs rank 0 takes part in
        for (int i : own) shown.push_back(states[static_cast<std::size_t>(i)]);
        if (!options.quiet) {
            const bool runs = coordinator.distribution() == cluster::Distribution::Runs;
            std::fprintf(stderr, "evolve: %d MPI ranks x %d threads, %s%s\n", session.size(), rankOptions.threads,
                         runs ? "whole runs per rank (--distribute runs)"
                              : "each generation over all ranks (--distribute genomes)",
                         runs ? "; progress of rank 0's runs" : "");
        }
        ConsoleProgress progress(job->experiment, shown, progressMode(options), stderr);
        const bool complete = coordinator.run(states, &progress);
        progress.finish();
        const int status = finishJob(options, *job, states, complete, progress);
        const std::string traffic = cluster::trafficSummary(coordinator.traffic());
        if (!options.quiet && !traffic.empty())
            std::fprintf(stderr, "evolve: MPI traffic of rank 0:\n%s", traffic.c_str());
        coordinator.finish(status);
        return status;
    } catch (const std::exception& e) {
        printError(e);
        std::fflush(stderr);
        coordinator.fail(2);
        return 2;
    }
}

}  // namespace

int mpiMain(int argc, char** argv)
{
    const cluster::MpiSession session(argc, argv);
    const bool root = session.rank() == 0;
    Options options;
    try {
        options = parseOptions(argc, argv);  // the same argv on every rank: the same outcome, no messages needed
    } catch (const std::exception& e) {
        if (root) printError(e);
        return 2;
    }
    if (options.help || options.version || options.list) {
        if (root)
            std::printf("%s",
                        options.help          ? options.usage.c_str()
                            : options.version ? cli::versionText("evolve").c_str()
                                              : presetList().c_str());
        return 0;
    }
    if (options.check) {
        // The task check runs on one process; under MPI it would be run once per rank.
        if (root)
            std::fprintf(stderr, "evolve: --check and --check-only run without mpirun/srun (or use analyze task)\n");
        return 2;
    }
    const std::string mismatch = session.disagreement(
        cluster::buildFingerprint(std::string("evolve ") + cli::programVersion() + " " + cli::gitCommit()));
    if (!mismatch.empty()) {
        if (root) std::fprintf(stderr, "evolve: every MPI rank must run the same build: %s\n", mismatch.c_str());
        return 2;
    }
    cluster::RankOptions rankOptions;
    const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    rankOptions.threads = options.threadsGiven ? options.threads : std::max(1, cores / session.localSize());
    rankOptions.stopAfterGenerations = options.stopAfterGenerations;
    rankOptions.killRank = options.killRank;
    rankOptions.killAfterBatches = options.killAfterBatches;
    return root ? coordinate(session, options, rankOptions) : cluster::serveJob(session, rankOptions);
}

}  // namespace evolve
