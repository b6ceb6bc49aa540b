// evolution/run.h: one run of an experiment: its stages, generation by generation, resumable.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "controller/layered_controller.h"
#include "evolution/evaluator.h"
#include "evolution/experiment.h"
#include "evolution/stage_plan.h"
#include "evolution/trial_score.h"

namespace evolution {

/// A re-test's outcome: its name and the best's score on the re-test's trials (only full groups of 5 count).
struct RetestResult : TrialScore {
    std::string name;
};

/// A re-test of a generation's rank-1 genome (ExperimentConfig::retestAt): the final re-test's score and trials.
struct GenerationRetest {
    RetestResult result;
    double worstTrial = 0.0;  ///< the lowest trial fitness (NaN if a trial is not finite or there is none)
};

/// Statistics of one evaluated generation (a row of generations.csv). The run state does not keep them: each
/// is handed to the reporters once (Reporter::onGenerationEnd), so a generation costs the same at any age.
struct GenerationStats {
    int run = 0;
    int stage = 0;
    int generation = 0;
    double best = 0.0;
    double mean = 0.0;
    double median = 0.0;
    double worst = 0.0;
    double bestMeanDistance = 0.0;  ///< the best genome's raw figures, averaged over its trials
    double bestRightTouches = 0.0;
    double bestWrongTouches = 0.0;
    double bestCollisions = 0.0;
    int nonFinite = 0;                    ///< genomes whose fitness was not finite (excluded from the stats)
    std::vector<double> meanConnections;  ///< per connection layer, mean size over the population
    std::int64_t evaluations = 0;         ///< trials run so far in this run (cumulative; census trials not counted)
    double seconds = 0.0;                 ///< wall time of this generation
    /// The census of a stage that evolves layers over frozen ones (see LayerCensus), when a reporter asks for it
    /// (Reporter::wantsLayerCensus); -1 / NaN: not measured (no reporter asked, or the stage is not such a stage).
    int absentEquivalent = -1;  ///< genomes whose every trial equals the frozen layers alone (new layers lesioned)
    double newLayerDriveShare = std::numeric_limits<double>::quiet_NaN();  ///< share of steps a new layer drives
    int touchNothing = -1;  ///< learning stages: genomes with no touch (right or wrong) in any of their trials
    /// The rank-1 genome's re-tests at this generation (ExperimentConfig::retestAt lists it), in the stage's order.
    std::vector<GenerationRetest> retests;
};

/// The result of a finished stage.
struct StageResult {
    int stage = 0;
    controller::ControllerGenome best;  ///< rank 1 of the last generation
    double bestFitness = 0.0;
    double finalMean = 0.0;
    std::vector<TrialResult> bestTrials;  ///< the best genome's trials in the last generation
    std::vector<std::uint64_t> bestTrialSeeds;
    int generations = 0;  ///< generations actually run (a stop rule may end it early)
    std::vector<RetestResult> retests;
};

/// Everything needed to continue a run exactly: the checkpoint's content. Its size does not grow with the
/// generations run (population, the current stage's best, one result per finished stage).
struct RunState {
    int run = 0;
    std::uint64_t seed = 0;  ///< this run's seed
    int stage = 0;           ///< stage in progress (== stages.size() when finished)
    int generation = 0;      ///< next generation to evaluate in `stage`
    int stopStreak = 0;      ///< generations in a row meeting the stop rule
    std::int64_t evaluations = 0;
    std::vector<controller::ControllerGenome> population;  ///< to be evaluated next (empty: stage not started)
    std::optional<StageResult> current;  ///< best of the latest evaluated generation of the current stage
    std::vector<StageResult> finished;   ///< one per finished stage
    /// Generations evaluated so far over all stages, so the rows of generations.csv: the sum of the finished
    /// stages' `generations` plus `generation`.
    std::int64_t completedGenerations = 0;

