// study/task_check.h: `analyze task`: is an experiment's task well-posed? Per stage the chance level, the
// hand-built ceilings, the room the stage leaves its new layer, evolvability, and the criteria of SPEC 4.4.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evolution/experiment.h"
#include "evolution/reference_controllers.h"
#include "sim/placement_stress.h"
#include "storage/controller_file.h"

namespace study {

/// The base of the trial seeds: trial t of every controller on a stage's task runs from
/// deriveSeed({taskCheckTrialBase(seed), t}) = deriveSeed({deriveSeed({seed, 1}), t}), as `analyze report`'s reference
/// scores, so all controllers of a stage meet the same trials and seed 2026 gives REPRODUCTION.md's figures.
std::uint64_t taskCheckTrialBase(std::uint64_t seed);

/// What a task check runs (see taskCheckTrialBase for the trials).
struct TaskCheckOptions {
    int trials = 500;               ///< fresh trials per hand-built controller (groups of 5 for worst-of-5)
    std::uint64_t seed = 2026;      ///< every trial, random genome and mutation derives from it
    int threads = 1;                ///< results do not depend on it
    int randomGenomes = 20;         ///< chance level: random genomes of the stage's layout ...
    int randomGenomeTrials = 100;   ///< ... each on this many trials
    int evolvabilityGenomes = 50;   ///< random genomes of the new layer in front of the layers below it ...
    int evolvabilityTrials = 50;    ///< ... each on these trials (the first ones of the stage's seeds)
    int placementLayouts = 100000;  ///< layouts for criterion (d), each with 25 relocations (sim::placementStress)
    int mutants = 50;               ///< single mutations of the evolved layer (with an evolved controller)
    int mutantTrials = 100;         ///< the re-test trials of each mutant and of the evolved controller
    double photoMargin = 0.005;     ///< PHOTO: "beats" means by more than this (fitness units)
    double learnMargin = 0.1;       ///< LEARN: "beats" means by more than this (touches)

