// study/src/task_check_evolved.cpp: `analyze task --from-job DIR`: SPEC 4.4 v3's check over each run's own evolved
// lower layers, built from the task check's steps (task_check_steps.h); its JSON and Markdown at the end.
#include "study/task_check_evolved.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "evolution/reference_controllers.h"
#include "evolution/reference_layers.h"
#include "evolution/stage_plan.h"
#include "evolution/trial_score.h"
#include "storage/controller_file.h"
#include "storage/output_folder.h"
#include "study/reproduction_steps.h"
#include "study/study_folder.h"
#include "study/task_check_steps.h"

namespace study {

using evolution::ReferenceController;
using evolution::TrialResult;

void EvolvedCheckOptions::validate() const
{
    if (trials < 5 || trials > 1000000)
        throw common::Error("--trials " + std::to_string(trials) + ": expected 5..1000000");
    if (threads < 1 || threads > 1024)
        throw common::Error("--threads " + std::to_string(threads) + ": expected 1..1024");
    if (randomGenomes < 1 || randomGenomes > 100000)
        throw common::Error("--random-genomes " + std::to_string(randomGenomes) + ": expected 1..100000");
    if (randomGenomeTrials < 1 || randomGenomeTrials > 1000000)
        throw common::Error("--random-genome-trials " + std::to_string(randomGenomeTrials) + ": expected 1..1000000");
}

PairwiseSelection pairwiseSelection(const std::string& layer, const std::vector<TrialResult>& with,
                                    const std::vector<TrialResult>& without, evolution::Aggregation aggregation)
{
    PairwiseSelection p;
    p.layer = layer;
    const std::size_t n = std::min(with.size(), without.size());
    for (std::size_t begin = 0; begin + 5 <= n; begin += 5) {
        const auto group = [&](const std::vector<TrialResult>& trials) {
            return evolution::aggregate(
                std::vector<TrialResult>(trials.begin() + static_cast<std::ptrdiff_t>(begin),
                                         trials.begin() + static_cast<std::ptrdiff_t>(begin + 5)),
                aggregation);
        };
        const double a = group(with);
        const double b = group(without);
        ++p.groups;
        if (a > b)
            ++p.wins;
        else if (a < b)
            ++p.losses;
        else
            ++p.ties;
    }
    return p;
}

double medianOf(std::vector<double> values)
{
    values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
                 values.end());
    if (values.empty()) return kNan;
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

namespace {

ReferenceController custom(const std::string& name, const controller::ControllerLayout& layout,
                           std::vector<controller::LayerGenome> layers)
{
    ReferenceController r;
    r.name = name;
    r.layoutName = "custom";
    r.layout = layout;
    r.genome.layers = std::move(layers);
    return r;
}

/// The hand-built L2s (SPEC 7): the IR reflex and the skirting layer.
std::vector<std::pair<std::string, controller::LayerGenome>> handBuiltL2s()
{
    return {{"avoid", evolution::avoidanceReflexLayer()}, {"skirt", evolution::skirtingLayer()}};
}

std::string stageLabel(const evolution::StagePlan& plan)
{
    return "stage " + std::to_string(plan.index) + " '" + plan.config.name + "'";
}

/// The run's stage best, checked against the stage's layout.
storage::ControllerFile loadBest(const StudyFolder& folder, int run, const evolution::StagePlan& plan)
{
    const std::string path = storage::stageBestPath(storage::runFolderPath(folder.dir, run), plan.index);
    storage::ControllerFile file = storage::loadController(path);
    if (file.genome.layers.size() != plan.layout.layers.size())
        throw common::Error(path + ": " + std::to_string(file.genome.layers.size()) + " layers, expected " +
                            std::to_string(plan.layout.layers.size()) + " (" + stageLabel(plan) + "'s layout)");
    return file;
}

/// The lower layers' own layout: the previous stage's, which must be the stage's layout without its top layer.
const controller::ControllerLayout& lowerLayout(const std::vector<evolution::StagePlan>& plans, std::size_t s)
{
    const controller::ControllerLayout& layout = plans[s].layout;
    bool ok = s > 0 && plans[s - 1].layout.layers.size() + 1 == layout.layers.size();
    for (std::size_t k = 0; ok && k + 1 < layout.layers.size(); ++k)
        ok = plans[s - 1].layout.layers[k].name == layout.layers[k].name &&
            plans[s - 1].layout.layers[k].shape == layout.layers[k].shape;
    if (!ok)
        throw common::Error(stageLabel(plans[s]) + ": expected the previous stage's layout to be its lower layers");
    return plans[s - 1].layout;
}

std::vector<controller::LayerGenome> withTop(std::vector<controller::LayerGenome> lower, controller::LayerGenome top)
{
    lower.push_back(std::move(top));
    return lower;
}

/// Scores of `controllers` on the check's trials of `context`.
std::vector<std::vector<taskcheck::TrialStats>> runOnTrials(const std::vector<ReferenceController>& controllers,
                                                            const controller::PlasticityConfig& plasticity,
                                                            const evolution::TrialContext& context,
                                                            const EvolvedCheckOptions& options)
{
    std::vector<const ReferenceController*> pointers;
    for (const ReferenceController& r : controllers) pointers.push_back(&r);
    return taskcheck::runAll(pointers, plasticity, context, options.trials, taskCheckTrialBase(options.seed),
                             options.threads);
}

EvolvedAvoidanceRun avoidanceRun(const StudyFolder& folder, int run, const std::vector<evolution::StagePlan>& plans,
                                 std::size_t s, const EvolvedCheckOptions& options)
{
    const evolution::StagePlan& plan = plans[s];
    const storage::ControllerFile file = loadBest(folder, run, plan);
    const std::vector<controller::LayerGenome> lower(file.genome.layers.begin(), file.genome.layers.end() - 1);
    std::vector<ReferenceController> controllers{custom("evolved L1", lowerLayout(plans, s), lower),
                                                 custom("evolved L1+L2", file.layout, file.genome.layers)};
    for (const auto& [name, layer] : handBuiltL2s())
        if (layer.shape == file.layout.layers.back().shape)
            controllers.push_back(custom("evolved L1 + " + name, file.layout, withTop(lower, layer)));
    const auto ran = runOnTrials(controllers, file.plasticity, plan.context, options);
    EvolvedAvoidanceRun out;
    out.run = run;
    out.alone = taskcheck::scoreStats(controllers[0].name, "L1", ran[0]);
    out.evolved = taskcheck::scoreStats(controllers[1].name, "evolved", ran[1]);
    for (std::size_t i = 2; i < controllers.size(); ++i)
        out.handBuilt.push_back(taskcheck::scoreStats(controllers[i].name, "L1+L2", ran[i]));
    if (out.handBuilt.empty()) throw common::Error(stageLabel(plan) + ": no hand-built L2 has its top layer's shape");
    out.room = roomOf(out.handBuilt, {out.alone});
    const evolution::Aggregation aggregation = folder.experiment.ga.aggregation;
    out.roomSelected = aggregation == evolution::Aggregation::Min ? out.room.worstOf5 : out.room.mean;
    std::size_t best = 0;
    for (std::size_t i = 1; i < out.handBuilt.size(); ++i)
        if (out.handBuilt[i].mean > out.handBuilt[best].mean) best = i;
    out.pairwise = pairwiseSelection(out.handBuilt[best].name, taskcheck::resultsOf(ran[2 + best]),
                                     taskcheck::resultsOf(ran[0]), aggregation);
    return out;
}

EvolvedLearningRun learningRun(const StudyFolder& folder, int run, const std::vector<evolution::StagePlan>& plans,
                               std::size_t s, const EvolvedCheckOptions& options, double absoluteBar)
{
    const evolution::StagePlan& plan = plans[s];
    const storage::ControllerFile file = loadBest(folder, run, plan);
    const controller::ControllerLayout& lowerStack = lowerLayout(plans, s);
    const std::vector<controller::LayerGenome> lower(file.genome.layers.begin(), file.genome.layers.end() - 1);
    const controller::LayerGenome latch = evolution::latchLayer();
    if (latch.shape != file.layout.layers.back().shape)
        throw common::Error(stageLabel(plan) + ": the latch does not have its top layer's shape");
    if (lower.size() != 2 || evolution::avoidanceReflexLayer().shape != lowerStack.layers[1].shape)
        throw common::Error(stageLabel(plan) + ": expected an L1+L2 below the learning layer");

    // The best hand-built L2 over this run's L1, by PHOTO mean on the learning task's obstacles, as analyze task
    // picks the L1+L2 its learners sit in front of.
    const evolution::TrialContext photo = evolution::trialContext(
        folder.experiment, evolution::defaultTask(evolution::TaskKind::Phototaxis, plan.config.task.obstacles));
    std::vector<ReferenceController> photoControllers;
    for (const auto& [name, layer] : handBuiltL2s())
        photoControllers.push_back(custom("evolved L1 + " + name, lowerStack, {lower[0], layer}));
    const auto photoRan = runOnTrials(photoControllers, file.plasticity, photo, options);
    std::size_t best = 0;
    for (std::size_t i = 1; i < photoRan.size(); ++i)
        if (taskcheck::scoreStats("", "", photoRan[i]).mean > taskcheck::scoreStats("", "", photoRan[best]).mean)
            best = i;
    const ReferenceController& handL2 = photoControllers[best];

    const auto learners = [&](const ReferenceController& stack, const std::string& on) {
        ReferenceController oracle = stack;
        oracle.name = "oracle on " + on;
        oracle.conditional = evolution::ConditionalSource::TrueTarget;
        return std::vector<ReferenceController>{
            custom("latch on " + on, file.layout, withTop(stack.genome.layers, latch)),
            evolution::withIdealLearner("ideal learner on " + on, stack.layout, stack.genome), oracle};
    };
    const ReferenceController seekOne = custom("evolved L1+L2", lowerStack, lower);
    std::vector<ReferenceController> controllers{seekOne};
    for (const ReferenceController& r : learners(seekOne, "evolved L1+L2")) controllers.push_back(r);
    for (const ReferenceController& r : learners(handL2, handL2.name)) controllers.push_back(r);
    controllers.push_back(custom("evolved L1+L2+L3", file.layout, file.genome.layers));
    const auto ran = runOnTrials(controllers, file.plasticity, plan.context, options);
    const auto score = [&](std::size_t i, const char* role) {
        return taskcheck::scoreStats(controllers[i].name, role, ran[i]);
    };
    EvolvedLearningRun out;
    out.run = run;
    out.seekOne = score(0, "seek-one");
    out.latch = score(1, "latch");
    out.idealLearner = score(2, "ideal-learner");
    out.oracle = score(3, "oracle");
    out.handBuiltL2 = handL2.name;
    out.latchHandL2 = score(4, "latch");
    out.idealHandL2 = score(5, "ideal-learner");
    out.oracleHandL2 = score(6, "oracle");
    out.evolved = score(7, "evolved");
    out.pairwise = pairwiseSelection(out.latch.name, taskcheck::resultsOf(ran[1]), taskcheck::resultsOf(ran[0]),
                                     folder.experiment.ga.aggregation);
    out.relativeBar = 0.5 * out.latch.mean;
    out.absoluteLearner = out.evolved.mean >= absoluteBar;
    out.relativeLearner = out.evolved.mean >= out.relativeBar;
    out.jobRetest = kNan;
    for (const evolution::RetestPlan& retest : plan.retests)
        if (retest.config.task.kind == evolution::TaskKind::Learning &&
            std::find(retest.lesioned.begin(), retest.lesioned.end(), true) == retest.lesioned.end()) {
            try {
                out.jobRetest = folder.metric(plan.index, "retest." + retest.config.name + ".mean")
                                    .at(static_cast<std::size_t>(run));
            } catch (const std::exception&) {
                out.jobRetest = kNan;  // a job without that metric: the check's own figure stands alone
            }
            break;
        }
    return out;
}

/// The learning stage's absolute bar, the reproduction's success rule (reproduction_steps.h `successful`): chance =
/// analyze task's random genomes of the stage's layout, ceiling = the reproduction's LEARN ceiling controller
/// (`ceilingName("learning")`, the ideal learner in front of the paper-shaped hand-built L1+L2) on the check's trials.
void absoluteBar(EvolvedStageCheck& stage, const evolution::ExperimentConfig& experiment,
                 const evolution::StagePlan& plan, const EvolvedCheckOptions& options)
{
    TaskCheckOptions o;
    o.trials = options.trials;
    o.seed = options.seed;
    o.threads = options.threads;
    o.randomGenomes = options.randomGenomes;
    o.randomGenomeTrials = options.randomGenomeTrials;
    taskcheck::Bench bench(experiment, o);
    StageCheck check;
    check.role = LayerRole::Learning;
    taskcheck::measureChance(check, bench, experiment, plan, o);
    const std::string name = ceilingName("learning");
    const ControllerScore ceiling =
        bench.scores({{evolution::referenceController(name), "ideal-learner"}}, plan.config.task).front();
    stage.chance = check.random.mean;
    stage.ceiling = ceiling.mean;
    stage.ceilingName = name;
    stage.absoluteBar = stage.chance + 0.5 * (stage.ceiling - stage.chance);
}

Criterion criterion(const std::string& id, const std::string& text, double measured, double threshold, bool pass)
{
    Criterion c;
    c.id = id;
    c.text = text;
    c.measured = measured;
    c.threshold = threshold;
    c.pass = std::isfinite(measured) && pass;
    return c;
}

}  // namespace

std::vector<Criterion> evaluateEvolvedCriteria(const std::vector<EvolvedStageCheck>& stages)
{
    const EvolvedStageCheck* avoid = nullptr;
    const EvolvedStageCheck* learn = nullptr;
    for (const EvolvedStageCheck& s : stages) {
        if (s.role == LayerRole::Avoidance && !avoid) avoid = &s;
        if (s.role == LayerRole::Learning && !learn) learn = &s;
    }
    std::vector<double> roomMean, roomWorst, latchWorst, idealWorst;
    if (avoid)
        for (const EvolvedAvoidanceRun& r : avoid->avoidance) {
            roomMean.push_back(r.room.mean);
            roomWorst.push_back(r.room.worstOf5);
        }
    if (learn)
        for (const EvolvedLearningRun& r : learn->learning) {
            latchWorst.push_back(r.latchHandL2.worstOf5);
            idealWorst.push_back(r.idealHandL2.worstOf5);
        }
    const double a1 = medianOf(roomMean), a2 = medianOf(roomWorst);
    const double b1 = medianOf(latchWorst), b2 = medianOf(idealWorst);
    std::vector<Criterion> out{
        criterion("v3a1", "room for avoidance over the evolved L1s, median of mean gains >= 0.04", a1, 0.04,
                  a1 >= 0.04),
        criterion("v3a2", "room for avoidance over the evolved L1s, median of worst-of-5 gains >= 0.10", a2, 0.10,
                  a2 >= 0.10),
        criterion("v3b1", "latch in front of evolved L1 + best hand-built L2, median worst-of-5 >= 2.5", b1, 2.5,
                  b1 >= 2.5),
        criterion("v3b2", "ideal learner there above the latch (median worst-of-5; threshold = the latch's)", b2, b1,
                  b2 > b1)};
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i].applicable = i < 2 ? avoid != nullptr : learn != nullptr;
        if (!out[i].applicable) out[i].pass = false;
    }
    return out;
}