    bool done(const ExperimentConfig& experiment) const { return stage >= static_cast<int>(experiment.stages.size()); }
};

/// Observes a run; CSV logs, progress lines and checkpoints are reporters.
class Reporter {
public:
    virtual ~Reporter() = default;
    virtual void onGenerationStart(const RunState& state) { (void)state; }
    /// After evaluation, before breeding. `evaluations` are in population order.
    virtual void onEvaluated(const RunState& state, const std::vector<Evaluation>& evaluations)
    {
        (void)state;
        (void)evaluations;
    }
    /// After breeding: `state` is consistent and can be checkpointed; `stats` is the row just finished.
    virtual void onGenerationEnd(const RunState& state, const GenerationStats& stats)
    {
        (void)state;
        (void)stats;
    }
    virtual void onStageEnd(const RunState& state, const StageResult& result)
    {
        (void)state;
        (void)result;
    }
    /// Asked after onGenerationStart: true if this reporter uses GenerationStats' census fields, which cost one
    /// extra evaluation of one genome a generation (the frozen layers alone); false (the default) skips it.
    virtual bool wantsLayerCensus() const { return false; }
};

/// Fans out to several reporters in order.
class ReporterList : public Reporter {
public:
    void add(Reporter* reporter) { m_reporters.push_back(reporter); }
    void onGenerationStart(const RunState& state) override;
    void onEvaluated(const RunState& state, const std::vector<Evaluation>& evaluations) override;
    void onGenerationEnd(const RunState& state, const GenerationStats& stats) override;
    void onStageEnd(const RunState& state, const StageResult& result) override;
    bool wantsLayerCensus() const override;

private:
    std::vector<Reporter*> m_reporters;
};

/// A fresh run's state.
RunState startRun(const ExperimentConfig& experiment, int run);

/// The population a stage starts from, by its inheritance rule: none draws every genome from
/// deriveSeed({initSeed(seed, stage), i}); best copies the previous stage's best layers by name (new layers
/// drawn); population returns state.population. stepRun calls it at generation 0 when state.population is
/// empty, so a caller may set a starting population of its own (evolve --base-layers does).
/// `plan` is stage state.stage's.
std::vector<controller::ControllerGenome> initialPopulation(const ExperimentConfig& experiment, const StagePlan& plan,
                                                            const RunState& state);

/// Advances `state` by one generation (starting the stage, evaluating, recording, breeding, ending the
/// stage when its generations or stop rule are reached). A stage that starts from clones with every layer frozen
/// and no connection layers (evolve --base-layers) cannot change: it ends at once after 0 generations, its
/// result the genome scored on generation 0's trials, with its re-tests and no onGenerationStart/End.
/// Returns false when the run is already done.
/// `plans` is planStages(experiment), built once by a caller that steps many times.
bool stepRun(const ExperimentConfig& experiment, const std::vector<StagePlan>& plans, RunState& state,
             Evaluator& evaluator, Reporter& reporter);
/// The same, planning the stages for this one step.
bool stepRun(const ExperimentConfig& experiment, RunState& state, Evaluator& evaluator, Reporter& reporter);

/// Runs to the end from `state` (fresh or resumed).
void finishRun(const ExperimentConfig& experiment, RunState& state, Evaluator& evaluator, Reporter& reporter);

/// Re-tests a genome of stage `plan` with the stage's re-test `retestIndex`: its trials seeded by
/// retestSeed(runSeed, plan.index, retestIndex, t), fitness their mean.
RetestResult runRetest(const ExperimentConfig& experiment, const StagePlan& plan,
                       const controller::ControllerGenome& genome, int retestIndex, std::uint64_t runSeed,
                       Evaluator& evaluator);
/// The same with the lowest trial fitness (retestAt's rows): the same trials, so the same RetestResult.
GenerationRetest runGenerationRetest(const ExperimentConfig& experiment, const StagePlan& plan,
                                     const controller::ControllerGenome& genome, int retestIndex, std::uint64_t runSeed,
                                     Evaluator& evaluator);

/// What a generation's census compares (GenerationStats' absentEquivalent, newLayerDriveShare): a stage with at least
/// one frozen and one unfrozen layer whose population shares its frozen layers and connection layers, genome for
/// genome. `lesioned` = the unfrozen ("new") layers, which the baseline runs without; `drivers` = the bits of the new
/// layers that can drive the wheels (the motor layer or a subsumption's layer), 0 if none can.
struct LayerCensus {
    std::vector<bool> lesioned;
    std::uint64_t drivers = 0;
};
/// The census of `population` in stage `plan`, or nothing if the stage or population is not of that kind.
std::optional<LayerCensus> layerCensus(const StagePlan& plan,
                                       const std::vector<controller::ControllerGenome>& population);
/// True if `trial` is the baseline's trial behaviourally: every figure bit for bit equal (fitness, mean distance,
/// touches, collisions, target) and no new layer drove a step.
bool sameAsBaseline(const TrialResult& trial, const TrialResult& baseline);

}  // namespace evolution
