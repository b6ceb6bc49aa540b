// study/src/task_check.cpp: `analyze task`: chance levels, hand-built ceilings, room, evolvability, criteria (its
// criteria and the evolved controllers' stages: task_check_criteria.cpp; JSON and text: task_check_report.cpp).
#include "study/task_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "common/rng.h"
#include "controller/paper_layouts.h"
#include "evolution/operators.h"
#include "evolution/stage_plan.h"
#include "evolution/trial_score.h"
#include "storage/world_file.h"
#include "study/reference_scores.h"
#include "study/task_check_steps.h"

namespace study {

using evolution::ReferenceController;
using evolution::TaskConfig;
using evolution::TaskKind;
using evolution::TrialContext;
using evolution::TrialResult;

using taskcheck::kPlacementStream;

std::uint64_t taskCheckTrialBase(std::uint64_t seed)
{
    // analyze report's reference scores run trial t from deriveSeed({deriveSeed({seed, 1}), t}) (report.cpp), so
    // with seed 2026 every hand-built score here is REPRODUCTION.md's to the last bit.
    return common::deriveSeed({seed, 1});
}

namespace taskcheck {

namespace {

class StatsObserver : public evolution::StepObserver {
public:
    explicit StatsObserver(bool learn) : m_learn(learn) {}
    void onStep(const evolution::StepView& view) override
    {
        const double* in = view.external;
        if (view.events.newCollision && in[controller::kIrLeft] == 0.0 && in[controller::kIrCentre] == 0.0 &&
            in[controller::kIrRight] == 0.0)
            ++blind;
        // PHOTO reports every step within reach as a touch; only LEARN's counted touches matter here.
        if (m_learn && firstTouch < 0 && view.events.touched) firstTouch = static_cast<int>(view.events.touchedLight);
    }
    int blind = 0;
    int firstTouch = -1;

private:
    bool m_learn;
};

}  // namespace

/// Runs jobs 0..n-1 over `threads` threads; job i writes only its own slot, so the split does not matter.
void parallelFor(int n, int threads, const std::function<void(int)>& job)
{
    const int workers = std::clamp(threads, 1, std::max(n, 1));
    const auto work = [&](int first) {
        for (int i = first; i < n; i += workers) job(i);
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
    work(0);
    for (std::thread& thread : pool) thread.join();
}

TrialStats runStats(const ReferenceController& reference, const controller::PlasticityConfig& plasticity,
                    const TrialContext& context, std::uint64_t trialSeed)
{
    StatsObserver observer(context.task.kind == TaskKind::Learning);
    TrialStats stats;
    stats.result =
        evolution::runReferenceTrial(reference, plasticity, context, trialSeed, reference.lesioned, &observer);
    stats.blindCollisions = observer.blind;
    stats.firstTouch = observer.firstTouch;
    return stats;
}

/// Each controller on trials 0..trials-1 (seeds deriveSeed({seed, t})), all (controller, trial) pairs in parallel.
std::vector<std::vector<TrialStats>> runAll(const std::vector<const ReferenceController*>& controllers,
                                            const controller::PlasticityConfig& plasticity, const TrialContext& context,
                                            int trials, std::uint64_t seed, int threads)
{
    std::vector<std::vector<TrialStats>> out(controllers.size(),
                                             std::vector<TrialStats>(static_cast<std::size_t>(trials)));
    const int n = static_cast<int>(controllers.size()) * trials;
    parallelFor(n, threads, [&](int i) {
        const int c = i / trials;
        const int t = i % trials;
        out[static_cast<std::size_t>(c)][static_cast<std::size_t>(t)] =
            runStats(*controllers[static_cast<std::size_t>(c)], plasticity, context,
                     common::deriveSeed({seed, static_cast<std::uint64_t>(t)}));
    });
    return out;
}

std::vector<TrialResult> resultsOf(const std::vector<TrialStats>& stats, int count)
{
    const std::size_t n = count < 0 ? stats.size() : std::min(stats.size(), static_cast<std::size_t>(count));
    std::vector<TrialResult> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) out.push_back(stats[i].result);
    return out;
}

namespace {

double sd(const std::vector<double>& values)
{
    if (values.size() < 2) return 0.0;
    double mean = 0.0;
    for (double v : values) mean += v;
    mean /= static_cast<double>(values.size());
    double sum = 0.0;
    for (double v : values) sum += (v - mean) * (v - mean);
    return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

}  // namespace

ControllerScore scoreStats(const std::string& name, const std::string& role, const std::vector<TrialStats>& stats)
{
    ControllerScore score;
    score.name = name;
    score.role = role;
    score.trials = static_cast<int>(stats.size());
    if (stats.empty()) return score;
    const std::vector<TrialResult> results = resultsOf(stats);
    int targetA = 0;
    int flipped = 0;
    for (const TrialStats& s : stats) {
        score.mean += s.result.fitness;
        score.collisions += s.result.collisions;
        score.blindCollisions += s.blindCollisions;
        score.rightTouches += s.result.rightTouches;
        score.wrongTouches += s.result.wrongTouches;
        if (s.result.rightTouches + s.result.wrongTouches == 0) score.noTouchShare += 1.0;
        if (s.result.target == sim::LightId::A) {
            ++targetA;
            if (s.firstTouch == 1) ++flipped;
        }
    }
    const double n = static_cast<double>(stats.size());
    score.mean /= n;
    score.collisions /= n;
    score.blindCollisions /= n;
    score.rightTouches /= n;
    score.wrongTouches /= n;
    score.noTouchShare /= n;
    score.flippedShare = targetA ? static_cast<double>(flipped) / targetA : 0.0;
    score.worstOf5 = evolution::worstOf5Mean(results, /*fullGroupsOnly=*/false);
    std::vector<double> worsts, means;
    for (std::size_t begin = 0; begin + 5 <= results.size(); begin += 5) {
        const std::vector<TrialResult> group(results.begin() + static_cast<std::ptrdiff_t>(begin),
                                             results.begin() + static_cast<std::ptrdiff_t>(begin + 5));
        worsts.push_back(evolution::aggregate(group, evolution::Aggregation::Min));
        means.push_back(evolution::aggregate(group, evolution::Aggregation::Mean));
    }
    score.noiseWorstOf5 = sd(worsts);
    score.noiseMean = sd(means);
    return score;
}

/// The selection rule's expectation over trials (groups of 5): the worst-of-5 mean for "min", else the mean.
double selected(const std::vector<TrialResult>& trials, evolution::Aggregation aggregation)
{
    return aggregation == evolution::Aggregation::Min ? evolution::worstOf5Mean(trials, /*fullGroupsOnly=*/false)
                                                      : evolution::aggregate(trials, evolution::Aggregation::Mean);
}
double selected(const ControllerScore& score, evolution::Aggregation aggregation)
{
    return aggregation == evolution::Aggregation::Min ? score.worstOf5 : score.mean;
}
double noiseOf(const ControllerScore& score, evolution::Aggregation aggregation)
{
    return aggregation == evolution::Aggregation::Min ? score.noiseWorstOf5 : score.noiseMean;
}

ReferenceController composed(const std::string& name, const std::string& layoutName,
                             std::vector<controller::LayerGenome> layers)
{
    ReferenceController reference;
    reference.name = name;
    reference.layoutName = layoutName;
    reference.layout = controller::paperLayout(layoutName);
    reference.genome.layers = std::move(layers);
    return reference;
}

namespace {

std::string taskKey(const TaskConfig& task)
{
    std::ostringstream key;
    key << evolution::toString(task.kind) << '/' << task.steps << '/' << task.obstacles << '/'
        << task.targetAProbability;
    return key.str();
}

}  // namespace

std::vector<ControllerScore> Bench::scores(const std::vector<std::pair<ReferenceController, std::string>>& controllers,
                                           const TaskConfig& task)
{
    std::vector<const ReferenceController*> missing;
    for (const auto& [reference, role] : controllers)
        if (!m_cache.count(reference.name + "|" + taskKey(task))) missing.push_back(&reference);
    const std::vector<std::vector<TrialStats>> ran =
        runAll(missing, m_experiment.plasticity, evolution::trialContext(m_experiment, task), m_options.trials,
               taskCheckTrialBase(m_options.seed), m_options.threads);
    for (std::size_t i = 0; i < missing.size(); ++i) m_cache[missing[i]->name + "|" + taskKey(task)] = ran[i];
    std::vector<ControllerScore> out;
    for (const auto& [reference, role] : controllers)
        out.push_back(scoreStats(reference.name, role, m_cache.at(reference.name + "|" + taskKey(task))));
    return out;
}

const std::vector<TrialStats>& Bench::stats(const std::string& name, const TaskConfig& task) const
{
    return m_cache.at(name + "|" + taskKey(task));
}

const ControllerScore& bestBy(const std::vector<const ControllerScore*>& scores, bool byWorst)
{
    const ControllerScore* best = scores.front();
    for (const ControllerScore* s : scores)
        if ((byWorst ? s->worstOf5 : s->mean) > (byWorst ? best->worstOf5 : best->mean)) best = s;
    return *best;
}

std::vector<std::pair<ReferenceController, std::string>> l1References()
{
    return {{evolution::referenceController("follower"), "L1"}, {evolution::referenceController("searcher"), "L1"}};
}

std::vector<std::pair<ReferenceController, std::string>> l1l2References()
{
    std::vector<std::pair<ReferenceController, std::string>> out;
    for (const char* name : {"follower-avoid", "follower-skirt", "searcher-avoid", "searcher-skirt"})
        out.push_back({evolution::referenceController(name), "L1+L2"});
    return out;
}

namespace {
ReferenceController referenceNamed(const std::string& name) { return evolution::referenceController(name); }
}  // namespace

LayerRole roleOf(const controller::ControllerLayout& layout, const std::vector<bool>& mutableLayers, std::string& layer)
{
    int count = 0;
    int index = -1;
    for (std::size_t i = 0; i < mutableLayers.size(); ++i)
        if (mutableLayers[i]) {
            ++count;
            index = static_cast<int>(i);
        }
    layer.clear();
    if (count != 1 || layout.layers.size() < 1) return LayerRole::Whole;
    const std::string& name = layout.layers[static_cast<std::size_t>(index)].name;
    // The paper's three layered stages by their layers' names; one new layer of any other stack is a Layer.
    const std::size_t n = layout.layers.size();
    if (name == "phototaxis" && n == 1) {
        layer = name;
        return LayerRole::Phototaxis;
    }
    if (name == "avoidance" && n == 2 && index == 1) {
        layer = name;
        return LayerRole::Avoidance;
    }
    if (name == "learning" && n == 3 && index == 2) {
        layer = name;
        return LayerRole::Learning;
    }
    if (n == 1) return LayerRole::Whole;
    layer = name;
    return LayerRole::Layer;
}

}  // namespace taskcheck

Room roomOf(const std::vector<ControllerScore>& with, const std::vector<ControllerScore>& without)
{
    if (without.empty()) throw common::Error("room: expected controllers without the layer");
    if (with.empty()) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        return Room{nan, nan, "none", "none", "none", "none"};
    }
    using taskcheck::bestBy;
    std::vector<const ControllerScore*> w, wo;
    for (const ControllerScore& s : with) w.push_back(&s);
    for (const ControllerScore& s : without) wo.push_back(&s);
    Room room;
    const ControllerScore& withMean = bestBy(w, false);
    const ControllerScore& withoutMean = bestBy(wo, false);
    const ControllerScore& withWorst = bestBy(w, true);
    const ControllerScore& withoutWorst = bestBy(wo, true);
    room.mean = withMean.mean - withoutMean.mean;
    room.worstOf5 = withWorst.worstOf5 - withoutWorst.worstOf5;
    room.bestWithMean = withMean.name;
    room.bestWithoutMean = withoutMean.name;
    room.bestWithWorstOf5 = withWorst.name;
    room.bestWithoutWorstOf5 = withoutWorst.name;
    return room;
}

namespace taskcheck {

/// Chance: the stationary robot on the stage's trials and random genomes of the stage's layout.
void measureChance(StageCheck& stage, Bench& bench, const evolution::ExperimentConfig& experiment,
                   const evolution::StagePlan& plan, const TaskCheckOptions& options)
{
    const std::size_t s = static_cast<std::size_t>(plan.index);
    const controller::ControllerLayout& layout = plan.layout;
    const TaskConfig& task = plan.config.task;
    const TrialContext& context = plan.context;
    stage.stationary = bench.scores({{referenceNamed("stationary"), "stationary"}}, task).front();
    {
        std::vector<ReferenceController> randoms;
        for (int g = 0; g < options.randomGenomes; ++g)
            randoms.push_back(
                randomReference(layout,
                                common::deriveSeed({options.seed, kRandomGenomeStream, static_cast<std::uint64_t>(s),
                                                    static_cast<std::uint64_t>(g)})));
        std::vector<const ReferenceController*> pointers;
        for (const ReferenceController& r : randoms) pointers.push_back(&r);
        const auto ran = runAll(pointers, experiment.plasticity, context, options.randomGenomeTrials,
                                taskCheckTrialBase(options.seed), options.threads);
        ControllerScore sum;
        sum.name = "random (" + std::to_string(options.randomGenomes) + " genomes x " +
            std::to_string(options.randomGenomeTrials) + " trials)";
        sum.role = "random";
        stage.randomBestMean = -std::numeric_limits<double>::infinity();
        for (const auto& stats : ran) {
            const ControllerScore one = scoreStats("random", "random", stats);
            stage.randomBestMean = std::max(stage.randomBestMean, one.mean);
            sum.trials += one.trials;
            sum.mean += one.mean;
            sum.worstOf5 += one.worstOf5;
            sum.noiseWorstOf5 += one.noiseWorstOf5;
            sum.noiseMean += one.noiseMean;
            sum.collisions += one.collisions;
            sum.blindCollisions += one.blindCollisions;
            sum.rightTouches += one.rightTouches;
            sum.wrongTouches += one.wrongTouches;
            sum.noTouchShare += one.noTouchShare;
            sum.flippedShare += one.flippedShare;
        }
        const double g = static_cast<double>(ran.size());
        for (double* v :
             {&sum.mean, &sum.worstOf5, &sum.noiseWorstOf5, &sum.noiseMean, &sum.collisions, &sum.blindCollisions,
              &sum.rightTouches, &sum.wrongTouches, &sum.noTouchShare, &sum.flippedShare})
            *v /= g;
        stage.random = sum;
    }
}

/// Ceilings: the hand-built controllers of the stage's task, into stage.ceilings.
Ceilings measureCeilings(StageCheck& stage, Bench& bench, const evolution::ExperimentConfig& experiment,
                         const evolution::StagePlan& plan)
{
    const evolution::StageConfig& config = plan.config;
    const controller::ControllerLayout& layout = plan.layout;
    const TaskConfig& task = config.task;
    const bool learn = task.kind == TaskKind::Learning;
    const evolution::Aggregation aggregation = experiment.ga.aggregation;
    std::vector<ControllerScore> with, without;
    ReferenceController baseline = referenceNamed("stationary");  // the controller without the new layer
    std::vector<controller::LayerGenome> below;                   // its layers, under a random new layer
    if (!learn) {
        const std::vector<ControllerScore> l1 = bench.scores(l1References(), task);
        std::vector<ControllerScore> l1l2;
        if (task.obstacles > 0 || stage.role == LayerRole::Avoidance) l1l2 = bench.scores(l1l2References(), task);
        stage.ceilings = l1;
        stage.ceilings.insert(stage.ceilings.end(), l1l2.begin(), l1l2.end());
        switch (stage.role) {
        case LayerRole::Avoidance: {
            with = l1l2;
            without = l1;
            std::vector<const ControllerScore*> p;
            for (const ControllerScore& c : l1) p.push_back(&c);
            const std::string bestL1 = bestBy(p, aggregation == evolution::Aggregation::Min).name;
            baseline = referenceNamed(bestL1);
            below = baseline.genome.layers;
            break;
        }
        case LayerRole::Phototaxis:
            with = l1;
            without = {stage.stationary};
            break;
        default:
            with = stage.ceilings;
            without = {stage.stationary};
            break;
        }
    } else {
        // The best hand-built L1+L2 by its PHOTO-with-obstacles mean, on this task's obstacles.
        TaskConfig photo = evolution::defaultTask(TaskKind::Phototaxis, task.obstacles);
        const std::vector<std::pair<ReferenceController, std::string>> candidates = l1l2References();
        const std::vector<ControllerScore> photoScores = bench.scores(candidates, photo);
        std::size_t best = 0;
        for (std::size_t i = 1; i < photoScores.size(); ++i)
            if (photoScores[i].mean > photoScores[best].mean) best = i;
        const ReferenceController& l1l2 = candidates[best].first;
        ReferenceController latch = composed("latch on " + l1l2.name, "L1+L2+L3",
                                             {l1l2.genome.layers[0], l1l2.genome.layers[1], evolution::latchLayer()});
        ReferenceController ideal =
            evolution::withIdealLearner("ideal learner on " + l1l2.name, l1l2.layout, l1l2.genome);
        ReferenceController oracle = l1l2;
        oracle.name = "oracle on " + l1l2.name;
        oracle.conditional = evolution::ConditionalSource::TrueTarget;
        // The L1s alone also seek light A only; "seek-one" is the L1+L2 the learners sit in front of.
        std::vector<std::pair<ReferenceController, std::string>> list = l1References();
        list.push_back({l1l2, "seek-one"});
        list.push_back({latch, "latch"});
        list.push_back({ideal, "ideal-learner"});
        list.push_back({oracle, "oracle"});
        stage.ceilings = bench.scores(list, task);
        for (const ControllerScore& c : stage.ceilings) {
            if (c.role == "seek-one" || c.role == "L1") without.push_back(c);
            if (c.role == "latch" || c.role == "ideal-learner") with.push_back(c);
        }
        without.push_back(stage.stationary);
        if (stage.role == LayerRole::Learning) {
            baseline = l1l2;
            below = l1l2.genome.layers;
        } else {
            with = stage.ceilings;  // Whole: everything hand-built but the oracle, against not moving
            with.erase(
                std::remove_if(with.begin(), with.end(), [](const ControllerScore& c) { return c.role == "oracle"; }),
                with.end());
            without = {stage.stationary};
        }
    }
    // One new layer of another stack: the stack hand-built from the paper's hand-built layers by name, with and
    // without (lesioned) the new layer, when every other layer has one.
    int newIndex = -1;
    std::vector<bool> newLesioned;
    if (stage.role == LayerRole::Layer) {
        for (std::size_t k = 0; k < layout.layers.size(); ++k)
            if (layout.layers[k].name == stage.newLayer) newIndex = static_cast<int>(k);
        // The hand-built L1 and L2 are those of the best hand-built L1+L2 on PHOTO with this task's obstacles, as
        // the learning stage's; L3 is the latch.
        const TaskConfig photo = evolution::defaultTask(TaskKind::Phototaxis, std::max(task.obstacles, 1));
        const std::vector<std::pair<ReferenceController, std::string>> candidates = l1l2References();
        const std::vector<ControllerScore> photoScores = bench.scores(candidates, photo);
        std::size_t best = 0;
        for (std::size_t i = 1; i < photoScores.size(); ++i)
            if (photoScores[i].mean > photoScores[best].mean) best = i;
        const controller::ControllerGenome& l1l2 = candidates[best].first.genome;
        const auto handBuilt = [&](const controller::LayerSpec& spec) -> std::optional<controller::LayerGenome> {
            std::optional<controller::LayerGenome> genome;
            if (spec.name == controller::kPhototaxisLayer) genome = l1l2.layers[0];
            if (spec.name == controller::kAvoidanceLayer) genome = l1l2.layers[1];
            if (spec.name == controller::kLearningLayer) genome = evolution::latchLayer();
            if (genome && genome->shape != spec.shape) genome.reset();
            return genome;
        };
        std::vector<controller::LayerGenome> stack;
        bool others = true;
        bool newOne = false;
        for (std::size_t k = 0; k < layout.layers.size(); ++k) {
            std::optional<controller::LayerGenome> genome = handBuilt(layout.layers[k]);
            if (static_cast<int>(k) == newIndex) {
                newOne = genome.has_value();
                if (!genome) {
                    common::Rng placeholder(1);  // lesioned: never run
                    genome = evolution::randomLayer(layout.layers[k].shape, placeholder);
                }
            } else if (!genome) {
                others = false;
                break;
            }
            stack.push_back(*genome);
        }
        if (others) {
            const std::string stackName = "hand-built " + config.controller;
            ReferenceController full;
            full.name = stackName + " (" + candidates[best].first.name + ")";
            full.layoutName = "custom";
            full.layout = layout;
            full.genome.layers = stack;
            ReferenceController lesioned = full;
            lesioned.name = stackName + " without '" + stage.newLayer + "'";
            newLesioned.assign(layout.layers.size(), false);
            newLesioned[static_cast<std::size_t>(newIndex)] = true;
            lesioned.lesioned = newLesioned;
            std::vector<std::pair<ReferenceController, std::string>> list{{lesioned, "stack-without"}};
            if (newOne) list.push_back({full, "stack"});
            const std::vector<ControllerScore> scored = bench.scores(list, task);
            stage.ceilings.insert(stage.ceilings.end(), scored.begin(), scored.end());
            without = {scored.front(), stage.stationary};
            with.clear();
            if (newOne) with.push_back(scored.back());
            baseline = lesioned;
            below = stack;
        } else {
            newIndex = -1;  // compared with a robot that does not move, as a whole
        }
    }
    return {with, without, baseline, below, newIndex};
}

/// Evolvability: random new layers over the layers below, against the controller without the new layer.
void measureEvolvability(StageCheck& stage, Bench& bench, const evolution::ExperimentConfig& experiment,
                         const evolution::StagePlan& plan, const TaskCheckOptions& options, const Ceilings& ceilings)
{
    const evolution::StageConfig& config = plan.config;
    const std::size_t s = static_cast<std::size_t>(plan.index);
    const controller::ControllerLayout& layout = plan.layout;
    const TaskConfig& task = config.task;
    const bool learn = task.kind == TaskKind::Learning;
    const TrialContext& context = plan.context;
    const evolution::Aggregation aggregation = experiment.ga.aggregation;
    const std::vector<ControllerScore>& with = ceilings.with;
    const ReferenceController& baseline = ceilings.baseline;
    const std::vector<controller::LayerGenome>& below = ceilings.below;
    const int newIndex = ceilings.newIndex;
    Evolvability& ev = stage.evolvability;
    ev.aggregation = evolution::toString(aggregation);
    ev.margin = learn ? options.learnMargin : options.photoMargin;
    ev.baseline = baseline.name;
    ev.randomGenomes = options.evolvabilityGenomes;
    ev.randomTrials = options.evolvabilityTrials;
    ev.handBuiltGain = aggregation == evolution::Aggregation::Min ? stage.room.worstOf5 : stage.room.mean;
    if (with.empty()) {
        ev.selectionNoise = std::numeric_limits<double>::quiet_NaN();  // nothing hand-built with the layer
    } else {
        std::vector<const ControllerScore*> p;
        for (const ControllerScore& c : with) p.push_back(&c);
        ev.selectionNoise = noiseOf(bestBy(p, aggregation == evolution::Aggregation::Min), aggregation);
    }
    const std::vector<TrialStats>& baseStats =
        baseline.name == "stationary" ? bench.stats("stationary", task) : bench.stats(baseline.name, task);
    const double baseScore = selected(resultsOf(baseStats, options.evolvabilityTrials), aggregation);
    {
        std::vector<ReferenceController> layers;
        const controller::ControllerLayout newLayout = stage.role == LayerRole::Avoidance
            ? controller::paperLayout("L1+L2")
            : stage.role == LayerRole::Learning ? controller::paperLayout("L1+L2+L3")
                                                : layout;
        for (int g = 0; g < options.evolvabilityGenomes; ++g) {
            const std::uint64_t seed = common::deriveSeed(
                {options.seed, kNewLayerStream, static_cast<std::uint64_t>(s), static_cast<std::uint64_t>(g)});
            if (below.empty()) {
                layers.push_back(randomReference(newLayout, seed));
            } else {
                // A random new layer over the layers below, in its place (the paper's stages: on top), drawn as
                // the stage's initial population draws it (StageConfig::initialGateBias).
                const controller::ControllerLayout& stack = newIndex >= 0 ? layout : newLayout;
                const std::size_t index = newIndex >= 0 ? static_cast<std::size_t>(newIndex) : below.size();
                ReferenceController r;
                r.name = "random " + stage.newLayer;
                r.layoutName = "custom";
                r.layout = stack;
                r.genome.layers = below;
                r.genome.layers.resize(std::max(below.size(), index + 1));
                common::Rng rng(seed);
                controller::LayerGenome& fresh = r.genome.layers[index];
                fresh = evolution::randomLayer(stack.layers[index].shape, rng);
                for (const controller::Subsumption& gate : stack.subsumptions)
                    if (config.initialGateBias && gate.layer == static_cast<int>(index))
                        evolution::setGateBias(fresh, gate.gateOutput, *config.initialGateBias);
                layers.push_back(r);
            }
        }
        std::vector<const ReferenceController*> pointers;
        for (const ReferenceController& r : layers) pointers.push_back(&r);
        const auto ran = runAll(pointers, experiment.plasticity, context, options.evolvabilityTrials,
                                taskCheckTrialBase(options.seed), options.threads);
        int beat = 0;
        ev.randomBestGain = -std::numeric_limits<double>::infinity();
        for (const auto& stats : ran) {
            const double gain = selected(resultsOf(stats), aggregation) - baseScore;
            if (gain > ev.margin) ++beat;
            ev.randomBestGain = std::max(ev.randomBestGain, gain);
        }
        ev.randomBeatShare = static_cast<double>(beat) / static_cast<double>(ran.size());
    }
}

/// The mutation test: the stage's evolved controller against single breeding mutations of it.
void measureMutants(Evolvability& ev, const EvolvedController& evolved, const evolution::ExperimentConfig& experiment,
                    const evolution::StagePlan& plan, const TaskCheckOptions& options)
{
    const storage::ControllerFile& file = evolved.file;
    const evolution::StageConfig& config = plan.config;
    const TrialContext& context = plan.context;
    const evolution::Aggregation aggregation = experiment.ga.aggregation;
    ev.evolvedSource = evolved.source;
    ReferenceController original;
    original.name = "evolved";
    original.layoutName = "custom";
    original.layout = file.layout;
    original.genome = file.genome;
    std::vector<ReferenceController> all{original};
    std::vector<bool> mutableInFile;
    for (const controller::LayerSpec& spec : file.layout.layers)
        mutableInFile.push_back(std::find(config.frozen.begin(), config.frozen.end(), spec.name) ==
                                config.frozen.end());
    for (int m = 0; m < options.mutants; ++m) {
        ReferenceController mutant = original;
        mutant.name = "mutant";
        common::Rng rng(common::deriveSeed({options.seed, kMutantStream, static_cast<std::uint64_t>(m)}));
        // One breeding mutation as the GA applies it, redrawn until it changes something (p_m is per field,
        // so a draw can change nothing).
        for (int attempt = 0; attempt < 1000 && mutant.genome == original.genome; ++attempt)
            evolution::mutateGenome(mutant.genome, mutant.layout, mutableInFile, config.connectionLayers, experiment.ga,
                                    rng);
        all.push_back(mutant);
    }
    std::vector<const ReferenceController*> pointers;
    for (const ReferenceController& r : all) pointers.push_back(&r);
    const auto ran = runAll(pointers, file.plasticity, context, options.mutantTrials, taskCheckTrialBase(options.seed),
                            options.threads);
    const ControllerScore evolvedScore = scoreStats("evolved", "evolved", ran.front());
    ev.evolved = true;
    ev.evolvedRetest = selected(evolvedScore, aggregation);
    ev.evolvedNoise = noiseOf(evolvedScore, aggregation);
    ev.mutants = options.mutants;
    int better = 0, worse = 0;
    for (std::size_t m = 1; m < ran.size(); ++m) {
        const double diff = selected(resultsOf(ran[m]), aggregation) - ev.evolvedRetest;
        if (diff > ev.margin) ++better;
        if (diff < -ev.margin) ++worse;
    }
    ev.mutantImproveShare = static_cast<double>(better) / options.mutants;
    ev.mutantWorseShare = static_cast<double>(worse) / options.mutants;
}

}  // namespace taskcheck

TaskCheck runTaskCheck(const TaskCheckInput& input, const TaskCheckOptions& options)
{
    options.validate();
    const auto start = std::chrono::steady_clock::now();
    const evolution::ExperimentConfig& experiment = input.experiment;
    experiment.validate();
    TaskCheck check;
    check.experiment = experiment.name;
    check.world = experiment.world;
    check.options = options;
    taskcheck::Bench bench(experiment, options);

    const std::map<int, std::size_t> evolvedOf = evolvedStages(input);

    const std::vector<evolution::StagePlan> plans = evolution::planStages(experiment);
    for (std::size_t s = 0; s < experiment.stages.size(); ++s) {
        const evolution::StageConfig& config = experiment.stages[s];
        const int stageIndex = static_cast<int>(s);
        StageCheck stage;
        stage.index = stageIndex;
        stage.name = config.name;
        stage.layout = config.controller;
        stage.task = config.task;
        const evolution::StagePlan& plan = plans[s];
        stage.role = taskcheck::roleOf(plan.layout, plan.mutableLayers, stage.newLayer);
        taskcheck::measureChance(stage, bench, experiment, plan, options);
        const taskcheck::Ceilings ceilings = taskcheck::measureCeilings(stage, bench, experiment, plan);
        stage.room = roomOf(ceilings.with, ceilings.without);
        taskcheck::measureEvolvability(stage, bench, experiment, plan, options, ceilings);
        if (evolvedOf.count(stageIndex))
            taskcheck::measureMutants(stage.evolvability, input.evolved[evolvedOf.at(stageIndex)], experiment, plan,
                                      options);
        check.stages.push_back(stage);
    }

    sim::WorldConfig world = experiment.world;
    world.obstacleCount = 0;
    for (const evolution::StageConfig& stage : experiment.stages)
        world.obstacleCount = std::max(world.obstacleCount, stage.task.obstacles);
    check.placement =
        sim::placementStress(world, options.placementLayouts, common::deriveSeed({options.seed, kPlacementStream}));
    check.criteria = evaluateCriteria(check.stages, check.placement);
    check.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return check;
}

}  // namespace study
