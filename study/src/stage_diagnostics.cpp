// study/src/stage_diagnostics.cpp: convergence, gate use and distance from the hand-built layer, per run.
#include "study/stage_diagnostics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "common/rng.h"
#include "controller/layered_controller.h"
#include "evolution/operators.h"
#include "evolution/reference_controllers.h"
#include "evolution/reference_layers.h"
#include "evolution/stage_plan.h"
#include "evolution/summary.h"
#include "evolution/task.h"
#include "evolution/trial_score.h"
#include "storage/controller_file.h"
#include "storage/json_text.h"
#include "storage/output_folder.h"
#include "study/task_check_steps.h"

namespace study {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr std::uint64_t kShadowLifeStream = 0x5348;        // the hand-built controller's plastic weights, per trial
constexpr std::uint64_t kReliabilityLayerStream = 0x524c;  // selection reliability: random new layer g
constexpr std::uint64_t kReliabilityDrawStream = 0x5244;   // selection reliability: draws 1, 2 and the truth (3)

/// The hand-built layer of the new layer's role, by the layer's position in the paper's stack.
std::pair<std::string, controller::LayerGenome> referenceLayer(std::size_t layerIndex)
{
    if (layerIndex == 0) return {"follower", evolution::followerLayer()};
    if (layerIndex == 1) return {"skirting", evolution::skirtingLayer()};
    return {"latch", evolution::latchLayer()};
}

/// Runs the hand-built controller beside the evolved one on the evolved one's inputs, step by step.
class ShadowObserver : public evolution::StepObserver {
public:
    ShadowObserver(const controller::Controller& shadow, std::uint64_t trialSeed)
        : m_shadow(shadow), m_state(controller::makeState(shadow)), m_trialSeed(trialSeed)
    {}
    void onStart(const sim::World&) override
    {
        common::Rng rng(common::deriveSeed({m_trialSeed, kShadowLifeStream}));
        controller::resetLife(m_shadow, m_state, rng);
    }
    void onStep(const evolution::StepView& view) override
    {
        const std::size_t n = static_cast<std::size_t>(m_shadow.layout().externalInputs);
        const controller::ControlOutput out = controller::step(m_shadow, m_state, {view.external, n});
        distance += 0.5 * (std::abs(view.output.left - out.left) + std::abs(view.output.right - out.right));
        const int motor = m_shadow.layout().motorLayer;
        if (view.output.drivingLayer != motor) ++driven;
        if (out.drivingLayer != motor) ++referenceDriven;
        ++steps;
    }
    double distance = 0.0;
    long driven = 0;
    long referenceDriven = 0;
    long steps = 0;

private:
    const controller::Controller& m_shadow;
    controller::ControllerState m_state;
    std::uint64_t m_trialSeed;
};

/// Stages that evolve one new top layer: a one-layer layout, or every layer but the top one frozen.
bool evolvesNewTopLayer(const evolution::StagePlan& plan)
{
    const std::vector<bool>& mutableLayers = plan.mutableLayers;
    if (mutableLayers.size() == 1) return true;
    if (!plan.layout.connectionPairs.empty()) return false;
    for (std::size_t i = 0; i + 1 < mutableLayers.size(); ++i)
        if (mutableLayers[i]) return false;
    return mutableLayers.back();
}

StageRunDiagnostic diagnoseRun(const StudyFolder& folder, int stageIndex, int run, int trials, std::uint64_t seed)
{
    StageRunDiagnostic d;
    d.run = run;
    const std::vector<storage::GenerationRow>& rows = folder.runs.at(static_cast<std::size_t>(run));
    const storage::GenerationRow* last = nullptr;
    for (const storage::GenerationRow& row : rows)
        if (row.stage == stageIndex && (!last || row.generation > last->generation)) last = &row;
    if (!last)
        throw common::Error(storage::runFolderPath(folder.dir, run) + "/generations.csv: no row of stage " +
                            std::to_string(stageIndex));
    d.best = last->best;
    d.mean = last->mean;
    d.worst = last->worst;

    const std::string path = storage::stageBestPath(storage::runFolderPath(folder.dir, run), stageIndex);
    const storage::ControllerFile file = storage::loadController(path);
    const controller::Controller evolved = controller::Controller::build(file.layout, file.genome, file.plasticity);
    controller::ControllerGenome shadowGenome = file.genome;
    shadowGenome.layers.back() = referenceLayer(file.layout.layers.size() - 1).second;
    const controller::Controller shadow = controller::Controller::build(file.layout, shadowGenome, file.plasticity);
    const evolution::TrialContext context = evolution::planStage(folder.experiment, stageIndex).context;

    std::vector<evolution::TrialResult> results;
    double distance = 0.0;
    long driven = 0, referenceDriven = 0, steps = 0;
    for (int t = 0; t < trials; ++t) {
        const std::uint64_t trialSeed =
            common::deriveSeed({seed, static_cast<std::uint64_t>(stageIndex), static_cast<std::uint64_t>(t)});
        ShadowObserver observer(shadow, trialSeed);
        results.push_back(evolution::runTrial(evolved, context, trialSeed, &observer));
        distance += observer.distance;
        driven += observer.driven;
        referenceDriven += observer.referenceDriven;
        steps += observer.steps;
    }
    const evolution::TrialScore score = evolution::scoreTrials(results, /*fullGroupsOnly=*/false);
    d.retestMean = score.mean;
    d.retestWorstOf5 = score.worstOf5Mean;
    const double n = static_cast<double>(std::max(steps, 1L));
    const bool gated = !file.layout.subsumptions.empty();
    d.drivenShare = gated ? static_cast<double>(driven) / n : kNan;
    d.referenceDrivenShare = gated ? static_cast<double>(referenceDriven) / n : kNan;
    d.wheelDistance = distance / n;
    return d;
}

double median(const std::vector<double>& v) { return evolution::summarizeFinite(v).median; }

}  // namespace

