// evolution/evaluator.h: evaluating a population on shared trials, serially or on a thread pool.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "controller/layered_controller.h"
#include "evolution/task.h"

namespace evolution {

/// One genome's evaluation: its fitness and the trials behind it.
struct Evaluation {
    double fitness = 0.0;             ///< aggregated; NaN if any trial was not finite
    std::vector<TrialResult> trials;  ///< one per trial seed, in order
};

/// A batch: genomes to score, all on the same trial seeds.
struct EvaluationBatch {
    const controller::ControllerLayout* layout = nullptr;
    const std::vector<controller::ControllerGenome>* genomes = nullptr;
    controller::PlasticityConfig plasticity;
    TrialContext context;
    std::vector<std::uint64_t> trialSeeds;
    Aggregation aggregation = Aggregation::Min;
    std::vector<bool> lesioned;  ///< per layer, usually empty
};

/// Scores batches. Every implementation gives bit-identical results: a result depends only on
/// (genome, context, trial seed), never on which thread or process computed it.
class Evaluator {
public:
    virtual ~Evaluator() = default;
    /// Fills `out` with one Evaluation per genome, in order.
    virtual void evaluate(const EvaluationBatch& batch, std::vector<Evaluation>& out) = 0;
    /// Worker count, for logs.
    virtual int concurrency() const = 0;
};

/// Evaluates one genome on every trial of the batch (what every evaluator does per work item).
Evaluation evaluateGenome(const EvaluationBatch& batch, int genomeIndex);

/// Runs everything on the calling thread.
std::unique_ptr<Evaluator> makeSerialEvaluator();
/// A pool of `threads` workers (>= 1) that split the (genome, trial) pairs of a batch.
std::unique_ptr<Evaluator> makeThreadPoolEvaluator(int threads);

}  // namespace evolution
