// study/src/task_check_criteria.cpp: the pure steps of `analyze task`: its options' ranges, the layer roles, the
// SPEC 4.4 criteria from what was measured, and which stage each evolved controller goes with.
#include "study/task_check.h"

#include <algorithm>
#include <limits>
#include <map>
#include <string>
#include <utility>

#include "common/error.h"

namespace study {

using evolution::TaskKind;

namespace {

constexpr int kPlacementRequired = 100000;  // criterion (d): at least 10^5 layouts and relocations

}  // namespace

void TaskCheckOptions::validate() const
{
    const auto range = [](const char* flag, long long value, long long lo, long long hi) {
        if (value < lo || value > hi)
            throw common::Error(std::string(flag) + " " + std::to_string(value) + ": expected " + std::to_string(lo) +
                                ".." + std::to_string(hi));
    };
    range("--trials", trials, 5, 1000000);
    range("--threads", threads, 1, 1024);
    range("--random-genomes", randomGenomes, 1, 100000);
    range("--random-genome-trials", randomGenomeTrials, 5, 1000000);
    range("--evolvability-genomes", evolvabilityGenomes, 1, 100000);
    range("--evolvability-trials", evolvabilityTrials, 5, trials);
    range("--layouts", placementLayouts, 0, 100000000);
    range("--mutants", mutants, 1, 100000);
    range("--mutant-trials", mutantTrials, 5, 1000000);
    if (!(photoMargin >= 0.0 && photoMargin < 1.0))
        throw common::Error("--photo-margin " + std::to_string(photoMargin) + ": expected [0, 1)");
    if (!(learnMargin >= 0.0 && learnMargin < 100.0))
        throw common::Error("--learn-margin " + std::to_string(learnMargin) + ": expected [0, 100)");
}

const char* toString(LayerRole role)
{
    switch (role) {
    case LayerRole::Phototaxis: return "phototaxis";
    case LayerRole::Avoidance: return "avoidance";
    case LayerRole::Learning: return "learning";
    case LayerRole::Whole: return "whole";
    case LayerRole::Layer: return "layer";
    }
    return "?";
}

std::vector<Criterion> evaluateCriteria(const std::vector<StageCheck>& stages, const sim::PlacementStress& placement)
{
    std::vector<Criterion> out;
    const auto add = [&out](std::string id, std::string text, double measured, double threshold, bool applicable,
                            bool pass) {
        out.push_back({std::move(id), std::move(text), measured, threshold, applicable, applicable && pass});
    };
    const auto ofRole = [](const StageCheck& stage, const std::string& role) {
        std::vector<ControllerScore> picked;
        for (const ControllerScore& s : stage.ceilings)
            if (s.role == role) picked.push_back(s);
        return picked;
    };
    const StageCheck* photoObstacles = nullptr;
    const StageCheck* learning = nullptr;
    std::vector<const StageCheck*> photo;
    for (const StageCheck& stage : stages) {
        if (stage.task.kind == TaskKind::Phototaxis) {
            photo.push_back(&stage);
            if (!photoObstacles && stage.task.obstacles > 0 && !ofRole(stage, "L1+L2").empty()) photoObstacles = &stage;
        } else if (!learning) {
            learning = &stage;
        }
    }
    // (a) room for avoidance: the best hand-built L1+L2 minus the best L1 alone, on PHOTO with obstacles.
    Room avoidance;
    if (photoObstacles) avoidance = roomOf(ofRole(*photoObstacles, "L1+L2"), ofRole(*photoObstacles, "L1"));
    add("a1", "room for avoidance on PHOTO with obstacles (best L1+L2 - best L1), mean >= 0.04", avoidance.mean, 0.04,
        photoObstacles != nullptr, avoidance.mean >= 0.04);
    add("a2", "room for avoidance on PHOTO with obstacles, worst-of-5 >= 0.10", avoidance.worstOf5, 0.10,
        photoObstacles != nullptr, avoidance.worstOf5 >= 0.10);
    // (b) the learning task: latch and ideal learner in front of the best L1+L2, stationary, seek-one.
    double latch = 0.0, ideal = 0.0, stationary = 0.0, seekOne = -std::numeric_limits<double>::infinity();
    if (learning) {
        for (const ControllerScore& s : learning->ceilings) {
            if (s.role == "latch") latch = s.worstOf5;
            if (s.role == "ideal-learner") ideal = s.worstOf5;
            if (s.role == "seek-one") seekOne = std::max(seekOne, s.worstOf5);
        }
        stationary = learning->stationary.worstOf5;
    }
    add("b1", "latch in front of the best L1+L2, LEARN worst-of-5 >= 2.5", latch, 2.5, learning != nullptr,
        latch >= 2.5);
    add("b2", "ideal learner above the latch, LEARN worst-of-5 difference > 0", ideal - latch, 0.0, learning != nullptr,
        ideal > latch);
    add("b3", "stationary robot, LEARN worst-of-5 = 0", stationary, 0.0, learning != nullptr, stationary == 0.0);
    add("b4", "always seeking one light (that L1+L2 on LEARN), worst-of-5 <= -5", seekOne, -5.0, learning != nullptr,
        seekOne <= -5.0);
    // (c) on every PHOTO stage, the stationary robot and random genomes at least 0.2 below the follower (best L1).
    double gapStationary = std::numeric_limits<double>::infinity();
    double gapRandom = std::numeric_limits<double>::infinity();
    for (const StageCheck* stage : photo) {
        const std::vector<ControllerScore> l1 = ofRole(*stage, "L1");
        if (l1.empty()) continue;
        double best = -std::numeric_limits<double>::infinity();
        for (const ControllerScore& s : l1) best = std::max(best, s.mean);
        gapStationary = std::min(gapStationary, best - stage->stationary.mean);
        gapRandom = std::min(gapRandom, best - stage->random.mean);
    }
    const bool photoApplicable = std::isfinite(gapStationary);
    if (!photoApplicable) gapStationary = gapRandom = 0.0;
    add("c1", "PHOTO: best L1 mean - stationary mean >= 0.2 (smallest over PHOTO stages)", gapStationary, 0.2,
        photoApplicable, gapStationary >= 0.2);
    add("c2", "PHOTO: best L1 mean - random genomes' mean >= 0.2 (smallest over PHOTO stages)", gapRandom, 0.2,
        photoApplicable, gapRandom >= 0.2);
    // (d) placement.
    // A failure is a placement a job could not make (it would end the job). A first draw that found no room is
    // redrawn (a layout from a derived seed, a relocation with the robot distance relaxed) and counted apart as
    // a retry: since placement retries, the criterion is that no job ends, and the retries are printed beside it.
    const double failures = static_cast<double>(placement.failures);
    add("d1", "no placement failure (a job would end) in >= 10^5 layouts and >= 10^5 relocations", failures, 0.0, true,
        placement.failures == 0 && placement.layouts >= kPlacementRequired &&
            placement.relocations >= kPlacementRequired);
    return out;
}

bool criteriaPass(const std::vector<Criterion>& criteria)
{
    for (const Criterion& c : criteria)
        if (c.applicable && !c.pass) return false;
    return true;
}

std::map<int, std::size_t> evolvedStages(const TaskCheckInput& input)
{
    const evolution::ExperimentConfig& experiment = input.experiment;
    std::map<int, std::size_t> evolvedOf;
    for (std::size_t e = 0; e < input.evolved.size(); ++e) {
        const storage::ControllerFile& file = input.evolved[e].file;
        const int n = static_cast<int>(experiment.stages.size());
        int stage = -1;
        if (file.stage >= 0 && file.stage < n &&
            experiment.stages[static_cast<std::size_t>(file.stage)].controller == file.layoutName)
            stage = file.stage;
        for (int s = n - 1; s >= 0 && stage < 0; --s)
            if (experiment.stages[static_cast<std::size_t>(s)].controller == file.layoutName) stage = s;
        if (stage < 0)
            throw common::Error("--evolved " + input.evolved[e].source + ": its layout '" + file.layoutName +
                                "' is no stage's controller in experiment '" + experiment.name + "'");
        if (evolvedOf.count(stage))
            throw common::Error("--evolved " + input.evolved[e].source + ": stage " + std::to_string(stage) +
                                " already has an evolved controller (" + input.evolved[evolvedOf[stage]].source + ")");
        evolvedOf[stage] = e;
    }
    return evolvedOf;
}

}  // namespace study