EvolvedTaskCheck runEvolvedTaskCheck(const std::string& dir, const EvolvedCheckOptions& options)
{
    options.validate();
    const auto start = std::chrono::steady_clock::now();
    const std::string why = unfinishedJob(dir);
    if (!why.empty()) throw common::Error("--from-job " + dir + ": not a finished job: " + why);
    const StudyFolder folder = loadStudyFolder(dir);
    const evolution::ExperimentConfig& experiment = folder.experiment;
    const std::vector<evolution::StagePlan> plans = evolution::planStages(experiment);
    const int stageCount = static_cast<int>(plans.size());

    const auto roleOfStage = [&](int s, std::string& layer) {
        return taskcheck::roleOf(plans[static_cast<std::size_t>(s)].layout,
                                 plans[static_cast<std::size_t>(s)].mutableLayers, layer);
    };
    std::vector<int> chosen = options.stages;
    for (int s : chosen) {
        if (s < 0 || s >= stageCount)
            throw common::Error("--stage " + std::to_string(s) + ": expected 0.." + std::to_string(stageCount - 1) +
                                " (the job has " + std::to_string(stageCount) + " stages)");
        std::string layer;
        const LayerRole role = roleOfStage(s, layer);
        if (role != LayerRole::Avoidance && role != LayerRole::Learning)
            throw common::Error("--stage " + std::to_string(s) + ": " + stageLabel(plans[static_cast<std::size_t>(s)]) +
                                " evolves no avoidance or learning layer over lower ones (its role: " + toString(role) +
                                ")");
    }
    if (chosen.empty())
        for (int s = 0; s < stageCount; ++s) {
            std::string layer;
            const LayerRole role = roleOfStage(s, layer);
            if (role == LayerRole::Avoidance || role == LayerRole::Learning) chosen.push_back(s);
        }
    if (chosen.empty()) throw common::Error("--from-job " + dir + ": no avoidance or learning stage to check");
    std::sort(chosen.begin(), chosen.end());
    chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());

    EvolvedTaskCheck check;
    check.job = dir;
    check.experiment = experiment.name;
    check.runs = static_cast<int>(folder.runs.size());
    check.options = options;
    check.options.stages = chosen;
    for (int s : chosen) {
        const std::size_t k = static_cast<std::size_t>(s);
        EvolvedStageCheck stage;
        stage.index = s;
        stage.name = plans[k].config.name;
        std::string layer;
        stage.role = roleOfStage(s, layer);
        stage.aggregation = evolution::toString(experiment.ga.aggregation);
        if (stage.role == LayerRole::Avoidance) {
            for (int r = 0; r < check.runs; ++r) stage.avoidance.push_back(avoidanceRun(folder, r, plans, k, options));
        } else {
            absoluteBar(stage, experiment, plans[k], options);
            for (int r = 0; r < check.runs; ++r)
                stage.learning.push_back(learningRun(folder, r, plans, k, options, stage.absoluteBar));
        }
        check.stages.push_back(stage);
    }
    check.criteria = evaluateEvolvedCriteria(check.stages);
    check.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return check;
}

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json pairJson(const PairwiseSelection& p)
{
    return {{"layer", p.layer}, {"groups", p.groups}, {"wins", p.wins}, {"ties", p.ties}, {"losses", p.losses}};
}

