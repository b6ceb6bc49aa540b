// cluster/mpi_evaluator.h: an Evaluator that splits each batch over the ranks of an MPI job.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cluster/mpi_session.h"
#include "evolution/evaluator.h"

namespace cluster {

/// What one batch cost on the network, counted by rank 0 as payload bytes (a broadcast counts once per
/// receiving rank, whatever tree the MPI library uses).
struct BatchTraffic {
    int genomes = 0;
    int trials = 0;
    std::int64_t bytesOut = 0;       ///< rank 0 to the other ranks: header, trial seeds, genome counts and genomes
    std::int64_t bytesBack = 0;      ///< the other ranks to rank 0: status words and trial results
    std::int64_t settingsBytes = 0;  ///< rank 0 to the other ranks, only when the settings (layout, world,
                                     ///< task...) differ from the last batch's: at a stage's start and retests
};

/// Rank 0's side: each batch is cut into blocks (cluster::blockOf), one per rank; rank 0 scores its own
/// block on its own thread pool while the others score theirs, then the trial results come back and each
/// genome's fitness is aggregated here, exactly as the serial evaluator does. The other ranks must be in
/// serveEvaluations for the evaluator's whole life. Call from the thread that made the session.
class MpiEvaluator final : public evolution::Evaluator {
public:
    /// `threads` (>= 1) for this rank's pool. Collective with serveEvaluations (learns the others' threads).
    MpiEvaluator(const MpiSession& session, int threads);
    /// Calls stop() if it was not called.
    ~MpiEvaluator() override;

    /// Throws common::Error "rank K: ..." if another rank failed on its block, or rank 0's own error.
    void evaluate(const evolution::EvaluationBatch& batch, std::vector<evolution::Evaluation>& out) override;
    /// Threads over all ranks.
    int concurrency() const override { return m_totalThreads; }

    /// Lets the other ranks leave serveEvaluations. Idempotent.
    void stop();
    /// One entry per batch evaluated so far.
    const std::vector<BatchTraffic>& traffic() const { return m_traffic; }

private:
    const MpiSession& m_session;
    std::unique_ptr<evolution::Evaluator> m_local;
    int m_totalThreads = 1;
    bool m_stopped = false;
    std::string m_lastSettings;
    std::vector<BatchTraffic> m_traffic;
};

/// Ranks other than 0: scores rank 0's blocks on `threads` threads until MpiEvaluator::stop. An error on
/// a block is sent to rank 0 (which throws it). `killAfterBatches` > 0 is a test hook: the process kills
/// itself (SIGKILL) after receiving that many batches, as a crashed node would.
void serveEvaluations(const MpiSession& session, int threads, int killAfterBatches = 0);

/// One line per batch shape (genomes x trials), generations first: mean bytes out and back per batch, and
/// the settings sent on top, for the end-of-job log.
std::string trafficSummary(const std::vector<BatchTraffic>& traffic);

}  // namespace cluster
