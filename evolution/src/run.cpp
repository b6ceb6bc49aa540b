// evolution/src/run.cpp: the generation loop of one run, as a resumable state machine.
#include "evolution/run.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/rng.h"
#include "evolution/ga.h"
#include "evolution/operators.h"
#include "evolution/trial_score.h"

namespace evolution {

namespace {

using controller::ControllerGenome;
using controller::ControllerLayout;

const StageConfig& stageOf(const ExperimentConfig& experiment, int stage)
{
    return experiment.stages[static_cast<std::size_t>(stage)];
}

const StagePlan& planOf(const std::vector<StagePlan>& plans, int stage)
{
    return plans[static_cast<std::size_t>(stage)];
}

}  // namespace

std::vector<ControllerGenome> initialPopulation(const ExperimentConfig& experiment, const StagePlan& plan,
                                                const RunState& state)
{
    const int s = plan.index;
    const StageConfig& stage = plan.config;
    const ControllerLayout& layout = plan.layout;
    const int n = experiment.ga.population;
    if (stage.inherit == Inherit::Population) return state.population;  // carried over by endStage

    const ControllerGenome* parent = stage.inherit == Inherit::Best ? &state.finished.back().best : nullptr;
    const std::vector<controller::Subsumption> gates =
        stage.initialGateBias ? plan.freshGates : std::vector<controller::Subsumption>{};
    std::vector<ControllerGenome> population(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        common::Rng rng(common::deriveSeed({initSeed(state.seed, s), static_cast<std::uint64_t>(i)}));
        ControllerGenome& genome = population[static_cast<std::size_t>(i)];
        for (std::size_t k = 0; k < layout.layers.size(); ++k) {
            const controller::LayerGenome fresh =
                randomLayer(layout.layers[k].shape, rng);  // drawn always: stable streams
            const int from = plan.inheritedFrom[k];
            genome.layers.push_back(parent && from >= 0 ? parent->layers[static_cast<std::size_t>(from)] : fresh);
        }
        for (const controller::Subsumption& gate : gates)
            setGateBias(genome.layers[static_cast<std::size_t>(gate.layer)], gate.gateOutput, *stage.initialGateBias);
        for (const auto& [from, to] : layout.connectionPairs) {
            const controller::ConnectionLayer* inherited = nullptr;
            if (parent) {
                for (const controller::ConnectionLayer& c : parent->connectionLayers)
                    if (c.fromLayer == from && c.toLayer == to) inherited = &c;
            }
            controller::ConnectionLayer empty;
            empty.fromLayer = from;
            empty.toLayer = to;
            genome.connectionLayers.push_back(inherited ? *inherited : empty);  // [P] empty at the start
        }
    }
    return population;
}

namespace {

double median(std::vector<double> values)
{
    if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::sort(values.begin(), values.end());
    const std::size_t mid = values.size() / 2;
    return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

GenerationStats computeStats(const RunState& state, const std::vector<Evaluation>& evaluations,
                             const std::vector<ControllerGenome>& population, int bestIndex)
{
    GenerationStats stats;
    stats.run = state.run;
    stats.stage = state.stage;
    stats.generation = state.generation;
    std::vector<double> finite;
    for (const Evaluation& e : evaluations) {
        if (std::isfinite(e.fitness))
            finite.push_back(e.fitness);
        else
            ++stats.nonFinite;
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    stats.best = finite.empty() ? nan : *std::max_element(finite.begin(), finite.end());
    stats.worst = finite.empty() ? nan : *std::min_element(finite.begin(), finite.end());
    double sum = 0.0;
    for (double f : finite) sum += f;
    stats.mean = finite.empty() ? nan : sum / static_cast<double>(finite.size());
    stats.median = median(finite);
    const TrialMeans best = trialMeans(evaluations[static_cast<std::size_t>(bestIndex)].trials);
    stats.bestMeanDistance = best.distance;
    stats.bestRightTouches = best.rightTouches;
    stats.bestWrongTouches = best.wrongTouches;
    stats.bestCollisions = best.collisions;
    if (!population.empty()) {
        stats.meanConnections.assign(population.front().connectionLayers.size(), 0.0);
        for (const ControllerGenome& genome : population) {
            for (std::size_t c = 0; c < genome.connectionLayers.size(); ++c)
                stats.meanConnections[c] += static_cast<double>(genome.connectionLayers[c].connections.size());
        }
        for (double& m : stats.meanConnections) m /= static_cast<double>(population.size());
    }
    return stats;
}

// `done`: the last generation's retestAt re-tests of the same genome, if it had them (the same trials: reused).
void endStage(const ExperimentConfig& experiment, const StagePlan& plan, RunState& state, Evaluator& evaluator,
              Reporter& reporter, const std::vector<GenerationRetest>& done = {})
{
    StageResult result = *state.current;
    for (int r = 0; r < static_cast<int>(plan.retests.size()); ++r)
        result.retests.push_back(r < static_cast<int>(done.size())
                                     ? done[static_cast<std::size_t>(r)].result
                                     : runRetest(experiment, plan, result.best, r, state.seed, evaluator));
    state.finished.push_back(result);
    state.current.reset();
    reporter.onStageEnd(state, result);
    ++state.stage;
    state.generation = 0;
    state.stopStreak = 0;
    // An incremental next stage carries this population on; any other starts afresh.
    const bool carry = state.stage < static_cast<int>(experiment.stages.size()) &&
        stageOf(experiment, state.stage).inherit == Inherit::Population;
    if (!carry) state.population.clear();
}

// Breeding can change nothing in a stage whose every layer is frozen, with no connection layers to grow, that starts
// from clones (evolve --base-layers covering the stage's controller): its generations would evaluate N copies
// of one genome again and again. Such a stage is skipped (docs/REFERENCE.md, `--base-layers`).
bool nothingToEvolve(const StagePlan& plan, const std::vector<ControllerGenome>& population)
{
    if (plan.config.connectionLayers || population.empty()) return false;
    for (const bool isMutable : plan.mutableLayers)
        if (isMutable) return false;
    return std::all_of(population.begin(), population.end(),
                       [&](const ControllerGenome& g) { return g == population.front(); });
}

// Ends such a stage after 0 generations: its result is the genome, scored once on generation 0's trials (what every
// clone would have scored there); its re-tests run as usual. No generations.csv row: no generation ran.
void skipStage(const ExperimentConfig& experiment, const StagePlan& plan, RunState& state, Evaluator& evaluator,
               Reporter& reporter)
{
    std::vector<ControllerGenome> genomes{state.population.front()};
    EvaluationBatch batch;
    batch.layout = &plan.layout;
    batch.genomes = &genomes;
    batch.plasticity = experiment.plasticity;
    batch.context = plan.context;
    batch.aggregation = experiment.ga.aggregation;
    for (int t = 0; t < experiment.ga.trials; ++t) batch.trialSeeds.push_back(trialSeed(state.seed, state.stage, 0, t));
    std::vector<Evaluation> evaluations;
    evaluator.evaluate(batch, evaluations);
    state.evaluations += static_cast<std::int64_t>(batch.trialSeeds.size());
    StageResult result;
    result.stage = state.stage;
    result.best = genomes.front();
    result.bestFitness = evaluations.front().fitness;
    result.finalMean = evaluations.front().fitness;
    result.bestTrials = evaluations.front().trials;
    result.bestTrialSeeds = batch.trialSeeds;
    result.generations = 0;
    state.current = result;
    endStage(experiment, plan, state, evaluator, reporter);
}

bool sameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// The census of a generation (GenerationStats' absentEquivalent, newLayerDriveShare, touchNothing). The baseline is
// genome 0 with its new layers lesioned, scored on the generation's own trial seeds by the same evaluator: no GA
// stream is drawn from and no fitness changes; its trials are not counted in the run's evaluations.
void takeCensus(const StagePlan& plan, const EvaluationBatch& batch, const std::optional<LayerCensus>& census,
                const std::vector<Evaluation>& evaluations, Evaluator& evaluator, GenerationStats& stats)
{
    if (plan.context.task.kind == TaskKind::Learning) {
        stats.touchNothing = 0;
        for (const Evaluation& e : evaluations)
            stats.touchNothing += std::all_of(e.trials.begin(), e.trials.end(), [](const TrialResult& t) {
                return t.rightTouches == 0 && t.wrongTouches == 0;
            });
    }
    if (!census) return;
    std::vector<ControllerGenome> lowerAlone{batch.genomes->front()};
    EvaluationBatch baselineBatch = batch;
    baselineBatch.genomes = &lowerAlone;
    baselineBatch.lesioned = census->lesioned;
    std::vector<Evaluation> baseline;
    evaluator.evaluate(baselineBatch, baseline);
    const std::vector<TrialResult>& lower = baseline.front().trials;
    stats.absentEquivalent = 0;
    std::int64_t driven = 0;
    for (const Evaluation& e : evaluations) {
        bool same = e.trials.size() == lower.size();
        for (std::size_t t = 0; same && t < lower.size(); ++t) same = sameAsBaseline(e.trials[t], lower[t]);
        stats.absentEquivalent += same;
        for (const TrialResult& t : e.trials) driven += t.countedDriverSteps;
    }
    if (census->drivers != 0 && !evaluations.empty()) {
        const double steps = static_cast<double>(evaluations.size()) * static_cast<double>(batch.trialSeeds.size()) *
            static_cast<double>(plan.context.task.steps);
        stats.newLayerDriveShare = static_cast<double>(driven) / steps;
    }
}

}  // namespace

bool sameAsBaseline(const TrialResult& trial, const TrialResult& baseline)
{
    return trial.countedDriverSteps == 0 && sameBits(trial.fitness, baseline.fitness) &&
        sameBits(trial.meanDistance, baseline.meanDistance) && trial.rightTouches == baseline.rightTouches &&
        trial.wrongTouches == baseline.wrongTouches && trial.collisions == baseline.collisions &&
        trial.target == baseline.target;
}

std::optional<LayerCensus> layerCensus(const StagePlan& plan, const std::vector<ControllerGenome>& population)
{
    const std::vector<bool>& isNew = plan.mutableLayers;
    const bool anyNew = std::find(isNew.begin(), isNew.end(), true) != isNew.end();
    const bool anyFrozen = std::find(isNew.begin(), isNew.end(), false) != isNew.end();
    if (!anyNew || !anyFrozen || population.empty()) return std::nullopt;
    // The baseline is one genome's frozen part: every genome must share it (inherited, or given as base layers).
    const ControllerGenome& first = population.front();
    for (const ControllerGenome& genome : population) {
        if (genome.connectionLayers != first.connectionLayers || genome.layers.size() != isNew.size())
            return std::nullopt;
        for (std::size_t k = 0; k < isNew.size(); ++k)
            if (!isNew[k] && !(genome.layers[k] == first.layers[k])) return std::nullopt;
    }
    LayerCensus census;
    census.lesioned = isNew;
    const controller::ControllerLayout& layout = plan.layout;
    const auto markDriver = [&](int layer) {
        if (layer >= 0 && layer < 64 && isNew[static_cast<std::size_t>(layer)])
            census.drivers |= std::uint64_t{1} << layer;
    };
    markDriver(layout.motorLayer);
    for (const controller::Subsumption& s : layout.subsumptions) markDriver(s.layer);
    return census;
}

void ReporterList::onGenerationStart(const RunState& state)
{
    for (Reporter* r : m_reporters) r->onGenerationStart(state);
}

void ReporterList::onEvaluated(const RunState& state, const std::vector<Evaluation>& evaluations)
{
    for (Reporter* r : m_reporters) r->onEvaluated(state, evaluations);
}

void ReporterList::onGenerationEnd(const RunState& state, const GenerationStats& stats)
{
    for (Reporter* r : m_reporters) r->onGenerationEnd(state, stats);
}

void ReporterList::onStageEnd(const RunState& state, const StageResult& result)
{
    for (Reporter* r : m_reporters) r->onStageEnd(state, result);
}

bool ReporterList::wantsLayerCensus() const
{
    return std::any_of(m_reporters.begin(), m_reporters.end(), [](const Reporter* r) { return r->wantsLayerCensus(); });
}

RunState startRun(const ExperimentConfig& experiment, int run)
{
    RunState state;
    state.run = run;
    state.seed = runSeed(experiment.seed, run);
    return state;
}

bool stepRun(const ExperimentConfig& experiment, RunState& state, Evaluator& evaluator, Reporter& reporter)
{
    if (state.done(experiment)) return false;
    return stepRun(experiment, planStages(experiment), state, evaluator, reporter);
}

bool stepRun(const ExperimentConfig& experiment, const std::vector<StagePlan>& plans, RunState& state,
             Evaluator& evaluator, Reporter& reporter)
{
    if (state.done(experiment)) return false;
    const auto start = std::chrono::steady_clock::now();
    const StagePlan& plan = planOf(plans, state.stage);
    const StageConfig& stage = plan.config;
    const ControllerLayout& layout = plan.layout;
    // A population already present at generation 0 was carried over by endStage (inherit: population) or
    // set by the caller (a run started from ready-evolved layers); otherwise the stage draws its own.
    if (state.generation == 0 && state.population.empty())
        state.population = initialPopulation(experiment, plan, state);
    if (state.generation == 0 && nothingToEvolve(plan, state.population)) {
        skipStage(experiment, plan, state, evaluator, reporter);
        return true;
    }
    reporter.onGenerationStart(state);

    EvaluationBatch batch;
    batch.layout = &layout;
    batch.genomes = &state.population;
    batch.plasticity = experiment.plasticity;
    batch.context = plan.context;
    batch.aggregation = experiment.ga.aggregation;
    for (int t = 0; t < experiment.ga.trials; ++t)
        batch.trialSeeds.push_back(trialSeed(state.seed, state.stage, state.generation, t));
    // Only asked for (a generations.csv of the version with the census): otherwise nothing extra runs.
    const std::optional<LayerCensus> census =
        reporter.wantsLayerCensus() ? layerCensus(plan, state.population) : std::nullopt;
    if (census) batch.context.countedDrivers = census->drivers;
    std::vector<Evaluation> evaluations;
    evaluator.evaluate(batch, evaluations);
    state.evaluations += static_cast<std::int64_t>(evaluations.size() * batch.trialSeeds.size());
    reporter.onEvaluated(state, evaluations);

    std::vector<double> fitness;
    for (const Evaluation& e : evaluations) fitness.push_back(e.fitness);
    const int bestIndex = rankPopulation(fitness).front();
    GenerationStats stats = computeStats(state, evaluations, state.population, bestIndex);
    stats.evaluations = state.evaluations;
    if (reporter.wantsLayerCensus()) takeCensus(plan, batch, census, evaluations, evaluator, stats);

    StageResult current;
    current.stage = state.stage;
    current.best = state.population[static_cast<std::size_t>(bestIndex)];
    current.bestFitness = fitness[static_cast<std::size_t>(bestIndex)];
    current.finalMean = stats.mean;
    current.bestTrials = evaluations[static_cast<std::size_t>(bestIndex)].trials;
    current.bestTrialSeeds = batch.trialSeeds;
    current.generations = state.generation + 1;
    state.current = current;
    // retestAt: this generation's rank 1 on the stage's re-tests, with the final re-test's seeds (no GA stream).
    if (std::binary_search(experiment.retestAt.begin(), experiment.retestAt.end(), state.generation)) {
        for (int r = 0; r < static_cast<int>(plan.retests.size()); ++r)
            stats.retests.push_back(runGenerationRetest(experiment, plan, current.best, r, state.seed, evaluator));
    }

    if (stage.stopRule && stats.best >= stage.stopRule->threshold)
        ++state.stopStreak;
    else
        state.stopStreak = 0;
    const bool lastGeneration = state.generation + 1 >= stage.generations ||
        (stage.stopRule && state.stopStreak >= stage.stopRule->generations);

    breed(state.population, fitness, layout, plan.mutableLayers, stage.connectionLayers, experiment.ga,
          breedSeed(state.seed, state.stage, state.generation));
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++state.completedGenerations;
    ++state.generation;
    if (lastGeneration) endStage(experiment, plan, state, evaluator, reporter, stats.retests);
    reporter.onGenerationEnd(state, stats);
    return true;
}

void finishRun(const ExperimentConfig& experiment, RunState& state, Evaluator& evaluator, Reporter& reporter)
{
    const std::vector<StagePlan> plans = planStages(experiment);
    while (stepRun(experiment, plans, state, evaluator, reporter)) {}
}

RetestResult runRetest(const ExperimentConfig& experiment, const StagePlan& plan, const ControllerGenome& genome,
                       int retestIndex, std::uint64_t seed, Evaluator& evaluator)
{
    return runGenerationRetest(experiment, plan, genome, retestIndex, seed, evaluator).result;
}

GenerationRetest runGenerationRetest(const ExperimentConfig& experiment, const StagePlan& plan,
                                     const ControllerGenome& genome, int retestIndex, std::uint64_t seed,
                                     Evaluator& evaluator)
{
    const RetestPlan& retest = plan.retests[static_cast<std::size_t>(retestIndex)];
    std::vector<ControllerGenome> genomes{genome};
    EvaluationBatch batch;
    batch.layout = &plan.layout;
    batch.genomes = &genomes;
    batch.plasticity = experiment.plasticity;
    batch.context = retest.context;
    batch.aggregation = Aggregation::Mean;
    batch.lesioned = retest.lesioned;
    for (int t = 0; t < retest.config.trials; ++t)
        batch.trialSeeds.push_back(retestSeed(seed, plan.index, retestIndex, t));
    std::vector<Evaluation> evaluations;
    evaluator.evaluate(batch, evaluations);
    GenerationRetest out;
    RetestResult& result = out.result;
    const std::vector<TrialResult>& trials = evaluations.front().trials;
    // scoreTrials' mean is the Mean aggregation the evaluator applied, so it equals evaluations.front().fitness.
    static_cast<TrialScore&>(result) = scoreTrials(trials, /*fullGroupsOnly=*/true);
    result.name = retest.config.name;
    out.worstTrial = aggregate(trials, Aggregation::Min);  // NaN for no trial or a non-finite one
    return out;
}

}  // namespace evolution