/// Medians over runs of the named figures.
template <class Run, class Get>
double medianOver(const std::vector<Run>& runs, Get get)
{
    std::vector<double> v;
    for (const Run& r : runs) v.push_back(get(r));
    return medianOf(v);
}

}  // namespace

nlohmann::json toJson(const EvolvedTaskCheck& check)
{
    nlohmann::json out;
    out["format"] = "layered-evolution-task-check-evolved";
    out["version"] = 1;
    out["job"] = check.job;
    out["experiment"] = check.experiment;
    out["runs"] = check.runs;
    const EvolvedCheckOptions& o = check.options;
    out["options"] = {{"trials", o.trials},
                      {"seed", o.seed},
                      {"trialSeeds", "deriveSeed({deriveSeed({seed, 1}), t}), t = 0..trials-1, the same for every run"},
                      {"stages", o.stages},
                      {"randomGenomes", o.randomGenomes},
                      {"randomGenomeTrials", o.randomGenomeTrials}};
    out["stages"] = nlohmann::json::array();
    for (const EvolvedStageCheck& s : check.stages) {
        nlohmann::json j{{"index", s.index},
                         {"name", s.name},
                         {"role", toString(s.role)},
                         {"aggregation", s.aggregation},
                         {"runs", nlohmann::json::array()}};
        if (s.role == LayerRole::Avoidance) {
            for (const EvolvedAvoidanceRun& r : s.avoidance) {
                nlohmann::json run{{"run", r.run},
                                   {"alone", toJson(r.alone)},
                                   {"evolved", toJson(r.evolved)},
                                   {"handBuilt", nlohmann::json::array()},
                                   {"room",
                                    {{"mean", number(r.room.mean)},
                                     {"worstOf5", number(r.room.worstOf5)},
                                     {"selected", number(r.roomSelected)},
                                     {"bestWithMean", r.room.bestWithMean},
                                     {"bestWithWorstOf5", r.room.bestWithWorstOf5}}},
                                   {"pairwise", pairJson(r.pairwise)}};
                for (const ControllerScore& c : r.handBuilt) run["handBuilt"].push_back(toJson(c));
                j["runs"].push_back(run);
            }
            const auto& v = s.avoidance;
            j["medians"] = {
                {"aloneMean", number(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.alone.mean; }))},
                {"aloneWorstOf5", number(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.alone.worstOf5; }))},
                {"evolvedMean", number(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.evolved.mean; }))},
                {"roomMean", number(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.room.mean; }))},
                {"roomWorstOf5", number(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.room.worstOf5; }))},
                {"roomSelected", number(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.roomSelected; }))},
                {"pairwiseWinShare",
                 number(medianOver(v,
                                   [](const EvolvedAvoidanceRun& r) {
                                       return r.pairwise.groups
                                           ? static_cast<double>(r.pairwise.wins) / r.pairwise.groups
                                           : kNan;
                                   }))},
                {"pairwiseLossShare", number(medianOver(v, [](const EvolvedAvoidanceRun& r) {
                     return r.pairwise.groups ? static_cast<double>(r.pairwise.losses) / r.pairwise.groups : kNan;
                 }))}};
        } else {
            int absolute = 0, relative = 0;
            for (const EvolvedLearningRun& r : s.learning) {
                absolute += r.absoluteLearner ? 1 : 0;
                relative += r.relativeLearner ? 1 : 0;
                j["runs"].push_back({{"run", r.run},
                                     {"seekOne", toJson(r.seekOne)},
                                     {"latch", toJson(r.latch)},
                                     {"idealLearner", toJson(r.idealLearner)},
                                     {"oracle", toJson(r.oracle)},
                                     {"handBuiltL2", r.handBuiltL2},
                                     {"latchHandBuiltL2", toJson(r.latchHandL2)},
                                     {"idealLearnerHandBuiltL2", toJson(r.idealHandL2)},
                                     {"oracleHandBuiltL2", toJson(r.oracleHandL2)},
                                     {"evolved", toJson(r.evolved)},
                                     {"jobRetestMean", number(r.jobRetest)},
                                     {"pairwise", pairJson(r.pairwise)},
                                     {"relativeBar", number(r.relativeBar)},
                                     {"absoluteLearner", r.absoluteLearner},
                                     {"relativeLearner", r.relativeLearner}});
            }
            const auto& v = s.learning;
            const auto med = [&](auto get) { return number(medianOver(v, get)); };
            j["medians"] = {
                {"latchMean", med([](const EvolvedLearningRun& r) { return r.latch.mean; })},
                {"latchWorstOf5", med([](const EvolvedLearningRun& r) { return r.latch.worstOf5; })},
                {"idealLearnerMean", med([](const EvolvedLearningRun& r) { return r.idealLearner.mean; })},
                {"idealLearnerWorstOf5", med([](const EvolvedLearningRun& r) { return r.idealLearner.worstOf5; })},
                {"oracleMean", med([](const EvolvedLearningRun& r) { return r.oracle.mean; })},
                {"oracleWorstOf5", med([](const EvolvedLearningRun& r) { return r.oracle.worstOf5; })},
                {"oracleNoTouchShare", med([](const EvolvedLearningRun& r) { return r.oracle.noTouchShare; })},
                {"latchHandBuiltL2WorstOf5", med([](const EvolvedLearningRun& r) { return r.latchHandL2.worstOf5; })},
                {"idealLearnerHandBuiltL2WorstOf5",
                 med([](const EvolvedLearningRun& r) { return r.idealHandL2.worstOf5; })},
                {"oracleHandBuiltL2WorstOf5", med([](const EvolvedLearningRun& r) { return r.oracleHandL2.worstOf5; })},
                {"evolvedMean", med([](const EvolvedLearningRun& r) { return r.evolved.mean; })},
                {"relativeBar", med([](const EvolvedLearningRun& r) { return r.relativeBar; })}};
            j["learnerCriterion"] = {
                {"chance", number(s.chance)},
                {"ceiling", number(s.ceiling)},
                {"ceilingController", s.ceilingName},
                {"absoluteBar", number(s.absoluteBar)},
                {"absoluteLearners", absolute},
                {"relativeLearners", relative},
                {"relativeRule", "evolved mean >= 1/2 the latch's mean on the run's evolved L1+L2"}};
        }
        out["stages"].push_back(j);
    }
    out["criteria"] = nlohmann::json::array();
    for (const Criterion& c : check.criteria)
        out["criteria"].push_back({{"id", c.id},
                                   {"text", c.text},
                                   {"measured", number(c.measured)},
                                   {"threshold", number(c.threshold)},
                                   {"applicable", c.applicable},
                                   {"pass", c.pass}});
    out["pass"] = criteriaPass(check.criteria);
    out["seconds"] = check.seconds;
    return out;
}