std::vector<StageDiagnostics> diagnoseStages(const StudyFolder& folder, int trials, std::uint64_t seed, int threads)
{
    std::vector<StageDiagnostics> out;
    const std::vector<evolution::StagePlan> plans = evolution::planStages(folder.experiment);
    for (std::size_t s = 0; s < folder.experiment.stages.size(); ++s) {
        const evolution::StageConfig& stage = folder.experiment.stages[s];
        const controller::ControllerLayout& layout = plans[s].layout;
        if (!evolvesNewTopLayer(plans[s])) continue;
        StageDiagnostics d;
        d.stage = static_cast<int>(s);
        d.name = stage.name;
        d.layout = stage.controller;
        d.newLayer = layout.layers.back().name;
        d.reference = referenceLayer(layout.layers.size() - 1).first;
        const int runs = static_cast<int>(folder.runs.size());
        d.runs.resize(static_cast<std::size_t>(runs));
        std::vector<std::string> errors(static_cast<std::size_t>(runs));
        const int workers = std::clamp(threads, 1, std::max(runs, 1));
        // Run r writes only slot r, and its trials do not depend on the split.
        const auto work = [&](int first) {
            for (int r = first; r < runs; r += workers) {
                try {
                    d.runs[static_cast<std::size_t>(r)] = diagnoseRun(folder, d.stage, r, trials, seed);
                } catch (const std::exception& e) {
                    errors[static_cast<std::size_t>(r)] = e.what();
                }
            }
        };
        std::vector<std::thread> pool;
        for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
        work(0);
        for (std::thread& thread : pool) thread.join();
        for (const std::string& e : errors)
            if (!e.empty()) throw common::Error(e);
        out.push_back(std::move(d));
    }
    return out;
}

