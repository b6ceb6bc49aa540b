// study/task_check_steps.h: the named steps of `analyze task` (runTaskCheck and the check over a job's evolved
// layers are sequences of them), and the trial cache they share. Each step is tested on its own
// (tests/study/task_check_steps_test.cpp) against a direct evaluation through evolution::runReferenceTrial.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "evolution/experiment.h"
#include "evolution/reference_controllers.h"
#include "evolution/stage_plan.h"
#include "evolution/task.h"
#include "study/task_check.h"

namespace study::taskcheck {

// Seed-stream tags (beside trial t = deriveSeed({taskCheckTrialBase(seed), t})), so adding one part never moves
// another's draws: genome g of stage s is drawn from deriveSeed({seed, tag, s, g}) (mutant m: {seed, tag, m}).
constexpr std::uint64_t kRandomGenomeStream = 0x5241;  ///< chance level genomes
constexpr std::uint64_t kNewLayerStream = 0x4e4c;      ///< evolvability: random new layers
constexpr std::uint64_t kMutantStream = 0x4d55;        ///< evolvability: single mutations
constexpr std::uint64_t kPlacementStream = 0x504c;     ///< criterion (d)

/// One trial with the figures an observer adds.
struct TrialStats {
    evolution::TrialResult result;
    int blindCollisions = 0;  ///< collisions begun with all IR readings 0 on the step's inputs
    int firstTouch = -1;      ///< LEARN: light of the first touch (0 = A, 1 = B), -1 if none
};

/// Runs jobs 0..n-1 over `threads` threads; job i writes only its own slot, so the split does not matter.
void parallelFor(int n, int threads, const std::function<void(int)>& job);

/// One trial of `reference` (runReferenceTrial, with its own lesions) with the observer's figures.
TrialStats runStats(const evolution::ReferenceController& reference, const controller::PlasticityConfig& plasticity,
                    const evolution::TrialContext& context, std::uint64_t trialSeed);

/// Each controller on trials 0..trials-1 (seeds deriveSeed({seed, t})), all (controller, trial) pairs in parallel.
std::vector<std::vector<TrialStats>> runAll(const std::vector<const evolution::ReferenceController*>& controllers,
                                            const controller::PlasticityConfig& plasticity,
                                            const evolution::TrialContext& context, int trials, std::uint64_t seed,
                                            int threads);

/// The results of the first `count` trials (all if count < 0).
std::vector<evolution::TrialResult> resultsOf(const std::vector<TrialStats>& stats, int count = -1);

/// A controller's score over its trials (groups of 5 in order for worst-of-5 and the selection noise).
ControllerScore scoreStats(const std::string& name, const std::string& role, const std::vector<TrialStats>& stats);

/// The selection rule's expectation over trials (groups of 5): the worst-of-5 mean for "min", else the mean.
double selected(const std::vector<evolution::TrialResult>& trials, evolution::Aggregation aggregation);
double selected(const ControllerScore& score, evolution::Aggregation aggregation);
/// The selection noise of `score` under the rule.
double noiseOf(const ControllerScore& score, evolution::Aggregation aggregation);

/// The best of `scores` by worst-of-5 (byWorst) or by mean; the first on ties. `scores` must not be empty.
const ControllerScore& bestBy(const std::vector<const ControllerScore*>& scores, bool byWorst);

/// A reference controller of the paper layout `layoutName` with `layers`.
evolution::ReferenceController composed(const std::string& name, const std::string& layoutName,
                                        std::vector<controller::LayerGenome> layers);

/// The hand-built L1s ("follower", "searcher") and L1+L2s (their "-avoid" and "-skirt"), with their roles.
std::vector<std::pair<evolution::ReferenceController, std::string>> l1References();
std::vector<std::pair<evolution::ReferenceController, std::string>> l1l2References();

/// Runs and caches hand-built controllers per task, so a stage never repeats another's trials: every controller
/// meets trials 0..options.trials-1 of taskCheckTrialBase(options.seed) in the experiment's world with the task.
class Bench {
public:
    Bench(const evolution::ExperimentConfig& experiment, const TaskCheckOptions& options)
        : m_experiment(experiment), m_options(options)
    {}

    /// Scores of `controllers` (with their roles) on `task`, cached by controller name and task.
    std::vector<ControllerScore>
    scores(const std::vector<std::pair<evolution::ReferenceController, std::string>>& controllers,
           const evolution::TaskConfig& task);

    /// The trials of a controller scored before on `task`; throws std::out_of_range otherwise.
    const std::vector<TrialStats>& stats(const std::string& name, const evolution::TaskConfig& task) const;

private:
    const evolution::ExperimentConfig& m_experiment;
    const TaskCheckOptions& m_options;
    std::map<std::string, std::vector<TrialStats>> m_cache;
};

/// The role of a stage's single new layer by the paper's layer names (its name into `layer`, "" for Whole).
LayerRole roleOf(const controller::ControllerLayout& layout, const std::vector<bool>& mutableLayers,
                 std::string& layer);

/// Chance: the stationary robot on the stage's trials and random genomes of the stage's layout
/// (into stage.stationary, stage.random, stage.randomBestMean).
void measureChance(StageCheck& stage, Bench& bench, const evolution::ExperimentConfig& experiment,
                   const evolution::StagePlan& plan, const TaskCheckOptions& options);

/// What a stage's new layer is measured against: the hand-built controllers with it and without it, the controller
/// without it that random new layers sit on (and its layers), and the new layer's index in a stack of another kind.
struct Ceilings {
    std::vector<ControllerScore> with, without;
    evolution::ReferenceController baseline;
    std::vector<controller::LayerGenome> below;
    int newIndex = -1;
};

/// Ceilings: the hand-built controllers of the stage's task, into stage.ceilings (after measureChance: it uses
/// stage.stationary). The learning stage's learners sit in front of the best hand-built L1+L2 by PHOTO mean.
Ceilings measureCeilings(StageCheck& stage, Bench& bench, const evolution::ExperimentConfig& experiment,
                         const evolution::StagePlan& plan);

/// Evolvability: random new layers over the layers below, against the controller without the new layer (into
/// stage.evolvability; after roomOf, whose room it reads).
void measureEvolvability(StageCheck& stage, Bench& bench, const evolution::ExperimentConfig& experiment,
                         const evolution::StagePlan& plan, const TaskCheckOptions& options, const Ceilings& ceilings);

/// The mutation test: the stage's evolved controller against single breeding mutations of it (into `ev`).
void measureMutants(Evolvability& ev, const EvolvedController& evolved, const evolution::ExperimentConfig& experiment,
                    const evolution::StagePlan& plan, const TaskCheckOptions& options);

}  // namespace study::taskcheck
