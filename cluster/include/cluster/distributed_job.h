// cluster/distributed_job.h: an evolve job over the ranks of an MPI job, run-level or genome-level.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cluster/mpi_evaluator.h"
#include "cluster/mpi_session.h"
#include "cluster/partition.h"
#include "evolution/experiment.h"
#include "evolution/run.h"

namespace cluster {

/// What every rank applies to its own part.
struct RankOptions {
    int threads = 1;               ///< worker threads per rank, >= 1
    int stopAfterGenerations = 0;  ///< test hook (evolve --stop-after-generations), counted per rank; 0: never
    int killRank = -1;             ///< test hook: this rank (> 0) kills itself in Genomes mode ...
    int killAfterBatches = 0;      ///< ... after receiving this many batches
};

/// Rank 0's side. Every other rank must be in serveJob. Call everything from the thread that made the session.
class Coordinator {
public:
    Coordinator(const MpiSession& session, Distribution requested, RankOptions options);
    ~Coordinator();

    /// There is no job (a setup error, --help, --dry-run): the other ranks leave serveJob with `status`.
    void cancel(int status);
    /// Decides the distribution (chooseDistribution over the unfinished runs) and tells every rank its part;
    /// in Runs mode each rank receives its runs' states. Returns the indices into `states` rank 0 runs (all
    /// of them in Genomes mode), e.g. for a progress reporter.
    std::vector<int> plan(const evolution::ExperimentConfig& recorded, const std::string& dir,
                          const std::vector<evolution::RunState>& states);
    Distribution distribution() const { return m_distribution; }

    /// Runs the job planned for `states` (the vector given to plan). Runs mode: rank 0 runs its runs, then
    /// takes the others' final states into `states`. Genomes mode: every run on an MpiEvaluator. Returns true
    /// if every run finished (false: stopped by the test hook). `progress` may be null.
    bool run(std::vector<evolution::RunState>& states, evolution::Reporter* progress);
    /// Ends the job normally: the other ranks leave serveJob with `status`.
    void finish(int status);
    /// After an error on rank 0 (already printed): Genomes mode stops the other ranks cleanly, which leave with
    /// `status`; in Runs mode the others are busy with runs of their own, so the job is aborted (MPI_Abort).
    void fail(int status);

    /// The batches' traffic (Genomes mode; empty otherwise).
    std::vector<BatchTraffic> traffic() const;

private:
    const MpiSession& m_session;
    Distribution m_requested;
    RankOptions m_options;
    Distribution m_distribution = Distribution::Auto;
    enum class Phase {
        Start,
        Planned,
        Ended
    } m_phase = Phase::Start;
    const evolution::ExperimentConfig* m_recorded = nullptr;
    std::string m_dir;
    std::vector<int> m_own;
    std::unique_ptr<MpiEvaluator> m_evaluator;
    std::vector<BatchTraffic> m_traffic;
};

/// Ranks other than 0: waits for rank 0's plan, does this rank's part (serves batches, or runs its runs and
/// sends their final states back) and returns the exit status rank 0 decided. An error of its own is printed
/// ("evolve: rank K: ...") and aborts the job.
int serveJob(const MpiSession& session, const RankOptions& options);

}  // namespace cluster
