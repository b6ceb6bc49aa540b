// study/study_runner.h: running a study's jobs (study/study_conditions.h) side by side, each a normal job folder
// written by `evolve` itself (a child process per job), resumable as a whole like each job is.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "study/study_conditions.h"

namespace study {

/// What one job costs, from its experiment as `evolve --dry-run` resolves it.
struct JobCost {
    int runs = 0;
    std::int64_t generations = 0;  ///< every stage's, every run's (a stop rule may end a stage sooner)
    std::int64_t trials = 0;       ///< robot trials: evaluations and re-tests
    std::int64_t steps = 0;        ///< robot control steps of those trials
};

/// A job with its cost.
struct ResolvedJob {
    StudyJob job;
    JobCost cost;
};

/// Resolves every job's experiment through `evolve EVOLVE_FLAGS --dry-run` (the code a job runs with), before
/// anything is written. A job evolve refuses throws common::Error "SOURCE: job "LABEL": <evolve's message>".
std::vector<ResolvedJob> resolveJobs(const Study& study, const std::string& evolve, const std::string& source);

/// Where a job's folder stands.
enum class JobState {
    NotStarted,
    Started,
    Complete
};
JobState jobState(const std::string& folder);
/// Generations written so far in the job folder (rows of its runs' generations.csv).
std::int64_t generationsDone(const std::string& folder, int runs);

/// How fast robot steps go on this machine, per thread, and where the figure comes from.
struct StepRate {
    double stepsPerSecond = 0.0;
    std::string origin;  ///< "measured: ..." or "bench figure: ..."
};
/// Measured from the generations the study's folders already hold (their seconds column), else the bench figure.
StepRate stepRate(const std::vector<ResolvedJob>& jobs, const std::string& dir);

/// `study run --dry-run`: one line per job (label, folder, experiment, sets, runs, generations, steps), then the
/// total cost and the time estimate at `parallel` jobs of `threadsPerJob` threads.
std::string dryRunText(const Study& study, const std::vector<ResolvedJob>& jobs, const std::string& dir, int parallel,
                       int threadsPerJob);

/// `study status DIR`: each job's state and progress, and the totals.
std::string statusText(const Study& study, const std::string& dir);

enum class StudyProgress {
    Terminal,
    Lines,
    Quiet
};

struct StudyRunOptions {
    std::string dir;     ///< the study folder
    std::string evolve;  ///< the evolve binary
    int parallel = 1;    ///< jobs side by side
    int threadsPerJob = 1;
    std::vector<std::string> runFlags;  ///< evolve --no-plot, --no-report for every job (Study::runFlags)
    int rank = 0;                       ///< under mpirun/srun: this task's share of the jobs (its rank of `ranks`)
    int ranks = 1;
    StudyProgress progress = StudyProgress::Lines;
    std::FILE* out = stderr;
    const std::atomic<int>* stopRequest = nullptr;
};

/// The jobs rank `rank` of `ranks` runs: the costliest first to the least loaded rank, a job that forks another on
/// its source's rank. Indices into `jobs`, in plan order.
std::vector<std::size_t> jobsOfRank(const std::vector<ResolvedJob>& jobs, int rank, int ranks);

/// Runs (or continues) this rank's jobs: a complete job is kept, a started one resumed (evolve --resume), a new one
/// started; at most `parallel` at a time, a fork only once its source is complete. Returns 0 when all are complete,
/// 1 if a job failed (its log named), 128 + signal when stopped by the stop request (every job left resumable).
int runStudy(const std::vector<ResolvedJob>& jobs, const StudyRunOptions& options);

/// The environment variables mpirun and srun give a task, which a job's evolve must not see (it would take
/// itself for one rank of a job): removed from this process's environment.
void forgetLauncherEnvironment();

}  // namespace study