std::string formatStageDiagnostics(const std::vector<StageDiagnostics>& stages)
{
    std::ostringstream out;
    char line[256];
    for (const StageDiagnostics& s : stages) {
        out << "stage " << s.stage << " '" << s.name << "' (" << s.layout << "), new layer '" << s.newLayer
            << "' against the hand-built '" << s.reference << "'\n";
        std::snprintf(line, sizeof line, "  %4s %9s %9s %9s %9s %9s %8s %8s %8s\n", "run", "best", "pop mean", "worst",
                      "re mean", "re w5", "drives", "ref drv", "wheel d");
        out << line;
        std::vector<double> cols[8];
        for (const StageRunDiagnostic& r : s.runs) {
            std::snprintf(line, sizeof line, "  %4d %9.3f %9.3f %9.3f %9.3f %9.3f %8.3f %8.3f %8.3f\n", r.run, r.best,
                          r.mean, r.worst, r.retestMean, r.retestWorstOf5, r.drivenShare, r.referenceDrivenShare,
                          r.wheelDistance);
            out << line;
            const double values[8] = {
                r.best,         r.mean, r.worst, r.retestMean, r.retestWorstOf5, r.drivenShare, r.referenceDrivenShare,
                r.wheelDistance};
            for (int k = 0; k < 8; ++k) cols[k].push_back(values[k]);
        }
        std::snprintf(line, sizeof line, "  %4s %9.3f %9.3f %9.3f %9.3f %9.3f %8.3f %8.3f %8.3f\n", "med",
                      median(cols[0]), median(cols[1]), median(cols[2]), median(cols[3]), median(cols[4]),
                      median(cols[5]), median(cols[6]), median(cols[7]));
        out << line;
    }
    out << "(best, pop mean, worst: the stage's last generation; re mean, re w5: the stage best on fresh trials of its "
           "task, mean and worst-of-5; drives: share of steps a layer above the motor layer drove; ref drv: the same "
           "for the hand-built layer on the same inputs; wheel d: mean (|dl| + |dr|) / 2 between the two)\n";
    return out.str();
}

nlohmann::json toJson(const std::vector<StageDiagnostics>& stages)
{
    nlohmann::json out = nlohmann::json::array();
    for (const StageDiagnostics& s : stages) {
        nlohmann::json runs = nlohmann::json::array();
        for (const StageRunDiagnostic& r : s.runs)
            runs.push_back({{"run", r.run},
                            {"best", storage::finiteOrNull(r.best)},
                            {"mean", storage::finiteOrNull(r.mean)},
                            {"worst", storage::finiteOrNull(r.worst)},
                            {"retestMean", storage::finiteOrNull(r.retestMean)},
                            {"retestWorstOf5", storage::finiteOrNull(r.retestWorstOf5)},
                            {"drivenShare", storage::finiteOrNull(r.drivenShare)},
                            {"referenceDrivenShare", storage::finiteOrNull(r.referenceDrivenShare)},
                            {"wheelDistance", storage::finiteOrNull(r.wheelDistance)}});
        out.push_back({{"stage", s.stage},
                       {"name", s.name},
                       {"layout", s.layout},
                       {"newLayer", s.newLayer},
                       {"reference", s.reference},
                       {"runs", runs}});
    }
    return out;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y)
{
    const std::size_t n = x.size();
    if (n < 2 || y.size() != n) return kNan;
    const auto ranks = [n](const std::vector<double>& v) {
        std::vector<std::size_t> order(n);
        for (std::size_t i = 0; i < n; ++i) order[i] = i;
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
        std::vector<double> r(n);
        for (std::size_t i = 0; i < n;) {
            std::size_t j = i;
            while (j + 1 < n && v[order[j + 1]] == v[order[i]]) ++j;
            for (std::size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * static_cast<double>(i + j) + 1.0;
            i = j + 1;
        }
        return r;
    };
    const std::vector<double> rx = ranks(x), ry = ranks(y);
    double mx = 0.0, my = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        mx += rx[i];
        my += ry[i];
    }
    mx /= static_cast<double>(n);
    my /= static_cast<double>(n);
    double sxy = 0.0, sxx = 0.0, syy = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        sxy += (rx[i] - mx) * (ry[i] - my);
        sxx += (rx[i] - mx) * (rx[i] - mx);
        syy += (ry[i] - my) * (ry[i] - my);
    }
    return sxx > 0.0 && syy > 0.0 ? sxy / std::sqrt(sxx * syy) : kNan;
}

