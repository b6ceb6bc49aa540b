// apps/evolve/main.cpp: `evolve` parses flags, resolves the experiment, and runs the job into its folder.
// Started by mpirun/srun (and built with LE_WITH_MPI) it runs the job over the MPI ranks (mpi_main.cpp).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "cli/command_line.h"
#include "cli/stop_signals.h"
#include "cli/version.h"
#include "commands.h"
#include "common/error.h"
#include "console_progress.h"
#include "options.h"
#include "storage/job.h"
#include "study/child_process.h"
#include "study/task_check.h"

#ifdef LE_WITH_MPI
#include "cluster/mpi_session.h"
#include "mpi_main.h"
#endif

namespace {

// The signal that asked the job to stop (SIGINT, SIGTERM), 0 if none. The app's one piece of static mutable
// state: a signal handler can reach nothing else. The job polls it between generations.
std::atomic<int> g_stopSignal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free atomic");

extern "C" void onStopSignal(int signal)
{
    int none = 0;
    if (!g_stopSignal.compare_exchange_strong(none, signal)) {
        // A second signal: stop at once, as without the handler (a temporary left behind is removed by --resume).
        ::signal(signal, SIG_DFL);
        ::raise(signal);
        return;
    }
    static const char text[] =
        "evolve: stopping after the generation in progress (send the signal again to stop at once)\n";
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, text, sizeof text - 1);
}

// Killed mid-write a job would leave `<file>.tmp.<pid>` behind, so SIGINT and SIGTERM only ask the job to stop
// after the generation in progress. A signal the caller ignores (`nohup`, a background job of a script) stays ignored.
void handleStopSignals() { cli::handleStopSignals(onStopSignal); }

// Several tasks of one launch that cannot talk to each other would be independent jobs writing one folder:
// `srun -n N evolve` without an MPI plugin, or `mpirun evolve` built without MPI.
void refuseUnconnectedTasks()
{
#ifdef LE_WITH_MPI
    if (cluster::launchedByMpi()) return;
    const char* const variables[] = {"SLURM_STEP_NUM_TASKS"};
    const char* const advice = "without MPI: use srun --mpi=pmix (see srun --mpi=list), or one task";
#else
    const char* const variables[] = {"SLURM_STEP_NUM_TASKS", "OMPI_COMM_WORLD_SIZE", "PMI_SIZE"};
    const char* const advice = "but this evolve was built without MPI (LE_WITH_MPI=OFF): use one task";
#endif
    for (const char* variable : variables) {
        const char* tasks = std::getenv(variable);
        if (tasks != nullptr && std::atoi(tasks) > 1)
            throw common::Error(std::string("started as one of ") + tasks + " tasks (" + variable + ") " + advice);
    }
}

// One process: runs (or continues) every run of the job, then the summary. Returns the exit status.
int runHere(const evolve::Options& options)
{
    if (options.check) {
        // [C] The check informs, it does not gate: a world that fails the criteria is still a valid (labelled)
        // experiment, so only --check-only stops; it prints to stdout before anything is written.
        study::TaskCheckInput input;
        input.experiment = evolve::resolveExperiment(options).experiment;
        study::TaskCheckOptions check;
        check.trials = options.checkTrials;
        // The samples that are prefixes of the trials shrink with them (defaults at 500 trials).
        check.randomGenomeTrials = std::min(check.randomGenomeTrials, check.trials);
        check.evolvabilityTrials = std::min(check.evolvabilityTrials, check.trials);
        // So does the placement count: 10^5 layouts (criterion d's size) at 500 trials, 200 per trial below.
        check.placementLayouts = std::min(check.placementLayouts, 200 * check.trials);
        check.threads = options.threads;
        const study::TaskCheck result = study::runTaskCheck(input, check);
        std::printf("%s", study::formatTaskCheck(result).c_str());
        std::fflush(stdout);
        if (options.checkOnly) return study::criteriaPass(result.criteria) ? 0 : 1;
    }
    handleStopSignals();  // from the first write on (the check before writes nothing)
    std::optional<evolve::PreparedJob> job = evolve::prepareJob(options, options.threads, 1);
    if (!job) return g_stopSignal.load() == 0 ? 0 : 128 + g_stopSignal.load();  // --dry-run
    std::vector<evolution::RunState>& states = job->states;
    evolve::ConsoleProgress progress(job->experiment, states, evolve::progressMode(options), stderr);
    storage::JobOptions run;
    run.threads = options.threads;
    run.stopAfterGenerations = options.stopAfterGenerations;
    run.progress = &progress;
    run.stopRequest = &g_stopSignal;
    const bool complete = storage::runJob(job->experiment, job->dir, states, run);
    progress.finish();
    if (const int signal = g_stopSignal.load(); signal != 0 && !complete) {
        std::fprintf(stderr, "evolve: interrupted: continue with `evolve --resume %s`\n",
                     study::shellWord(job->dir).c_str());
        return 128 + signal;  // the shell's status for a process ended by the signal
    }
    return evolve::finishJob(options, *job, states, complete, progress, &g_stopSignal);
}

int mainBody(int argc, char** argv)
{
#ifdef LE_WITH_MPI
    if (cluster::launchedByMpi()) return evolve::mpiMain(argc, argv);
#endif
    try {
        refuseUnconnectedTasks();
        const evolve::Options options = evolve::parseOptions(argc, argv);
        if (options.help) {
            std::printf("%s", options.usage.c_str());
            return 0;
        }
        if (options.version) {
            std::printf("%s", cli::versionText("evolve").c_str());
            return 0;
        }
        if (options.list) {
            std::printf("%s", evolve::presetList().c_str());
            return 0;
        }
        return runHere(options);
    } catch (const std::exception& e) {
        evolve::printError(e);
    }
    return 2;
}

}  // namespace

int main(int argc, char** argv) { return cli::withStandardOutputChecked("evolve", mainBody(argc, argv)); }
