// study/src/reproduction.cpp: reference scores, the comparisons, the neutral-drift control, trace analysis.
#include "study/reproduction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "common/rng.h"
#include "evolution/ga.h"
#include "evolution/operators.h"

namespace study {

using namespace evolution;
using namespace storage;

TrialScore scoreOf(const std::vector<TrialResult>& trials)
{
    TrialScore score;
    score.trials = static_cast<int>(trials.size());
    if (trials.empty()) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        score.mean = score.worstOf5Mean = score.meanDistance = score.meanRight = score.meanWrong = nan;
        return score;
    }
    for (const TrialResult& t : trials) {
        score.mean += t.fitness;
        score.meanDistance += t.meanDistance;
        score.meanRight += t.rightTouches;
        score.meanWrong += t.wrongTouches;
    }
    const double n = static_cast<double>(trials.size());
    score.mean /= n;
    score.meanDistance /= n;
    score.meanRight /= n;
    score.meanWrong /= n;
    score.worstOf5Mean = worstOf5Mean(trials, /*fullGroupsOnly=*/false);
    return score;
}

TrialScore scoreReference(const ReferenceController& reference, const controller::PlasticityConfig& plasticity,
                          const TrialContext& context, int trials, std::uint64_t seed, int threads)
{
    std::vector<TrialResult> results(static_cast<std::size_t>(std::max(trials, 0)));
    const int workers = std::clamp(threads, 1, std::max(trials, 1));
    // Trial t always runs from deriveSeed({seed, t}) and lands in slot t, so the split does not matter.
    const auto work = [&](int first) {
        for (int t = first; t < trials; t += workers)
            results[static_cast<std::size_t>(t)] = runReferenceTrial(
                reference, plasticity, context, common::deriveSeed({seed, static_cast<std::uint64_t>(t)}));
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
    work(0);
    for (std::thread& thread : pool) thread.join();
    return scoreOf(results);
}

ReferenceController randomReference(const controller::ControllerLayout& layout, std::uint64_t seed)
{
    ReferenceController reference;
    reference.name = "random";
    reference.layoutName = "custom";
    reference.layout = layout;
    common::Rng rng(seed);
    for (const controller::LayerSpec& spec : layout.layers) reference.genome.layers.push_back(randomLayer(spec.shape, rng));
    for (const auto& [from, to] : layout.connectionPairs) {
        controller::ConnectionLayer empty;
        empty.fromLayer = from;
        empty.toLayer = to;
        reference.genome.connectionLayers.push_back(empty);
    }
    return reference;
}

const char* toString(Expectation expectation)
{
    switch (expectation) {
    case Expectation::Greater: return "a > b";
    case Expectation::Less: return "a < b";
    case Expectation::NotDifferent: return "a = b";
    case Expectation::NotGreater: return "a not > b";
    }
    return "?";
}

bool agreesWith(Expectation expectation, const TestResult& result, double medianA, double medianB)
{
    const bool significant = result.pValue < kAlpha;
    switch (expectation) {
    case Expectation::Greater: return significant && medianA > medianB;
    case Expectation::Less: return significant && medianA < medianB;
    case Expectation::NotDifferent: return !significant;
    case Expectation::NotGreater: return !(significant && medianA > medianB);
    }
    return false;
}

namespace {

Comparison makeComparison(std::string id, std::string claim, std::string measure, std::string test,
                          Expectation expectation)
{
    Comparison c;
    c.id = std::move(id);
    c.claim = std::move(claim);
    c.measure = std::move(measure);
    c.test = std::move(test);
    c.expectation = expectation;
    return c;
}

} // namespace

Comparison compareSamples(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                          const std::vector<double>& b, Expectation expectation)
{
    Comparison c = makeComparison(std::move(id), std::move(claim), std::move(measure), "Mann-Whitney U", expectation);
    c.a = summarize(a);
    c.b = summarize(b);
    c.result = mannWhitneyU(a, b);
    c.agrees = agreesWith(expectation, c.result, c.a.median, c.b.median);
    return c;
}

Comparison comparePaired(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                         const std::vector<double>& b, Expectation expectation)
{
    if (a.size() != b.size())
        throw common::Error(id + ": paired samples of different sizes (" + std::to_string(a.size()) + " and " +
                            std::to_string(b.size()) + ")");
    Comparison c = makeComparison(std::move(id), std::move(claim), std::move(measure), "Wilcoxon signed-rank, paired",
                                  expectation);
    c.a = summarize(a);
    c.b = summarize(b);
    std::vector<double> differences;
    for (std::size_t i = 0; i < a.size(); ++i) differences.push_back(a[i] - b[i]);
    c.result = wilcoxonSignedRank(differences, 0.0);
    // The direction of a paired test is the median difference's sign.
    const double medianDifference = summarize(differences).median;
    c.agrees = agreesWith(expectation, c.result, medianDifference, 0.0);
    return c;
}

Comparison compareToValue(std::string id, std::string claim, std::string measure, const std::vector<double>& a,
                          double mu, Expectation expectation)
{
    Comparison c = makeComparison(std::move(id), std::move(claim), std::move(measure), "Wilcoxon signed-rank vs value",
                                  expectation);
    c.a = summarize(a);
    c.mu = mu;
    c.result = wilcoxonSignedRank(a, mu);
    c.agrees = agreesWith(expectation, c.result, c.a.median, mu);
    return c;
}

double neutralConnectionSize(double mutationRate, double addFactor, int mutations)
{
    return addFactor * (1.0 - std::pow(1.0 - mutationRate, mutations));
}

std::vector<double> neutralConnectionDrift(const ExperimentConfig& experiment, int stage, int replicates,
                                           std::uint64_t seed)
{
    if (stage < 0 || stage >= static_cast<int>(experiment.stages.size()))
        throw common::Error("neutral drift: no stage " + std::to_string(stage) + " in '" + experiment.name + "'");
    const StageConfig& config = experiment.stages[static_cast<std::size_t>(stage)];
    if (!config.connectionLayers)
        throw common::Error("neutral drift: stage " + std::to_string(stage) + " of '" + experiment.name +
                            "' evolves no connection layers");
    const controller::ControllerLayout layout = stageLayout(experiment, stage);
    const std::vector<bool> mutableLayers = stageMutableLayers(experiment, stage);
    const int n = experiment.ga.population;
    std::vector<double> curve(static_cast<std::size_t>(config.generations), 0.0);
    for (int r = 0; r < replicates; ++r) {
        const std::uint64_t replicateSeed = common::deriveSeed({seed, static_cast<std::uint64_t>(r)});
        // N clones, connection layers empty: the merging stage's start (SPEC A20).
        const ReferenceController seedGenome = randomReference(layout, common::deriveSeed({replicateSeed, 0}));
        std::vector<controller::ControllerGenome> population(static_cast<std::size_t>(n), seedGenome.genome);
        common::Rng fitnessRng(common::deriveSeed({replicateSeed, 1}));
        for (int g = 0; g < config.generations; ++g) {
            double size = 0.0;
            int layers = 0;
            for (const controller::ControllerGenome& genome : population) {
                for (const controller::ConnectionLayer& c : genome.connectionLayers) {
                    size += static_cast<double>(c.connections.size());
                    ++layers;
                }
            }
            curve[static_cast<std::size_t>(g)] += layers > 0 ? size / layers : 0.0;
            std::vector<double> fitness(static_cast<std::size_t>(n));
            for (double& f : fitness) f = fitnessRng.uniform();
            breed(population, fitness, layout, mutableLayers, true, experiment.ga,
                  common::deriveSeed({replicateSeed, 2, static_cast<std::uint64_t>(g)}));
        }
    }
    for (double& v : curve) v /= std::max(replicates, 1);
    return curve;
}

namespace {

constexpr int kSwitchWindow = 10;  // steps after the first wrong touch in which a switch must show

void addTo(OutputPhase& phase, double value)
{
    if (phase.steps == 0) {
        phase.min = phase.max = value;
    } else {
        phase.min = std::min(phase.min, value);
        phase.max = std::max(phase.max, value);
    }
    phase.mean += value;  // a sum until finish()
    ++phase.steps;
}

void finish(OutputPhase& phase)
{
    if (phase.steps > 0) {
        phase.mean /= phase.steps;
    } else {
        phase.mean = phase.min = phase.max = std::numeric_limits<double>::quiet_NaN();
    }
}

std::vector<std::string> splitCsvLine(const std::string& line)
{
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

} // namespace

LearningTraceAnalysis analyzeLearningTraces(const std::vector<std::string>& csvTexts,
                                            const std::vector<std::string>& sources, const std::string& outputColumn)
{
    LearningTraceAnalysis analysis;
    for (std::size_t f = 0; f < csvTexts.size(); ++f) {
        const std::string source = f < sources.size() ? sources[f] : "trace " + std::to_string(f);
        std::istringstream in(csvTexts[f]);
        std::string line;
        if (!std::getline(in, line)) throw common::Error(source + ": empty trace");
        const std::vector<std::string> header = splitCsvLine(line);
        std::map<std::string, std::size_t> column;
        for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
        for (const std::string& name : {outputColumn, std::string("right_touches"), std::string("wrong_touches")})
            if (!column.count(name)) throw common::Error(source + ": trace has no column '" + name + "'");
        // A row holds the output computed this step, from inputs that show the previous step's touch; a touch
        // counted in row i therefore first reaches the learning layer in row i + 1.
        enum class Phase { Default, AfterWrong, AfterRight } phase = Phase::Default;
        int right = 0;
        int wrong = 0;
        double atWrong = 0.0;       // the output in the row of the first wrong touch (not yet sensed)
        bool firstWrongSeen = false;
        int switchCheckIn = 0;      // rows left in the window after the first wrong touch
        double windowMax = -std::numeric_limits<double>::infinity();
        int lineNumber = 1;
        while (std::getline(in, line)) {
            ++lineNumber;
            if (line.empty()) continue;
            const std::vector<std::string> cells = splitCsvLine(line);
            if (cells.size() != header.size())
                throw common::Error(source + ":" + std::to_string(lineNumber) + ": expected " +
                                    std::to_string(header.size()) + " fields, got " + std::to_string(cells.size()));
            double output = 0.0;
            int rowRight = 0;
            int rowWrong = 0;
            try {
                output = std::stod(cells[column[outputColumn]]);
                rowRight = std::stoi(cells[column["right_touches"]]);
                rowWrong = std::stoi(cells[column["wrong_touches"]]);
            } catch (const std::exception&) {
                throw common::Error(source + ":" + std::to_string(lineNumber) + ": expected numbers");
            }
            if (switchCheckIn > 0) {
                windowMax = std::max(windowMax, output);
                if (--switchCheckIn == 0) analysis.switched += (atWrong < 0.5 && windowMax > 0.5) ? 1 : 0;
            }
            switch (phase) {
            case Phase::Default: addTo(analysis.beforeFirstTouch, output); break;
            case Phase::AfterWrong: addTo(analysis.afterWrongTouch, output); break;
            case Phase::AfterRight: addTo(analysis.afterRightTouch, output); break;
            }
            if (rowWrong > wrong) {
                phase = Phase::AfterWrong;
                if (!firstWrongSeen) {
                    firstWrongSeen = true;
                    atWrong = output;
                    switchCheckIn = kSwitchWindow;
                    ++analysis.trialsWithWrongTouch;
                }
            } else if (rowRight > right) {
                phase = Phase::AfterRight;
            }
            right = rowRight;
            wrong = rowWrong;
        }
        if (switchCheckIn > 0) analysis.switched += (atWrong < 0.5 && windowMax > 0.5) ? 1 : 0;  // trace ended first
        analysis.rightTouches += right;
        analysis.wrongTouches += wrong;
        ++analysis.trials;
    }
    finish(analysis.beforeFirstTouch);
    finish(analysis.afterWrongTouch);
    finish(analysis.afterRightTouch);
    return analysis;
}

} // namespace study
