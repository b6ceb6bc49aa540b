// apps/replay/subject.cpp: loading what replay runs, running it, and summarising the result.
#include "subject.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "common/number_text.h"
#include "common/rng.h"
#include "evolution/experiment.h"
#include "evolution/stage_plan.h"
#include "evolution/trial_score.h"
#include "storage/controller_file.h"
#include "storage/experiment_file.h"
#include "storage/world_profile.h"

namespace replay {

namespace {

std::string layerNames(const controller::ControllerLayout& layout)
{
    std::string names;
    for (const controller::LayerSpec& spec : layout.layers) names += (names.empty() ? "" : ", ") + spec.name;
    return names;
}

Subject fromFile(const std::string& path)
{
    const storage::ControllerFile file = storage::loadController(path);
    Subject subject;
    subject.source = path;
    subject.controller.name = path;
    subject.controller.layoutName = file.layoutName;
    subject.controller.layout = file.layout;
    subject.controller.genome = file.genome;
    subject.plasticity = file.plasticity;
    subject.context.task = file.task;
    // The world and the aggregation are the experiment's: a controller evolved in a changed world (or scored
    // by its mean) replays only in that world (or with that aggregation).
    if (!file.experiment.is_null()) {
        const evolution::ExperimentConfig experiment =
            storage::recordedExperimentFromJson(file.experiment, path + ": experiment");
        subject.context = evolution::trialContext(experiment, file.task);
        subject.aggregation = experiment.ga.aggregation;
        subject.worldProfile = experiment.worldProfile;
    } else {
        subject.worldProfile = storage::kLegacyWorldProfile;  // a file without its experiment: the SPEC defaults
    }
    subject.trialSeeds = file.trialSeeds;
    subject.recorded = file.fitness;
    subject.fileFitness = file.fitness;
    try {
        // Decoding checks gene counts and ranges against the layout ("layer 'x': expected N, got M").
        (void)controller::Controller::build(file.layout, file.genome, file.plasticity);
    } catch (const common::Error& e) {
        common::rethrowWithContext(path, e);
    }
    return subject;
}

Subject fromReference(const Options& options)
{
    Subject subject;
    subject.source = "reference " + options.reference;
    const evolution::TaskKind kind = evolution::parseTaskKind(options.task.value_or("phototaxis"));
    // [P] LEARN is always run with obstacles; PHOTO defaults to the obstacle-free world.
    const int obstacles = options.obstacles.value_or(kind == evolution::TaskKind::Learning ? 10 : 0);
    subject.context.task = evolution::defaultTask(kind, obstacles);
    subject.context.world = storage::worldProfile(storage::kDefaultWorldProfile);
    subject.worldProfile = storage::kDefaultWorldProfile;
    const std::string layout = options.layout.value_or(evolution::defaultRandomLayout(subject.context.task));
    try {
        subject.controller = evolution::referenceController(options.reference, options.seed.value_or(1), layout);
    } catch (const common::Error& e) {
        common::rethrowWithContext(options.layout ? "--layout " + layout : "--reference " + options.reference, e);
    }
    return subject;
}

/// --task/--obstacles/--trials/--seed: fresh trials, so there is nothing recorded to compare with.
void applyNewTrials(const Options& options, Subject& subject)
{
    if (options.task) {
        const evolution::TaskKind kind = evolution::parseTaskKind(*options.task);
        subject.context.task =
            evolution::defaultTask(kind, options.obstacles.value_or(kind == evolution::TaskKind::Learning ? 10 : 0));
    } else if (options.obstacles) {
        subject.context.task.obstacles = *options.obstacles;
    }
    const int trials = options.trials.value_or(5);
    const std::uint64_t seed = options.seed.value_or(1);
    subject.trialSeeds.clear();
    for (int t = 0; t < trials; ++t)
        subject.trialSeeds.push_back(common::deriveSeed({seed, static_cast<std::uint64_t>(t)}));
    subject.recorded.reset();
}

void applyLesions(const Options& options, Subject& subject)
{
    const controller::ControllerLayout& layout = subject.controller.layout;
    if (options.lesion.empty()) return;
    subject.lesioned.assign(layout.layers.size(), false);
    for (const std::string& name : options.lesion) {
        bool found = false;
        for (std::size_t k = 0; k < layout.layers.size(); ++k) {
            if (layout.layers[k].name == name) subject.lesioned[k] = found = true;
        }
        if (!found)
            throw common::Error("--lesion " + name + ": no layer named '" + name +
                                "' in the controller (layers: " + layerNames(layout) + ")");
    }
    subject.recorded.reset();  // a lesioned controller is a different controller
}

nlohmann::json numberOrNull(double value)
{
    return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string formatDouble(double value) { return common::shortestNumber(value); }

// The standard error of the mean trial fitness: the sample standard deviation over sqrt(n); NaN below 2 trials.
double standardError(const std::vector<evolution::TrialResult>& trials, double mean)
{
    const std::size_t n = trials.size();
    if (n < 2) return std::numeric_limits<double>::quiet_NaN();
    double squares = 0.0;
    for (const evolution::TrialResult& trial : trials) squares += (trial.fitness - mean) * (trial.fitness - mean);
    return std::sqrt(squares / static_cast<double>(n - 1) / static_cast<double>(n));
}

}  // namespace

Subject makeSubject(const Options& options)
{
    Subject subject = options.reference.empty() ? fromFile(options.controllerPath) : fromReference(options);
    if (options.world) {
        const storage::ResolvedWorld world = storage::resolveWorld(*options.world);
        subject.context.world = world.world;
        subject.worldProfile = world.profile;
        subject.recorded.reset();  // another world: nothing recorded to compare with
    }
    if (!options.settings.empty()) {
        subject.context.world = storage::applyWorldSettings(subject.context.world, options.settings);
        subject.recorded.reset();
    }
    if (options.newTrials() || !options.reference.empty()) applyNewTrials(options, subject);
    if (subject.trialSeeds.empty())
        throw common::Error(subject.source + ": trialSeeds: the file records no trials to replay; give --trials N");
    try {
        subject.context.task.validate();
        subject.context.world.validate();
    } catch (const common::Error& e) {
        common::rethrowWithContext(subject.source, e);
    }
    applyLesions(options, subject);
    const int count = static_cast<int>(subject.trialSeeds.size());
    if ((!options.tracePath.empty() || !options.renderPath.empty()) && options.traceTrial >= count)
        throw common::Error("--trace-trial " + std::to_string(options.traceTrial) + ": expected 0.." +
                            std::to_string(count - 1) + " (the trials run)");
    return subject;
}

Outcome runSubject(const Subject& subject, int observedTrial, evolution::StepObserver* observer)
{
    Outcome outcome;
    for (int t = 0; t < static_cast<int>(subject.trialSeeds.size()); ++t) {
        outcome.trials.push_back(evolution::runReferenceTrial(
            subject.controller, subject.plasticity, subject.context, subject.trialSeeds[static_cast<std::size_t>(t)],
            subject.lesioned, t == observedTrial ? observer : nullptr));
    }
    outcome.fitness = evolution::aggregate(outcome.trials, subject.aggregation);
    outcome.mean = evolution::aggregate(outcome.trials, evolution::Aggregation::Mean);
    outcome.standardError = standardError(outcome.trials, outcome.mean);
    outcome.worstOf5Mean = evolution::worstOf5Mean(outcome.trials, /*fullGroupsOnly=*/false);
    if (subject.recorded) {
        const double recorded = *subject.recorded;
        outcome.reproduced = (std::isnan(recorded) && std::isnan(outcome.fitness)) ||
            std::bit_cast<std::uint64_t>(recorded) == std::bit_cast<std::uint64_t>(outcome.fitness);
    }
    return outcome;
}

nlohmann::json summaryJson(const Subject& subject, const Outcome& outcome)
{
    const evolution::TaskConfig& task = subject.context.task;
    nlohmann::json lesion = nlohmann::json::array();
    for (std::size_t k = 0; k < subject.lesioned.size(); ++k)
        if (subject.lesioned[k]) lesion.push_back(subject.controller.layout.layers[k].name);
    nlohmann::json trials = nlohmann::json::array();
    for (std::size_t t = 0; t < outcome.trials.size(); ++t) {
        const evolution::TrialResult& r = outcome.trials[t];
        trials.push_back({{"seed", subject.trialSeeds[t]},
                          {"fitness", numberOrNull(r.fitness)},
                          {"meanDistance", numberOrNull(r.meanDistance)},
                          {"rightTouches", r.rightTouches},
                          {"wrongTouches", r.wrongTouches},
                          {"collisions", r.collisions},
                          {"target", r.target == sim::LightId::A ? "A" : "B"}});
    }
    return {{"source", subject.source},
            {"layout", subject.controller.layoutName},
            {"task",
             {{"kind", evolution::toString(task.kind)},
              {"steps", task.steps},
              {"obstacles", task.obstacles},
              {"targetAProbability", task.targetAProbability}}},
            {"aggregation", evolution::toString(subject.aggregation)},
            {"worldProfile", subject.worldProfile},
            {"lesion", lesion},
            {"fitness", numberOrNull(outcome.fitness)},
            {"recorded", subject.fileFitness ? numberOrNull(*subject.fileFitness) : nlohmann::json(nullptr)},
            {"reproduced", outcome.reproduced ? nlohmann::json(*outcome.reproduced) : nlohmann::json(nullptr)},
            {"mean", numberOrNull(outcome.mean)},
            {"standardError", numberOrNull(outcome.standardError)},
            {"worstOf5Mean", numberOrNull(outcome.worstOf5Mean)},
            {"trials", trials}};
}

std::string summaryText(const Subject& subject, const Outcome& outcome)
{
    const evolution::TaskConfig& task = subject.context.task;
    std::ostringstream text;
    text << subject.source << ": " << subject.controller.layoutName << ", " << evolution::toString(task.kind) << ", "
         << task.obstacles << " obstacles, " << outcome.trials.size() << " trials, "
         << evolution::toString(subject.aggregation) << "\n";
    const std::size_t n = outcome.trials.size();
    const std::string mean = formatDouble(outcome.mean) +
        (std::isnan(outcome.standardError) ? std::string()
                                           : " ± " + formatDouble(outcome.standardError) + " (standard error)");
    const std::size_t groups = (n + 4) / 5;
    const std::string worstOf5 = formatDouble(outcome.worstOf5Mean) + " (the mean over " + std::to_string(groups) +
        (groups == 1 ? " group" : " groups") + " of 5 trials of each group's worst)";
    const std::string fitness = formatDouble(outcome.fitness) + " (" + evolution::toString(subject.aggregation) +
        " over the " + std::to_string(n) + " trials, the file's scoring)";
    // With many trials the file's aggregation (the minimum, with the paper's scoring) says more about one unlucky
    // trial than about the controller: the headline is then the mean and the worst-of-5 mean.
    if (n > 5) {
        text << "mean         " << mean << "\n";
        text << "worst-of-5   " << worstOf5 << "\n";
        text << "fitness      " << fitness << "\n";
        if (subject.fileFitness) text << "recorded     " << formatDouble(*subject.fileFitness) << "\n";
    } else {
        text << "fitness      " << fitness << "\n";
        if (subject.fileFitness) text << "recorded     " << formatDouble(*subject.fileFitness) << "\n";
        text << "mean         " << mean << "\n";
        text << "worst-of-5   " << worstOf5 << "\n";
    }
    if (outcome.reproduced)
        text << (*outcome.reproduced ? "reproduced: yes, bit for bit\n" : "reproduced: NO\n");
    else
        text << "reproduced: not compared (new trials, lesions or another world)\n";
    return text.str();
}

}  // namespace replay