namespace {

std::string f3(double v)
{
    if (!std::isfinite(v)) return "-";
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3f", v);
    return buffer;
}

/// "skirt" of "evolved L1 + skirt".
std::string layerOf(const std::string& name)
{
    const std::string prefix = "evolved L1 + ";
    return name.rfind(prefix, 0) == 0 ? name.substr(prefix.size()) : name;
}

std::string pair(const ControllerScore& s) { return f3(s.mean) + " / " + f3(s.worstOf5); }

std::string wtl(const PairwiseSelection& p)
{
    return std::to_string(p.wins) + " / " + std::to_string(p.ties) + " / " + std::to_string(p.losses);
}

}  // namespace

std::string formatEvolvedTaskCheck(const EvolvedTaskCheck& check)
{
    std::ostringstream o;
    o << "# Task check over evolved layers: " << check.job << " (" << check.experiment << ", " << check.runs
      << " runs)\n\n"
      << check.options.trials << " trials per controller and run, the same trials for all (seed " << check.options.seed
      << "); mean / worst-of-5 (mean over groups of 5 of the group's worst).\n";
    for (const EvolvedStageCheck& s : check.stages) {
        o << "\n## Stage " << s.index << " '" << s.name << "' (" << toString(s.role) << ", aggregation "
          << s.aggregation << ")\n\n";
        if (s.role == LayerRole::Avoidance) {
            o << "| run | evolved L1 alone | ";
            if (!s.avoidance.empty())
                for (const ControllerScore& c : s.avoidance.front().handBuilt) o << layerOf(c.name) << " | ";
            o << "evolved L1+L2 | room mean | room w5 | room (" << s.aggregation
              << ") | best hand-built vs L1 alone, wins / ties / losses |\n|---|---|";
            if (!s.avoidance.empty())
                for (std::size_t i = 0; i < s.avoidance.front().handBuilt.size(); ++i) o << "---|";
            o << "---|---|---|---|---|\n";
            for (const EvolvedAvoidanceRun& r : s.avoidance) {
                o << "| " << r.run << " | " << pair(r.alone) << " | ";
                for (const ControllerScore& c : r.handBuilt) o << pair(c) << " | ";
                o << pair(r.evolved) << " | " << f3(r.room.mean) << " | " << f3(r.room.worstOf5) << " | "
                  << f3(r.roomSelected) << " | " << wtl(r.pairwise) << " of " << r.pairwise.groups << " ("
                  << layerOf(r.pairwise.layer) << ") |\n";
            }
            const auto& v = s.avoidance;
            o << "| median | " << f3(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.alone.mean; })) << " / "
              << f3(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.alone.worstOf5; })) << " | ";
            if (!v.empty())
                for (std::size_t i = 0; i < v.front().handBuilt.size(); ++i)
                    o << f3(medianOver(v, [i](const EvolvedAvoidanceRun& r) { return r.handBuilt[i].mean; })) << " / "
                      << f3(medianOver(v, [i](const EvolvedAvoidanceRun& r) { return r.handBuilt[i].worstOf5; }))
                      << " | ";
            o << f3(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.evolved.mean; })) << " / "
              << f3(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.evolved.worstOf5; })) << " | **"
              << f3(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.room.mean; })) << "** | **"
              << f3(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.room.worstOf5; })) << "** | "
              << f3(medianOver(v, [](const EvolvedAvoidanceRun& r) { return r.roomSelected; })) << " | |\n";
        } else {
            o << "| run | seek-one (evolved L1+L2) | latch | ideal learner | oracle | oracle no-touch | "
                 "hand-built L2 | latch / ideal / oracle w5 over evolved L1 + it | evolved L3 | job re-test | "
                 "latch vs none, wins / ties / losses | learner: absolute / relative (bar) |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
            int absolute = 0, relative = 0;
            for (const EvolvedLearningRun& r : s.learning) {
                absolute += r.absoluteLearner ? 1 : 0;
                relative += r.relativeLearner ? 1 : 0;
                o << "| " << r.run << " | " << pair(r.seekOne) << " | " << pair(r.latch) << " | "
                  << pair(r.idealLearner) << " | " << pair(r.oracle) << " | " << f3(r.oracle.noTouchShare) << " | "
                  << layerOf(r.handBuiltL2) << " | " << f3(r.latchHandL2.worstOf5) << " / "
                  << f3(r.idealHandL2.worstOf5) << " / " << f3(r.oracleHandL2.worstOf5) << " | " << pair(r.evolved)
                  << " | " << f3(r.jobRetest) << " | " << wtl(r.pairwise) << " of " << r.pairwise.groups << " | "
                  << (r.absoluteLearner ? "yes" : "no") << " / " << (r.relativeLearner ? "yes" : "no") << " ("
                  << f3(r.relativeBar) << ") |\n";
            }
            const auto& v = s.learning;
            const auto med = [&](auto get) { return f3(medianOver(v, get)); };
            o << "| median | " << med([](const EvolvedLearningRun& r) { return r.seekOne.mean; }) << " / "
              << med([](const EvolvedLearningRun& r) { return r.seekOne.worstOf5; }) << " | "
              << med([](const EvolvedLearningRun& r) { return r.latch.mean; }) << " / "
              << med([](const EvolvedLearningRun& r) { return r.latch.worstOf5; }) << " | "
              << med([](const EvolvedLearningRun& r) { return r.idealLearner.mean; }) << " / "
              << med([](const EvolvedLearningRun& r) { return r.idealLearner.worstOf5; }) << " | "
              << med([](const EvolvedLearningRun& r) { return r.oracle.mean; }) << " / "
              << med([](const EvolvedLearningRun& r) { return r.oracle.worstOf5; }) << " | "
              << med([](const EvolvedLearningRun& r) { return r.oracle.noTouchShare; }) << " | | "
              << med([](const EvolvedLearningRun& r) { return r.latchHandL2.worstOf5; }) << " / "
              << med([](const EvolvedLearningRun& r) { return r.idealHandL2.worstOf5; }) << " / "
              << med([](const EvolvedLearningRun& r) { return r.oracleHandL2.worstOf5; }) << " | "
              << med([](const EvolvedLearningRun& r) { return r.evolved.mean; }) << " / "
              << med([](const EvolvedLearningRun& r) { return r.evolved.worstOf5; }) << " | "
              << med([](const EvolvedLearningRun& r) { return r.jobRetest; }) << " | | " << absolute << " / "
              << relative << " of " << v.size() << " |\n\n";
            o << "Learner criterion, absolute: mean >= chance + (ceiling - chance) / 2 = " << f3(s.chance) << " + ("
              << f3(s.ceiling) << " - " << f3(s.chance) << ") / 2 = **" << f3(s.absoluteBar)
              << "** (ceiling: " << s.ceilingName << "): " << absolute << " of " << v.size()
              << " runs. Relative: mean >= 1/2 the latch's mean on the run's own evolved L1+L2: " << relative << " of "
              << v.size() << " runs (the evolved L3's mean on these trials).\n";
        }
    }
    o << "\n## Criteria (SPEC 4.4 v3, medians over runs)\n\n| id | criterion | measured | threshold | result |\n"
         "|---|---|---|---|---|\n";
    for (const Criterion& c : check.criteria)
        o << "| " << c.id << " | " << c.text << " | " << f3(c.measured) << " | " << f3(c.threshold) << " | "
          << (!c.applicable ? "n/a"
                  : c.pass  ? "PASS"
                            : "**FAIL**")
          << " |\n";
    o << "\n"
      << (criteriaPass(check.criteria) ? "All applicable criteria pass." : "Some criteria fail.") << " ("
      << f3(check.seconds) << " s)\n";
    return o.str();
}

}  // namespace study
