// apps/replay/subject.h: what replay runs (a saved or reference controller on its trials) and what came out.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evolution/reference_controllers.h"
#include "evolution/task.h"
#include "options.h"

namespace replay {

/// A controller, the trials it runs on and how their fitnesses aggregate.
struct Subject {
    std::string source;                         ///< the controller file's path, or "reference NAME"
    evolution::ReferenceController controller;  ///< layout and genome (and its conditional source)
    controller::PlasticityConfig plasticity;
    evolution::TrialContext context;  ///< world (the file's experiment "world") and task
    std::string worldProfile;         ///< the world's profile label (storage/world_profile.h)
    std::vector<std::uint64_t> trialSeeds;
    evolution::Aggregation aggregation = evolution::Aggregation::Min;  ///< the file's experiment "ga"
    std::vector<bool> lesioned;                                        ///< per layer; empty when nothing is lesioned
    std::optional<double> recorded;     ///< the file's fitness, when its own trials are re-run unlesioned
    std::optional<double> fileFitness;  ///< the file's fitness, always (for the summary)
};

/// Builds the subject: loads FILE.json (its experiment's world and aggregation) or the reference, then applies
/// --world and --set world.* (the world, then its keys), --task/--obstacles/--trials/--seed and --lesion. Throws common::Error naming the file, key or flag.
Subject makeSubject(const Options& options);

/// The trials' results and their summaries.
struct Outcome {
    std::vector<evolution::TrialResult> trials;
    double fitness = 0.0;            ///< aggregated as the subject says
    double mean = 0.0;               ///< mean trial fitness
    double standardError = 0.0;      ///< of `mean`: sample standard deviation / sqrt(trials); NaN below 2 trials
    double worstOf5Mean = 0.0;       ///< mean over consecutive groups of 5 trials of the group's worst
    std::optional<bool> reproduced;  ///< fitness == recorded bit for bit (both NaN counts); unset: nothing to check
};

/// Runs every trial; `observer` watches trial `observedTrial` only (may be null).
Outcome runSubject(const Subject& subject, int observedTrial, evolution::StepObserver* observer);

/// The --json summary: source, task, fitness, recorded, reproduced, mean, standardError, worstOf5Mean, per-trial results.
nlohmann::json summaryJson(const Subject& subject, const Outcome& outcome);
/// The human summary: a few lines, numbers in their shortest exact form; with more than 5 trials the mean (± its
/// standard error) and the worst-of-5 mean come first, then the file's aggregation (the minimum, as evolved).
std::string summaryText(const Subject& subject, const Outcome& outcome);

}  // namespace replay