    /// Throws common::Error naming the flag (--trials etc.) and its range.
    void validate() const;
};

/// One controller's score on a stage's trials, with the figures that explain it.
struct ControllerScore {
    std::string name;  ///< e.g. "follower-skirt", "latch on follower-skirt"
    std::string role;  ///< "stationary", "random", "L1", "L1+L2", "seek-one" (on LEARN, the best
                       ///< L1+L2 that the learners sit in front of), "latch", "ideal-learner",
                       ///< "oracle", "evolved"
    int trials = 0;
    double mean = 0.0;             ///< mean trial fitness
    double worstOf5 = 0.0;         ///< mean over groups of 5 (in order) of the group's worst
    double noiseWorstOf5 = 0.0;    ///< selection noise: standard deviation of the group worst over the groups
    double noiseMean = 0.0;        ///< the same for the group mean
    double collisions = 0.0;       ///< collisions begun per trial
    double blindCollisions = 0.0;  ///< per trial, collisions begun with all three IR readings 0 the step before
    double rightTouches = 0.0;     ///< LEARN: per trial
    double wrongTouches = 0.0;     ///< LEARN: per trial
    double noTouchShare = 0.0;     ///< LEARN: share of trials with no touch at all
    double flippedShare = 0.0;     ///< LEARN: share of target-A trials whose first touch is of B (what flips a
                                   ///< latch, or an ideal learner, onto the wrong light)
};

/// What a stage's new layer does, which decides the room and the evolvability comparison.
enum class LayerRole {
    Phototaxis,  ///< L1 alone is new: compared with a robot that does not move
    Avoidance,   ///< L2 over a given L1: compared with the best L1 alone
    Learning,    ///< L3 over a given L1+L2: compared with the best hand-built L1+L2 and a robot that does not move
    Whole,       ///< every layer is new (monolithic, modularised): compared with a robot that does not move
    Layer,       ///< one new layer of any other stack (a layout file's): compared with the stack hand-built from the
                 ///< paper's hand-built layers by name, with the new layer lesioned (TaskCheck's "hand-built stack")
};
const char* toString(LayerRole role);

/// The room a stage leaves its new layer: best ceiling with the layer minus the best without it.
struct Room {
    double mean = 0.0;
    double worstOf5 = 0.0;
    std::string bestWithMean, bestWithoutMean;  ///< which controllers gave the maxima
    std::string bestWithWorstOf5, bestWithoutWorstOf5;
};

/// Room from the scores of the controllers with and without the layer (each maximum taken per measure).
/// Throws common::Error if `without` is empty; with `with` empty (a new layer nobody has hand-built) the room is
/// NaN, its names "none".
Room roomOf(const std::vector<ControllerScore>& with, const std::vector<ControllerScore>& without);

/// Evolvability of a stage's new layer.
struct Evolvability {
    std::string aggregation;  ///< the experiment's selection rule: "min" (worst of 5) or "mean"
    double margin = 0.0;      ///< "beats" = better by more than this
    std::string baseline;     ///< the controller without the layer
    int randomGenomes = 0;
    int randomTrials = 0;
    double randomBeatShare = 0.0;  ///< share of random new layers that beat the baseline on the same trials
    double randomBestGain = 0.0;   ///< the best random layer's gain over the baseline
    double handBuiltGain = 0.0;    ///< room under the selection rule
    double selectionNoise = 0.0;   ///< spread (sd) of the best hand-built controller's fitness over fresh sets of 5
    // With an evolved controller (TaskCheckInput::evolved) whose layout is this stage's:
    bool evolved = false;
    std::string evolvedSource;   ///< its file
    double evolvedRetest = 0.0;  ///< its re-test under the selection rule, mutantTrials trials
    double evolvedNoise = 0.0;   ///< its selection noise
    int mutants = 0;
    double mutantImproveShare = 0.0;  ///< share of single mutations whose re-test beats the evolved one's
    double mutantWorseShare = 0.0;    ///< share whose re-test is worse by more than the margin
};

/// One stage's check.
struct StageCheck {
    int index = 0;
    std::string name;
    std::string layout;  ///< the stage's paper layout name
    evolution::TaskConfig task;
    LayerRole role = LayerRole::Whole;
    std::string newLayer;  ///< the name of the layer the stage evolves ("" for Whole)
    ControllerScore stationary;
    ControllerScore random;       ///< averaged over the random genomes (mean of their means, worst-of-5s, ...)
    double randomBestMean = 0.0;  ///< the best random genome's mean
    std::vector<ControllerScore> ceilings;
    Room room;
    Evolvability evolvability;
};

/// One criterion of SPEC 4.4 (the (a)-(d)).
struct Criterion {
    std::string id;    ///< "a1", "a2", "b1", ...
    std::string text;  ///< what is required, e.g. "room for avoidance, mean >= 0.04"
    double measured = 0.0;
    double threshold = 0.0;
    bool applicable = true;  ///< false if the experiment has no stage of that kind
    bool pass = false;
};

/// Evaluates the criteria from the stages and the placement check (pure: no trials).
std::vector<Criterion> evaluateCriteria(const std::vector<StageCheck>& stages, const sim::PlacementStress& placement);

/// Everything a task check found.
struct TaskCheck {
    std::string experiment;  ///< its name
    sim::WorldConfig world;  ///< the experiment's world (each stage sets the obstacle count)
    TaskCheckOptions options;
    std::vector<StageCheck> stages;
    sim::PlacementStress placement;
    std::vector<Criterion> criteria;
    double seconds = 0.0;  ///< wall time
};

/// An evolved controller for the mutation test, and its file name for messages.
struct EvolvedController {
    storage::ControllerFile file;
    std::string source;
};

/// What to check: the resolved experiment, and evolved controllers (at most one per stage) for the mutation test.
struct TaskCheckInput {
    evolution::ExperimentConfig experiment;
    std::vector<EvolvedController> evolved;
};

/// The first step of the check: the stage of each evolved controller, as stage -> index into input.evolved. A
/// controller goes with the stage that produced it (its file's `stage`, if that stage has its layout), else with the
/// last stage of its layout. Throws common::Error naming the file if its layout is no stage's or two go with one.
std::map<int, std::size_t> evolvedStages(const TaskCheckInput& input);

/// Runs the check. Throws evolvedStages' common::Error.
TaskCheck runTaskCheck(const TaskCheckInput& input, const TaskCheckOptions& options);

/// The check as JSON (analyze task --json): {format, version, experiment, world, options, stages[], placement,
/// criteria[], pass, seconds}.
nlohmann::json toJson(const TaskCheck& check);
/// One controller's score as JSON ({name, role, trials, mean, worstOf5, noiseWorstOf5, ...}).
nlohmann::json toJson(const ControllerScore& score);
/// The check as terminal tables, with the seeds and the criteria marked PASS / FAIL.
std::string formatTaskCheck(const TaskCheck& check);
/// True if every applicable criterion passes.
bool criteriaPass(const std::vector<Criterion>& criteria);

}  // namespace study