namespace {

/// The aggregation's expectation over consecutive groups of `size` trials (a shorter last group counts).
double groupedAggregate(const std::vector<evolution::TrialResult>& trials, int size, evolution::Aggregation rule)
{
    double sum = 0.0;
    int groups = 0;
    for (std::size_t begin = 0; begin < trials.size(); begin += static_cast<std::size_t>(size)) {
        const std::size_t end = std::min(trials.size(), begin + static_cast<std::size_t>(size));
        sum += evolution::aggregate(
            std::vector<evolution::TrialResult>(trials.begin() + static_cast<std::ptrdiff_t>(begin),
                                                trials.begin() + static_cast<std::ptrdiff_t>(end)),
            rule);
        ++groups;
    }
    return groups ? sum / groups : kNan;
}

ReliabilityRun reliabilityRun(const StudyFolder& folder, const std::vector<evolution::StagePlan>& plans, std::size_t s,
                              int run, int genomes, int truthTrials, std::uint64_t seed, int threads)
{
    using evolution::ReferenceController;
    const evolution::StagePlan& plan = plans[s];
    const storage::ControllerFile file =
        storage::loadController(storage::stageBestPath(storage::runFolderPath(folder.dir, run), plan.index));
    const std::size_t top = file.layout.layers.size() - 1;
    std::vector<ReferenceController> layers;
    for (int g = 0; g < genomes; ++g) {
        ReferenceController r;
        r.name = "random";
        r.layoutName = "custom";
        r.layout = file.layout;
        r.genome = file.genome;
        common::Rng rng(common::deriveSeed({seed, kReliabilityLayerStream, s, static_cast<std::uint64_t>(g)}));
        controller::LayerGenome& fresh = r.genome.layers[top];
        fresh = evolution::randomLayer(file.layout.layers[top].shape, rng);
        // As the stage's initial population draws a fresh layer (StageConfig::initialGateBias on its fresh gates).
        for (const controller::Subsumption& gate : plan.freshGates)
            if (plan.config.initialGateBias && gate.layer == static_cast<int>(top))
                evolution::setGateBias(fresh, gate.gateOutput, *plan.config.initialGateBias);
        layers.push_back(r);
    }
    // The lower layers alone, in the previous stage's layout when it is this one's without the top layer.
    bool hasLower = s > 0 && plans[s - 1].layout.layers.size() == top;
    for (std::size_t k = 0; hasLower && k < top; ++k)
        hasLower = plans[s - 1].layout.layers[k].name == file.layout.layers[k].name;
    ReferenceController lower;
    if (hasLower) {
        lower.name = "lower";
        lower.layoutName = "custom";
        lower.layout = plans[s - 1].layout;
        lower.genome.layers.assign(file.genome.layers.begin(), file.genome.layers.end() - 1);
    }
    std::vector<const ReferenceController*> pointers;
    for (const ReferenceController& r : layers) pointers.push_back(&r);
    const int drawTrials = folder.experiment.ga.trials;
    const auto draw = [&](std::uint64_t d, int trials, const std::vector<const ReferenceController*>& who) {
        return taskcheck::runAll(who, file.plasticity, plan.context, trials,
                                 common::deriveSeed({seed, kReliabilityDrawStream, s, d}), threads);
    };
    const auto one = draw(1, drawTrials, pointers);
    const auto two = draw(2, drawTrials, pointers);
    const auto truth = draw(3, truthTrials, pointers);
    const evolution::Aggregation rule = folder.experiment.ga.aggregation;
    std::vector<double> a1, a2, m1, m2, tMean, tAgg;
    for (std::size_t g = 0; g < layers.size(); ++g) {
        const auto r1 = taskcheck::resultsOf(one[g]), r2 = taskcheck::resultsOf(two[g]),
                   rt = taskcheck::resultsOf(truth[g]);
        a1.push_back(evolution::aggregate(r1, rule));
        a2.push_back(evolution::aggregate(r2, rule));
        m1.push_back(evolution::aggregate(r1, evolution::Aggregation::Mean));
        m2.push_back(evolution::aggregate(r2, evolution::Aggregation::Mean));
        tMean.push_back(evolution::aggregate(rt, evolution::Aggregation::Mean));
        tAgg.push_back(groupedAggregate(rt, drawTrials, rule));
    }
    ReliabilityRun out;
    out.run = run;
    out.drawVsDraw = spearman(a1, a2);
    out.drawVsDrawMean = spearman(m1, m2);
    out.drawVsTruthMean = spearman(a1, tMean);
    out.drawVsTruthAggregation = spearman(a1, tAgg);
    out.absentShare = kNan;
    if (hasLower) {
        const auto base = draw(1, drawTrials, {&lower});
        int absent = 0;
        for (const auto& stats : one) {
            bool same = true;
            for (std::size_t t = 0; same && t < stats.size(); ++t)
                same = stats[t].result.fitness == base[0][t].result.fitness;
            absent += same ? 1 : 0;
        }
        out.absentShare = static_cast<double>(absent) / genomes;
    }
    out.touchNothingShare = kNan;
    if (plan.config.task.kind == evolution::TaskKind::Learning) {
        int none = 0;
        for (const auto& stats : one) {
            bool touched = false;
            for (const taskcheck::TrialStats& t : stats)
                touched = touched || t.result.rightTouches + t.result.wrongTouches > 0;
            none += touched ? 0 : 1;
        }
        out.touchNothingShare = static_cast<double>(none) / genomes;
    }
    return out;
}

}  // namespace

std::vector<StageReliability> selectionReliability(const StudyFolder& folder, int genomes, int truthTrials,
                                                   std::uint64_t seed, int threads)
{
    std::vector<StageReliability> out;
    const std::vector<evolution::StagePlan> plans = evolution::planStages(folder.experiment);
    for (std::size_t s = 0; s < plans.size(); ++s) {
        if (!evolvesNewTopLayer(plans[s])) continue;
        StageReliability r;
        r.stage = static_cast<int>(s);
        r.name = plans[s].config.name;
        r.aggregation = evolution::toString(folder.experiment.ga.aggregation);
        r.genomes = genomes;
        r.drawTrials = folder.experiment.ga.trials;
        r.truthTrials = truthTrials;
        for (int run = 0; run < static_cast<int>(folder.runs.size()); ++run)
            r.runs.push_back(reliabilityRun(folder, plans, s, run, genomes, truthTrials, seed, threads));
        out.push_back(std::move(r));
    }
    return out;
}

std::string formatSelectionReliability(const std::vector<StageReliability>& stages)
{
    std::ostringstream out;
    char line[256];
    for (const StageReliability& s : stages) {
        out << "stage " << s.stage << " '" << s.name << "', generation 0: " << s.genomes
            << " random new layers, two draws of " << s.drawTrials << " trials and a truth of " << s.truthTrials
            << " (aggregation " << s.aggregation << ")\n";
        std::snprintf(line, sizeof line, "  %4s %9s %9s %9s %9s %9s %9s\n", "run", "d1~d2", "mean~", "d1~tMean",
                      "d1~tAgg", "absent", "no-touch");
        out << line;
        std::vector<double> cols[6];
        for (const ReliabilityRun& r : s.runs) {
            const double v[6] = {r.drawVsDraw,  r.drawVsDrawMean,   r.drawVsTruthMean, r.drawVsTruthAggregation,
                                 r.absentShare, r.touchNothingShare};
            std::snprintf(line, sizeof line, "  %4d %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f\n", r.run, v[0], v[1], v[2],
                          v[3], v[4], v[5]);
            out << line;
            for (int k = 0; k < 6; ++k) cols[k].push_back(v[k]);
        }
        std::snprintf(line, sizeof line, "  %4s %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f\n", "med", median(cols[0]),
                      median(cols[1]), median(cols[2]), median(cols[3]), median(cols[4]), median(cols[5]));
        out << line;
    }
    out << "(Spearman rank correlations: d1~d2 the aggregation on draw 1 vs draw 2; mean~ the same for the draws' "
           "means; d1~tMean, d1~tAgg draw 1's aggregation vs the truth's mean and aggregation; absent: share whose "
           "draw-1 trials all equal the lower layers alone; no-touch: LEARN, share touching nothing on draw 1)\n";
    return out.str();
}

nlohmann::json toJson(const std::vector<StageReliability>& stages)
{
    nlohmann::json out = nlohmann::json::array();
    for (const StageReliability& s : stages) {
        nlohmann::json runs = nlohmann::json::array();
        for (const ReliabilityRun& r : s.runs)
            runs.push_back({{"run", r.run},
                            {"drawVsDraw", storage::finiteOrNull(r.drawVsDraw)},
                            {"drawVsDrawMean", storage::finiteOrNull(r.drawVsDrawMean)},
                            {"drawVsTruthMean", storage::finiteOrNull(r.drawVsTruthMean)},
                            {"drawVsTruthAggregation", storage::finiteOrNull(r.drawVsTruthAggregation)},
                            {"absentShare", storage::finiteOrNull(r.absentShare)},
                            {"touchNothingShare", storage::finiteOrNull(r.touchNothingShare)}});
        out.push_back({{"stage", s.stage},
                       {"name", s.name},
                       {"aggregation", s.aggregation},
                       {"genomes", s.genomes},
                       {"drawTrials", s.drawTrials},
                       {"truthTrials", s.truthTrials},
                       {"runs", runs}});
    }
    return out;
}

}  // namespace study
