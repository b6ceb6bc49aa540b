// study/src/report.cpp: `analyze report`: every table of docs/reproduction from the run folders.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/rng.h"
#include "storage/atomic_file.h"
#include "controller/connection_layer.h"
#include "evolution/summary.h"
#include "evolution/trial_score.h"
#include "storage/controller_file.h"
#include "storage/folders.h"
#include "storage/json_text.h"
#include "study/comparisons.h"
#include "study/learning_traces.h"
#include "study/neutral_drift.h"
#include "study/reference_scores.h"
#include "study/report.h"
#include "study/study_folder.h"
#include "study/study_plan.h"

namespace study {

using namespace evolution;
using namespace storage;

namespace fs = std::filesystem;

namespace {

using nlohmann::json;

const double kNan = std::numeric_limits<double>::quiet_NaN();

// Salts of the report's own streams, all derived from the plan's referenceSeed: they only keep the streams apart
// and are matched by nothing outside this file (changing one changes every table, as a new seed would).
constexpr std::uint64_t kReferenceTrialsSalt = 1;     // the reference controllers' trials
constexpr std::uint64_t kDiagnosticTrialsSalt = 2;    // the ideal-learner diagnostic's trials
constexpr std::uint64_t kRandomGenomeSalt = 77;       // random genome g of a chance level
constexpr std::uint64_t kRandomGenomeTrialsSalt = 78; // random genome g's trials

// ---------------------------------------------------------------- formatting

std::string fmt(double value, int digits = 3)
{
    if (!std::isfinite(value)) return "–";
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", digits, value);
    return text;
}

std::string fmtP(double p)
{
    if (!std::isfinite(p)) return "–";
    char text[64];
    if (p < 0.001)
        std::snprintf(text, sizeof text, "%.1e", p);
    else
        std::snprintf(text, sizeof text, "%.3f", p);
    return text;
}

/// "median [q1, q3]".
std::string medianIqr(const Summary& s, int digits = 3)
{
    return fmt(s.median, digits) + " [" + fmt(s.q1, digits) + ", " + fmt(s.q3, digits) + "]";
}

// The project's one finite-or-null rule, under the short name this file's writers use.
json number(double v) { return storage::finiteOrNull(v); }

json summaryJson(const Summary& s)
{
    return {{"n", s.n}, {"mean", number(s.mean)}, {"median", number(s.median)}, {"q1", number(s.q1)},
            {"q3", number(s.q3)}, {"min", number(s.min)}, {"max", number(s.max)}};
}

json scoreJson(const TrialScore& s)
{
    return {{"trials", s.trials}, {"mean", number(s.mean)}, {"worstOf5Mean", number(s.worstOf5Mean)},
            {"meanDistance", number(s.meanDistance)}, {"meanRightTouches", number(s.meanRightTouches)},
            {"meanWrongTouches", number(s.meanWrongTouches)}};
}

json comparisonJson(const Comparison& c)
{
    json j{{"id", c.id}, {"claim", c.claim}, {"measure", c.measure}, {"test", c.test},
           {"expectation", toString(c.expectation)}, {"a", summaryJson(c.a)}, {"statistic", number(c.result.statistic)},
           {"p", number(c.result.pValue)}, {"exact", c.result.exact}, {"agrees", c.agrees}};
    if (c.b.n > 0) j["b"] = summaryJson(c.b);
    else j["mu"] = number(c.mu);
    return j;
}

std::string comparisonRow(const Comparison& c)
{
    std::ostringstream row;
    row << "| " << c.id << " | " << c.claim << " | " << c.measure << " | " << medianIqr(c.a) << " | "
        << (c.b.n > 0 ? medianIqr(c.b) : fmt(c.mu)) << " | " << c.test << (c.result.exact ? " (exact)" : " (normal)")
        << " | " << fmtP(c.result.pValue) << " | " << (c.agrees ? "yes" : "**no**") << " |\n";
    return row.str();
}

const char* kComparisonHeader =
    "| comparison | paper | measure (a; b) | a: median [IQR] | b (or value) | test | p | agrees with the paper |\n"
    "|---|---|---|---|---|---|---|---|\n";

// ---------------------------------------------------------------- the study's layout

/// The tasks the reference controllers are scored on.
struct TaskKey {
    std::string name;  ///< "photo-free", "photo-obstacles", "learning", "learning-biased"
    TaskConfig task;
};

TaskConfig taskOf(const std::string& key)
{
    if (key == "photo-free") return defaultTask(TaskKind::Phototaxis, 0);
    if (key == "photo-obstacles") return defaultTask(TaskKind::Phototaxis, 10);
    TaskConfig task = defaultTask(TaskKind::Learning, 10);
    if (key == "learning-biased") task.targetAProbability = 2.0 / 3.0;
    return task;
}

/// One row of the paper-versus-measured table.
struct ExperimentRow {
    std::string id;
    std::string preset;
    int stage = 0;
    std::string task;      ///< a TaskKey name
    std::string retest;    ///< the stage's retest on its own task
    std::string paper;     ///< what the paper reports
};

std::vector<ExperimentRow> experimentRows()
{
    return {
        {"E1", "monolithic", 0, "learning", "learning",
         "Mean population fitness never differs significantly from 0; no learning, no avoidance."},
        {"E1b", "monolithic-biased", 0, "learning-biased", "learning",
         "Most robots: rudimentary phototaxis to red only; no avoidance, no learning; fitness stays low."},
        {"E1c", "monolithic-phototaxis-obstacles", 0, "photo-obstacles", "photo-obstacles", "Fitness stays at chance level."},
        {"E1d", "monolithic-phototaxis", 0, "photo-free", "photo-free", "Satisfactory conditional phototaxis evolves."},
        {"E2 (gen 0-99)", "incremental", 0, "photo-free", "photo-free", "Phototaxis evolves as quickly as in E1d."},
        {"E2 (gen 100-199)", "incremental", 1, "photo-obstacles", "photo-obstacles",
         "At generation 100 fitness falls drastically and remains low (Fig. 2)."},
        {"E3", "modularised", 0, "photo-obstacles", "photo-obstacles",
         "Most controllers: good phototaxis and reasonable obstacle avoidance."},
        {"E4", "modularised-learning", 0, "learning", "learning", "No systematic fitness increase, no sensible behaviour."},
        {"E5.1", "layered", 0, "photo-free", "photo-free", "Good performance reached rather quickly (Fig. 3)."},
        {"E5.2", "layered", 1, "photo-obstacles", "photo-obstacles",
         "Decent avoidance within a few generations; the only systematic mean gain is in generations 0-5 (Fig. 4)."},
        {"E5.3", "layered", 2, "learning", "learning",
         "Good learners after 5 generations; no substantial gain after about 30 (Fig. 5)."},
        {"E6a", "merging", 3, "learning", "learning",
         "Small fall in mean fitness in the first few generations, then flat."},
        {"E6b", "merging-connections", 3, "learning", "learning",
         "No difference from E6a; mean never exceeds generation 0; mean size 3 connections per layer."},
    };
}

struct Study {
    std::map<std::string, StudyFolder> main;
    std::map<std::string, StudyFolder> sensitivity;  ///< "monolithic-mutation-0.01", ...
};

/// The main-study folder of a preset. E5 is not run on its own: the merging preset's stages 0-2 are the layered
/// preset's three stages with the same seeds (checked bit for bit against E6b's below), so E5 is read from them.
std::string mainFolderName(const std::string& preset) { return preset == "layered" ? "merging" : preset; }

Study loadStudy(const std::string& dir, const StudyPlan& plan)
{
    Study study;
    const fs::path mainDir = fs::path(dir) / "main";
    if (!fs::is_directory(mainDir)) throw common::Error("--study " + dir + ": no main/ folder (run scripts/reproduce.sh)");
    for (const ExperimentRow& row : experimentRows()) {
        if (study.main.count(row.preset)) continue;
        const fs::path job = mainDir / mainFolderName(row.preset);
        if (!studyFolderComplete(job.string()))
            throw common::Error("--study " + dir + ": " + job.string() + " is missing or unfinished");
        study.main.emplace(row.preset, loadStudyFolder(job.string()));
    }
    const fs::path sensDir = fs::path(dir) / "sensitivity";
    for (const SensitivityVariant& variant : plan.variants) {
        for (const std::string& preset : plan.presetsOf(variant)) {
            const std::string name = preset + "-" + variant.label;
            const fs::path job = sensDir / name;
            if (studyFolderComplete(job.string())) study.sensitivity.emplace(name, loadStudyFolder(job.string()));
        }
    }
    return study;
}

const StudyFolder& folderOf(const Study& study, const std::string& preset)
{
    return study.main.at(preset);
}

std::string retestMetric(const std::string& retest, const std::string& field)
{
    return "retest." + retest + "." + field;
}

// ---------------------------------------------------------------- references

struct ReferenceScores {
    std::map<std::string, std::map<std::string, TrialScore>> byTask;  ///< task -> reference -> score
    std::map<std::string, TrialScore> chance;                          ///< "<preset>/<stage>" -> random genomes
};

std::string chanceKey(const std::string& preset, int stage) { return preset + "/" + std::to_string(stage); }

/// Random genomes of a stage's layout: the mean over genomes of their scores on trials / 5 trials each.
TrialScore randomGenomeScore(const ExperimentConfig& experiment, int stage, const TaskConfig& task,
                             const ReportOptions& options)
{
    const controller::ControllerLayout layout = stageLayout(experiment, stage);
    const int trials = std::max(5, options.trials / 5);
    TrialScore total;
    total.mean = total.worstOf5Mean = total.meanDistance = total.meanRightTouches = total.meanWrongTouches = 0.0;
    for (int g = 0; g < options.randomGenomes; ++g) {
        const ReferenceController random =
            randomReference(
                layout, common::deriveSeed({*options.seed, kRandomGenomeSalt, static_cast<std::uint64_t>(g)}));
        const TrialScore s = scoreReference(random, experiment.plasticity, stageContext(experiment, task), trials,
                                            common::deriveSeed({*options.seed, kRandomGenomeTrialsSalt,
                                                                static_cast<std::uint64_t>(g)}),
                                            options.threads);
        total.trials += s.trials;
        total.mean += s.mean / options.randomGenomes;
        total.worstOf5Mean += s.worstOf5Mean / options.randomGenomes;
        total.meanDistance += s.meanDistance / options.randomGenomes;
        total.meanRightTouches += s.meanRightTouches / options.randomGenomes;
        total.meanWrongTouches += s.meanWrongTouches / options.randomGenomes;
    }
    return total;
}

const std::vector<std::string>& referenceNames()
{
    static const std::vector<std::string> names{"stationary", "follower", "follower-avoid", "learner", "ideal-learner",
                                                "oracle"};
    return names;
}

ReferenceScores scoreReferences(const Study& study, const ReportOptions& options)
{
    ReferenceScores scores;
    const ExperimentConfig& base = folderOf(study, "monolithic").experiment;  // the SPEC's world and plasticity
    for (const char* key : {"photo-free", "photo-obstacles", "learning", "learning-biased"}) {
        const TaskConfig task = taskOf(key);
        for (const std::string& name : referenceNames()) {
            // The learners replace the conditional input, so in PHOTO (no feedback) they ignore the task's target.
            if (task.kind == TaskKind::Phototaxis && (name == "learner" || name == "ideal-learner")) continue;
            const ReferenceController reference = referenceController(name);
            scores.byTask[key][name] = scoreReference(reference, base.plasticity, stageContext(base, task), options.trials,
                                                      common::deriveSeed({*options.seed, kReferenceTrialsSalt}),
                                                      options.threads);
        }
    }
    for (const ExperimentRow& row : experimentRows()) {
        const std::string k = chanceKey(row.preset, row.stage);
        if (scores.chance.count(k)) continue;
        const StudyFolder& folder = folderOf(study, row.preset);
        scores.chance[k] = randomGenomeScore(folder.experiment, row.stage, taskOf(row.task), options);
    }
    return scores;
}

std::string ceilingName(const std::string& task)
{
    if (task == "photo-free") return "follower";
    if (task == "photo-obstacles") return "follower-avoid";
    return "ideal-learner";
}

// ---------------------------------------------------------------- the ideal-learner diagnostic

/// Per run of a layered folder: the ideal learner in front of the run's L1+L2 (stage-1-best.json), on LEARN.
std::vector<TrialScore> idealLearnerDiagnostic(const StudyFolder& layered, int trials, const ReportOptions& options)
{
    std::vector<TrialScore> perRun;
    for (int r = 0; r < static_cast<int>(layered.runs.size()); ++r) {
        const std::string path = stageBestPath(runFolderPath(layered.dir, r), 1);
        const ControllerFile file = loadController(path);
        const ReferenceController ideal = withIdealLearner(path, file.layout, file.genome);
        perRun.push_back(scoreReference(ideal, file.plasticity, stageContext(layered.experiment, taskOf("learning")),
                                        trials, common::deriveSeed({*options.seed, kDiagnosticTrialsSalt}), options.threads));
    }
    return perRun;
}

std::vector<double> meansOf(const std::vector<TrialScore>& scores)
{
    std::vector<double> values;
    for (const TrialScore& s : scores) values.push_back(s.mean);
    return values;
}

// ---------------------------------------------------------------- the comparisons

/// The mean connection-layer size per run in (stage, generation), averaged over the connection layers.
std::vector<double> connectionSizes(const StudyFolder& folder, int stage, int generation)
{
    std::vector<double> perRun;
    for (const std::vector<GenerationRow>& run : folder.runs) {
        double size = kNan;
        for (const GenerationRow& row : run) {
            if (row.stage != stage || row.generation != generation || row.meanConnections.empty()) continue;
            size = 0.0;
            for (double c : row.meanConnections) size += c;
            size /= static_cast<double>(row.meanConnections.size());
        }
        perRun.push_back(size);
    }
    return perRun;
}

/// SPEC section 6's neutral expectation of a connection layer's size after g mutation events from empty.
double neutralExpected(double mutationRate, double addFactor, int events)
{
    controller::ConnectionMutation mutation;
    mutation.probability = mutationRate;
    mutation.addFactor = addFactor;
    return controller::neutralExpectedSize(0.0, events, mutation);
}

int lastGeneration(const StudyFolder& folder, int stage) { return folder.generations(stage) - 1; }

std::vector<Comparison> mainComparisons(const Study& study, const ReferenceScores& refs,
                                        const std::vector<TrialScore>& diagnostic, const std::vector<double>& neutral)
{
    std::vector<Comparison> out;
    const StudyFolder& e1 = folderOf(study, "monolithic");
    const StudyFolder& e1c = folderOf(study, "monolithic-phototaxis-obstacles");
    const StudyFolder& e1d = folderOf(study, "monolithic-phototaxis");
    const StudyFolder& e2 = folderOf(study, "incremental");
    const StudyFolder& e4 = folderOf(study, "modularised-learning");
    const StudyFolder& e5 = folderOf(study, "layered");
    const StudyFolder& e6a = folderOf(study, "merging");
    const StudyFolder& e6b = folderOf(study, "merging-connections");
    const std::string mean = retestMetric("learning", "mean");
    const std::string worst = retestMetric("learning", "worst_of_5_mean");

    out.push_back(compareSamples("E5.3 vs E1", "E5.3 > E1", "re-test mean (500 trials)", e5.metric(2, mean),
                                 e1.metric(0, mean), Expectation::Greater));
    out.push_back(compareSamples("E5.3 vs E1", "E5.3 > E1", "re-test worst-of-5 mean", e5.metric(2, worst),
                                 e1.metric(0, worst), Expectation::Greater));
    out.push_back(compareSamples("E5.3 vs E4", "E5.3 > E4", "re-test mean (500 trials)", e5.metric(2, mean),
                                 e4.metric(0, mean), Expectation::Greater));
    out.push_back(compareSamples("E5.3 vs E4", "E5.3 > E4", "re-test worst-of-5 mean", e5.metric(2, worst),
                                 e4.metric(0, worst), Expectation::Greater));
    out.push_back(compareSamples("E4 vs E1", "E4 ≈ E1", "re-test mean", e4.metric(0, mean), e1.metric(0, mean),
                                 Expectation::NotDifferent));
    const int e1Last = lastGeneration(e1, 0);
    out.push_back(compareToValue("E1 mean population vs 0", "never differs from 0",
                                 "per-run mean population fitness, all generations", e1.blockMean(0, 0, e1Last, "mean"),
                                 0.0, Expectation::NotDifferent));

    const std::string photoObs = retestMetric("photo-obstacles", "mean");
    const std::string photoFree = retestMetric("photo-free", "mean");
    out.push_back(compareSamples("E1d vs E1c", "E1d > E1c", "re-test mean (each on its own task)", e1d.metric(0, photoFree),
                                 e1c.metric(0, photoObs), Expectation::Greater));
    out.push_back(compareToValue("E1c vs chance", "at chance level", "re-test mean; chance = random Mono-9 genomes",
                                 e1c.metric(0, photoObs), refs.chance.at(chanceKey("monolithic-phototaxis-obstacles", 0)).mean,
                                 Expectation::NotDifferent));
    out.push_back(compareToValue("E1d vs chance", "well above chance", "re-test mean; chance = random Mono-9 genomes",
                                 e1d.metric(0, photoFree), refs.chance.at(chanceKey("monolithic-phototaxis", 0)).mean,
                                 Expectation::Greater));

    const int e2Last0 = lastGeneration(e2, 0);
    const int e2Last1 = lastGeneration(e2, 1);
    out.push_back(comparePaired("E2 fall at gen 100", "falls drastically", "best fitness: gen 100; gen 99",
                                e2.atGeneration(1, 0, "best"), e2.atGeneration(0, e2Last0, "best"), Expectation::Less));
    out.push_back(comparePaired("E2 fall at gen 100", "falls drastically", "mean fitness: gen 100; gen 99",
                                e2.atGeneration(1, 0, "mean"), e2.atGeneration(0, e2Last0, "mean"), Expectation::Less));
    out.push_back(comparePaired("E2 remains low", "remains low", "best fitness: gen 199; gen 99",
                                e2.atGeneration(1, e2Last1, "best"), e2.atGeneration(0, e2Last0, "best"),
                                Expectation::Less));
    out.push_back(comparePaired("E2 re-test", "gen-199 best much worse in PHOTO-free",
                                "PHOTO-free re-test mean: gen-199 best; gen-99 best", e2.metric(1, photoFree),
                                e2.metric(0, photoFree), Expectation::Less));

    out.push_back(comparePaired("E5.2 vs L1 alone", "L1+L2 much better with obstacles",
                                "PHOTO-obs re-test mean: L1+L2; L1 (avoidance lesioned)", e5.metric(1, photoObs),
                                e5.metric(1, retestMetric("photo-obstacles-without-avoidance", "mean")),
                                Expectation::Greater));
    const int e5Last1 = lastGeneration(e5, 1);
    out.push_back(comparePaired("E5.2 early rise", "mean rises in gens 0-5", "mean fitness: gen 5; gen 0",
                                e5.atGeneration(1, std::min(5, e5Last1), "mean"), e5.atGeneration(1, 0, "mean"),
                                Expectation::Greater));
    out.push_back(comparePaired("E5.2 no later rise", "the only systematic gain is in gens 0-5",
                                "mean fitness: last gen; gen 5", e5.atGeneration(1, e5Last1, "mean"),
                                e5.atGeneration(1, std::min(5, e5Last1), "mean"), Expectation::NotGreater));
    const int e5Last2 = lastGeneration(e5, 2);
    out.push_back(comparePaired("E5.3 plateau", "no substantial gain after gen 30", "mean fitness: last gen; gen 30",
                                e5.atGeneration(2, e5Last2, "mean"), e5.atGeneration(2, std::min(30, e5Last2), "mean"),
                                Expectation::NotGreater));
    out.push_back(comparePaired("E5.3 vs ideal learner", "(diagnostic, not in the paper)",
                                "LEARN mean: evolved L3; ideal learner on the same L1+L2", e5.metric(2, mean),
                                meansOf(diagnostic), Expectation::Less));

    for (const StudyFolder* e6 : {&e6a, &e6b}) {
        const std::string id = e6 == &e6a ? "E6a" : "E6b";
        const int last = lastGeneration(*e6, 3);
        out.push_back(comparePaired(id + " vs its gen 0", "mean never exceeds generation 0",
                                    "mean fitness: mean of the last 10 gens; gen 0",
                                    e6->blockMean(3, std::max(0, last - 9), last, "mean"), e6->atGeneration(3, 0, "mean"),
                                    Expectation::NotGreater));
        out.push_back(comparePaired(id + " early fall", "small fall in the first few generations",
                                    "mean fitness: mean of gens 1-5; gen 0", e6->blockMean(3, std::min(1, last), std::min(5, last), "mean"),
                                    e6->atGeneration(3, 0, "mean"), Expectation::Less));
        out.push_back(comparePaired(id + " re-test vs E5.3", "(not in the paper)",
                                    "LEARN re-test mean: after merging; the seed (E5.3 best)", e6->metric(3, mean),
                                    e5.metric(2, mean), Expectation::NotDifferent));
    }
    out.push_back(compareSamples("E6b vs E6a", "no discernible difference", "LEARN re-test mean", e6b.metric(3, mean),
                                 e6a.metric(3, mean), Expectation::NotDifferent));
    const int last = lastGeneration(e6b, 3);
    out.push_back(compareToValue("E6b size vs neutral drift", "selection against connections (size 3 < 5)",
                                 "mean connections per layer at the last gen; value = neutral-drift control",
                                 connectionSizes(e6b, 3, last),
                                 neutral.empty() ? kNan : neutral[static_cast<std::size_t>(std::min<int>(last, static_cast<int>(neutral.size()) - 1))],
                                 Expectation::Less));
    return out;
}

/// Wilcoxon of E1's per-run mean population fitness against 0, per block of 10 generations (SPEC section 7).
std::vector<Comparison> e1Blocks(const StudyFolder& e1)
{
    std::vector<Comparison> out;
    const int generations = e1.generations(0);
    const int block = std::max(1, std::min(10, generations));
    for (int first = 0; first < generations; first += block) {
        const int lastInBlock = std::min(first + block - 1, generations - 1);
        out.push_back(compareToValue("gens " + std::to_string(first) + "-" + std::to_string(lastInBlock),
                                     "never differs from 0", "per-run mean of the population mean",
                                     e1.blockMean(0, first, lastInBlock, "mean"), 0.0, Expectation::NotDifferent));
    }
    return out;
}

// ---------------------------------------------------------------- the tables

bool successful(double retestMean, double chance, double ceiling)
{
    return retestMean >= chance + 0.5 * (ceiling - chance);
}

std::string experimentTable(const Study& study, const ReferenceScores& refs, json& out)
{
    std::ostringstream md;
    md << "| ID | paper reports | final best (5 trials) median [IQR] | final population mean median [IQR] | "
          "re-test mean (500 trials) median [min, max] | re-test worst-of-5 median | chance (random genomes) | "
          "ceiling (reference) | successes |\n|---|---|---|---|---|---|---|---|---|\n";
    out = json::array();
    for (const ExperimentRow& row : experimentRows()) {
        const StudyFolder& f = folderOf(study, row.preset);
        const Summary best = summarize(f.metric(row.stage, "best_fitness"));
        const Summary mean = summarize(f.metric(row.stage, "final_mean"));
        const std::vector<double>& retests = f.metric(row.stage, retestMetric(row.retest, "mean"));
        const Summary retest = summarize(retests);
        const Summary worst = summarize(f.metric(row.stage, retestMetric(row.retest, "worst_of_5_mean")));
        const TrialScore& chance = refs.chance.at(chanceKey(row.preset, row.stage));
        const std::string ceilingRef = ceilingName(row.task);
        const TrialScore& ceiling = refs.byTask.at(row.task).at(ceilingRef);
        int successes = 0;
        for (double v : retests) successes += successful(v, chance.mean, ceiling.mean) ? 1 : 0;
        md << "| " << row.id << " | " << row.paper << " | " << medianIqr(best) << " | " << medianIqr(mean) << " | "
           << fmt(retest.median) << " [" << fmt(retest.min) << ", " << fmt(retest.max) << "] | " << fmt(worst.median)
           << " | " << fmt(chance.mean) << " (w5 " << fmt(chance.worstOf5Mean) << ") | " << fmt(ceiling.mean) << " (w5 "
           << fmt(ceiling.worstOf5Mean) << ", " << ceilingRef << ") | " << successes << "/" << retests.size() << " |\n";
        out.push_back({{"id", row.id}, {"preset", row.preset}, {"stage", row.stage}, {"task", row.task},
                       {"paper", row.paper}, {"finalBest", summaryJson(best)}, {"finalMean", summaryJson(mean)},
                       {"retestMean", summaryJson(retest)}, {"retestWorstOf5Mean", summaryJson(worst)},
                       {"retestMeanPerRun", retests}, {"chance", scoreJson(chance)}, {"ceilingReference", ceilingRef},
                       {"ceiling", scoreJson(ceiling)}, {"successes", successes},
                       {"runs", static_cast<int>(retests.size())}});
    }
    return md.str();
}

std::string referenceTable(const ReferenceScores& refs, json& out)
{
    std::ostringstream md;
    md << "| task | " ;
    for (const std::string& name : referenceNames()) md << name << " | ";
    md << "\n|---|";
    for (std::size_t i = 0; i < referenceNames().size(); ++i) md << "---|";
    md << "\n";
    out = json::object();
    for (const auto& [task, byName] : refs.byTask) {
        md << "| " << task << " | ";
        for (const std::string& name : referenceNames()) {
            const auto found = byName.find(name);
            if (found == byName.end()) {
                md << "n/a | ";
                continue;
            }
            md << fmt(found->second.mean) << " / " << fmt(found->second.worstOf5Mean) << " | ";
            out[task][name] = scoreJson(found->second);
        }
        md << "\n";
    }
    return md.str();
}

std::string chanceTable(const ReferenceScores& refs, json& out)
{
    std::ostringstream md;
    md << "| experiment stage | task | random genomes: mean / worst-of-5 mean | right / wrong touches per trial |\n"
          "|---|---|---|---|\n";
    out = json::object();
    for (const ExperimentRow& row : experimentRows()) {
        const TrialScore& s = refs.chance.at(chanceKey(row.preset, row.stage));
        md << "| " << row.id << " (" << row.preset << " stage " << row.stage << ") | " << row.task << " | "
           << fmt(s.mean) << " / " << fmt(s.worstOf5Mean) << " | " << fmt(s.meanRightTouches, 2) << " / " << fmt(s.meanWrongTouches, 2)
           << " |\n";
        out[chanceKey(row.preset, row.stage)] = scoreJson(s);
    }
    return md.str();
}

std::string diagnosticTable(const StudyFolder& e5, const std::vector<TrialScore>& diagnostic, json& out)
{
    std::ostringstream md;
    md << "| run | L1+L2 PHOTO-obs re-test | evolved L3: LEARN re-test mean (right / wrong) | ideal learner in front of "
          "the same L1+L2: mean (right / wrong) | worst-of-5 mean: evolved / ideal |\n|---|---|---|---|---|\n";
    out = json::array();
    const std::vector<double>& photo = e5.metric(1, retestMetric("photo-obstacles", "mean"));
    const std::vector<double>& learn = e5.metric(2, retestMetric("learning", "mean"));
    const std::vector<double>& learnW = e5.metric(2, retestMetric("learning", "worst_of_5_mean"));
    const std::vector<double>& right = e5.metric(2, retestMetric("learning", "mean_right_touches"));
    const std::vector<double>& wrong = e5.metric(2, retestMetric("learning", "mean_wrong_touches"));
    for (std::size_t r = 0; r < diagnostic.size(); ++r) {
        const TrialScore& d = diagnostic[r];
        md << "| " << r << " | " << fmt(photo[r]) << " | " << fmt(learn[r], 2) << " (" << fmt(right[r], 2) << " / "
           << fmt(wrong[r], 2) << ") | " << fmt(d.mean, 2) << " (" << fmt(d.meanRightTouches, 2) << " / " << fmt(d.meanWrongTouches, 2)
           << ") | " << fmt(learnW[r], 2) << " / " << fmt(d.worstOf5Mean, 2) << " |\n";
        out.push_back({{"run", r}, {"evolvedMean", number(learn[r])}, {"ideal", scoreJson(d)}});
    }
    return md.str();
}

std::string curveTable(const Study& study, json& out)
{
    // The figures' numbers at a few generations: mean over runs of the best and of the population mean.
    std::ostringstream md;
    md << "| experiment | stage | gen 0 best / mean | gen 5 | gen 30 | last gen |\n|---|---|---|---|---|---|\n";
    out = json::object();
    std::vector<std::pair<std::string, int>> stages;
    for (const ExperimentRow& row : experimentRows()) stages.emplace_back(row.preset, row.stage);
    for (const auto& [preset, stage] : stages) {
        const StudyFolder& f = folderOf(study, preset);
        const std::vector<double> best = f.runMeanCurve(stage, "best");
        const std::vector<double> mean = f.runMeanCurve(stage, "mean");
        const auto at = [&](std::size_t g) {
            g = std::min(g, best.size() - 1);
            return fmt(best[g]) + " / " + fmt(mean[g]);
        };
        md << "| " << preset << " | " << stage << " (" << f.experiment.stages[static_cast<std::size_t>(stage)].name
           << ") | " << at(0) << " | " << at(5) << " | " << at(30) << " | " << at(best.size() - 1) << " |\n";
        out[preset + "/" + std::to_string(stage)] = {{"best", best}, {"mean", mean}};
    }
    return md.str();
}

// ---------------------------------------------------------------- the learning layer

std::string learningLayerSection(const ReportOptions& options, const StudyPlan& plan, json& out)
{
    std::ostringstream md;
    if (options.traces.empty() || options.learner.empty()) return "(no traces given)\n";
    std::vector<std::string> texts;
    std::vector<std::string> sources;
    std::vector<fs::path> files;
    for (const fs::directory_entry& entry : fs::directory_iterator(options.traces))
        if (entry.path().extension() == ".csv") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files) {
        texts.push_back(readFile(p.string()));
        sources.push_back(p.string());
    }
    const ControllerFile file = loadController(options.learner);
    const int l3 = static_cast<int>(file.layout.layers.size()) - 1;
    const controller::LayerSpec& spec = file.layout.layers[static_cast<std::size_t>(l3)];
    const LearningTraceAnalysis a = analyzeLearningTraces(texts, sources, spec.name + "_out0");
    md << "Controller: `" << fs::path(options.learner).filename().string() << "` of `"
       << fs::path(options.learner).parent_path().filename().string() << "` (the E5 run with the best LEARN re-test), "
       << a.trials << " traced LEARN trials (replay --trace, seed " << plan.traceSeed << ").\n\n";
    md << "| phase | steps | layer-3 output mean | min | max |\n|---|---|---|---|---|\n";
    const auto phase = [&](const char* name, const OutputPhase& p) {
        md << "| " << name << " | " << p.steps << " | " << fmt(p.mean) << " | " << fmt(p.min) << " | " << fmt(p.max)
           << " |\n";
    };
    phase("default (before the first touch)", a.beforeFirstTouch);
    phase("after a wrong touch (until the next touch)", a.afterWrongTouch);
    phase("after a right touch (until the next touch)", a.afterRightTouch);
    md << "\nTrials with a wrong touch: " << a.trialsWithWrongTouch << " of " << a.trials
       << "; in " << a.switched << " of them the output went from below 0.5 to above 0.5 within 10 steps of the "
       << "first wrong touch. Touches: " << a.rightTouches << " right, " << a.wrongTouches << " wrong.\n\n";
    // The layer's genome: which synapses are plastic, with which rule.
    const controller::LayerGenome& layer = file.genome.layers[static_cast<std::size_t>(l3)];
    const char* inputNames[] = {"feedback", "contact A", "contact B", "bias"};
    const char* ruleNames[] = {"plain Hebb", "postsynaptic", "presynaptic", "covariance"};
    md << "Layer-3 genome (inputs feedback, contact A, contact B, bias → " << spec.shape.hidden
       << " hidden → output; a rate-0 plastic synapse never changes from its start weight in [0, 0.1]):\n\n"
          "| synapse | type | weight or sign · rule · rate |\n|---|---|---|\n";
    const int n = spec.shape.inputs + (spec.shape.bias ? 1 : 0);
    json genes = json::array();
    for (std::size_t i = 0; i < layer.synapses.size(); ++i) {
        const controller::SynapseGene& g = layer.synapses[i];
        std::string name;
        const int index = static_cast<int>(i);
        if (index < n * spec.shape.hidden) {
            const int input = index % n;
            name = std::string(input < 4 ? inputNames[input] : "?") + " → h" + std::to_string(index / n + 1);
        } else {
            name = "h" + std::to_string((index - n * spec.shape.hidden) % spec.shape.hidden + 1) + " → output";
        }
        std::string value;
        if (g.plastic) {
            value = std::string(g.sign > 0 ? "+" : "−") + " · " + ruleNames[static_cast<int>(g.rule)] + " · " +
                    fmt(controller::kLearningRates[g.rateIndex], 1);
        } else {
            value = fmt(g.weight);
        }
        md << "| " << name << " | " << (g.plastic ? "plastic" : "fixed") << " | " << value << " |\n";
        genes.push_back({{"synapse", name}, {"plastic", g.plastic}, {"weight", g.weight}, {"sign", g.sign},
                         {"rule", ruleNames[static_cast<int>(g.rule)]}, {"rate", controller::kLearningRates[g.rateIndex]}});
    }
    const auto phaseJson = [](const OutputPhase& p) {
        return json{{"steps", p.steps}, {"mean", number(p.mean)}, {"min", number(p.min)}, {"max", number(p.max)}};
    };
    out = {{"controller", options.learner}, {"trials", a.trials}, {"trialsWithWrongTouch", a.trialsWithWrongTouch},
           {"switched", a.switched}, {"rightTouches", a.rightTouches}, {"wrongTouches", a.wrongTouches},
           {"beforeFirstTouch", phaseJson(a.beforeFirstTouch)}, {"afterWrongTouch", phaseJson(a.afterWrongTouch)},
           {"afterRightTouch", phaseJson(a.afterRightTouch)}, {"genome", genes}};
    return md.str();
}

// ---------------------------------------------------------------- sensitivity

struct SensitivityRow {
    std::string label;
    std::string what;
    int runsE1 = 0;
    int runsE5 = 0;
    double e1Retest = kNan;
    int e1BlocksZero = 0;     ///< generation blocks whose mean population fitness does not differ from 0
    int e1Blocks = 0;
    double e51 = kNan;
    double e52 = kNan;
    double e52Lesion = kNan;
    double pE52 = kNan;
    double e53 = kNan;
    double pE53vsE1 = kNan;
    double idealEvolved = kNan;  ///< the ideal learner in front of the variant's E5 L1+L2 (median over runs)
    double idealCeiling = kNan;  ///< the ideal-learner reference in the variant's world
    bool e53BeatsE1 = false;
    bool e1AtZero = false;
    bool e52BeatsL1 = false;
};

SensitivityRow sensitivityRow(const std::string& label, const std::string& what, const StudyFolder& e1,
                              const StudyFolder& e5, const ReportOptions& options)
{
    SensitivityRow row;
    row.label = label;
    row.what = what;
    row.runsE1 = static_cast<int>(e1.runs.size());
    row.runsE5 = static_cast<int>(e5.runs.size());
    const std::string mean = retestMetric("learning", "mean");
    row.e1Retest = summarize(e1.metric(0, mean)).median;
    for (const Comparison& c : e1Blocks(e1)) {
        ++row.e1Blocks;
        row.e1BlocksZero += c.agrees ? 1 : 0;
    }
    row.e1AtZero = row.e1BlocksZero == row.e1Blocks;
    row.e51 = summarize(e5.metric(0, retestMetric("photo-free", "mean"))).median;
    const std::vector<double>& obs = e5.metric(1, retestMetric("photo-obstacles", "mean"));
    const std::vector<double>& lesion = e5.metric(1, retestMetric("photo-obstacles-without-avoidance", "mean"));
    row.e52 = summarize(obs).median;
    row.e52Lesion = summarize(lesion).median;
    const Comparison c52 = comparePaired("", "", "", obs, lesion, Expectation::Greater);
    row.pE52 = c52.result.pValue;
    row.e52BeatsL1 = c52.agrees;
    row.e53 = summarize(e5.metric(2, mean)).median;
    const Comparison c53 = compareSamples("", "", "", e5.metric(2, mean), e1.metric(0, mean), Expectation::Greater);
    row.pE53vsE1 = c53.result.pValue;
    row.e53BeatsE1 = c53.agrees;
    row.idealEvolved = summarize(meansOf(idealLearnerDiagnostic(e5, std::max(5, options.diagnosticTrials / 5), options))).median;
    row.idealCeiling = scoreReference(referenceController("ideal-learner"), e5.experiment.plasticity,
                                      stageContext(e5.experiment, taskOf("learning")), std::max(5, options.trials / 5),
                                      common::deriveSeed({*options.seed, kReferenceTrialsSalt}), options.threads)
                           .mean;
    return row;
}

std::string sensitivityTable(const std::vector<SensitivityRow>& rows, json& out)
{
    std::ostringstream md;
    md << "| variant (one choice changed) | runs E1 / E5 | E1 re-test | E1 mean pop. = 0 (blocks) | E5.1 re-test | "
          "E5.2 re-test vs L1 alone (p) | E5.3 re-test | E5.3 > E1 (p) | ideal learner on the run's L1+L2 | "
          "ideal-learner ceiling |\n|---|---|---|---|---|---|---|---|---|---|\n";
    out = json::array();
    for (const SensitivityRow& r : rows) {
        md << "| " << r.label << ": " << r.what << " | " << r.runsE1 << " / " << r.runsE5 << " | " << fmt(r.e1Retest, 2)
           << " | " << r.e1BlocksZero << "/" << r.e1Blocks << (r.e1AtZero ? " yes" : " **no**") << " | " << fmt(r.e51)
           << " | " << fmt(r.e52) << " vs " << fmt(r.e52Lesion) << " (" << fmtP(r.pE52) << ")"
           << (r.e52BeatsL1 ? " yes" : " **no**") << " | " << fmt(r.e53, 2) << " | " << fmtP(r.pE53vsE1)
           << (r.e53BeatsE1 ? " yes" : " **no**") << " | " << fmt(r.idealEvolved, 2) << " | " << fmt(r.idealCeiling, 2)
           << " |\n";
        out.push_back({{"variant", r.label}, {"what", r.what}, {"runsE1", r.runsE1}, {"runsE5", r.runsE5},
                       {"e1RetestMedian", number(r.e1Retest)}, {"e1BlocksAtZero", r.e1BlocksZero},
                       {"e1Blocks", r.e1Blocks}, {"e51RetestMedian", number(r.e51)}, {"e52RetestMedian", number(r.e52)},
                       {"e52LesionMedian", number(r.e52Lesion)}, {"pE52", number(r.pE52)},
                       {"e53RetestMedian", number(r.e53)}, {"pE53vsE1", number(r.pE53vsE1)},
                       {"idealOnEvolvedL1L2Median", number(r.idealEvolved)}, {"idealCeiling", number(r.idealCeiling)},
                       {"e53BeatsE1", r.e53BeatsE1}, {"e1AtZero", r.e1AtZero}, {"e52BeatsL1", r.e52BeatsL1}});
    }
    return md.str();
}

// ---------------------------------------------------------------- data and figures

/// storage::createFolders (each new folder fsynced in its parent), its error thrown naming the folder.
void makeFolders(const fs::path& folder)
{
    std::error_code error;
    if (!storage::createFolders(folder.string(), error))
        throw common::Error("cannot create " + folder.string() + ": " + error.message());
}

void copyIfExists(const fs::path& from, const fs::path& to)
{
    if (!fs::exists(from)) return;
    makeFolders(to.parent_path());
    fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

/// The small files of a job: manifest, summaries, each run's generations.csv (and for the layered jobs, whose
/// controllers the diagnostics replay, each run's stage-best files); its figures go to figures/.
void copyJob(const StudyFolder& f, const fs::path& docs, const std::string& group, bool controllers)
{
    const std::string name = fs::path(f.dir).filename().string();
    const fs::path data = docs / "data" / group / name;
    for (const char* file : {"manifest.json", "summary.json", "summary.csv"}) copyIfExists(fs::path(f.dir) / file, data / file);
    for (int r = 0; r < static_cast<int>(f.runs.size()); ++r) {
        const fs::path run = fs::path(runFolderPath(f.dir, r));
        copyIfExists(run / "generations.csv", data / run.filename() / "generations.csv");
        if (controllers)
            for (int s = 0; s < static_cast<int>(f.experiment.stages.size()); ++s)
                copyIfExists(fs::path(stageBestPath(run.string(), s)),
                             data / run.filename() / fs::path(stageBestPath(run.string(), s)).filename());
    }
    const std::string prefix = group == "main" ? name : group + "-" + name;
    for (const char* ext : {".png", ".svg"})
        copyIfExists(fs::path(f.dir) / "figures" / (std::string("fitness") + ext), docs / "figures" / (prefix + ext));
}

std::string wallTimeTable(const Study& study, double scriptSeconds, json& out)
{
    std::ostringstream md;
    md << "| job | runs | wall time (from its manifest) |\n|---|---|---|\n";
    double total = 0.0;
    out = json::object();
    const auto add = [&](const std::string& name, const StudyFolder& f) {
        md << "| " << name << " | " << f.runs.size() << " | " << fmt(f.wallSeconds / 60.0, 1) << " min |\n";
        total += f.wallSeconds;
        out[name] = f.wallSeconds;
    };
    for (const auto& [name, f] : study.main)
        if (name != "layered") add("main/" + name, f);  // layered is read from the merging folder
    for (const auto& [name, f] : study.sensitivity) add("sensitivity/" + name, f);
    md << "| **all evolve jobs** | | **" << fmt(total / 60.0, 1) << " min** |\n";
    out["totalEvolveSeconds"] = total;
    out["scriptSecondsBeforeReport"] = scriptSeconds;
    return md.str();
}

} // namespace

std::string bestLearnerFile(const std::string& dir)
{
    const StudyFolder f = loadStudyFolder(dir);
    const std::vector<double>& retests = f.metric(2, "retest.learning.mean");
    std::size_t best = 0;
    for (std::size_t r = 1; r < retests.size(); ++r)
        if (retests[r] > retests[best]) best = r;
    return stageBestPath(runFolderPath(dir, static_cast<int>(best)), 2);
}

std::string writeReproductionReport(const ReportOptions& given)
{
    ReportOptions options = given;
    // Bounded above as analyze task's flags are, so a typo cannot make the report run for days.
    if (options.trials < 5 || options.trials > 1000000)
        throw common::Error("--trials " + std::to_string(options.trials) + ": expected 5..1000000");
    if (options.randomGenomes < 1 || options.randomGenomes > 100000)
        throw common::Error("--random-genomes " + std::to_string(options.randomGenomes) + ": expected 1..100000");
    if (options.diagnosticTrials < 5 || options.diagnosticTrials > 1000000)
        throw common::Error("--diagnostic-trials " + std::to_string(options.diagnosticTrials) + ": expected 5..1000000");
    const StudyPlan plan = loadStudyPlan(given.plan);
    if (!options.seed) options.seed = plan.referenceSeed;
    const Study study = loadStudy(options.study, plan);
    const ReferenceScores refs = scoreReferences(study, options);
    const StudyFolder& e5 = folderOf(study, "layered");
    const std::vector<TrialScore> diagnostic = idealLearnerDiagnostic(e5, options.diagnosticTrials, options);
    const StudyFolder& e6b = folderOf(study, "merging-connections");
    const std::vector<double> neutral = neutralConnectionDrift(e6b.experiment, 3, 100, *options.seed);
    const std::vector<Comparison> comparisons = mainComparisons(study, refs, diagnostic, neutral);
    const std::vector<Comparison> blocks = e1Blocks(folderOf(study, "monolithic"));

    json results;
    std::ostringstream md;
    md << "# Reproduction results (generated)\n\n"
          "Written by `analyze report` (scripts/reproduce.sh) from the run folders; do not edit by hand. "
          "Fitness: PHOTO f = 1 − mean distance / arena diagonal (higher is better), LEARN f = right − wrong touches. "
          "Re-tests: each run's final best on 500 fresh trials (mean, and the mean over groups of 5 of the group's worst). "
          "Success: re-test mean ≥ chance + ½ (ceiling − chance). Tests two-sided, α = 0.05.\n\n";
    json table;
    md << "## Paper versus measured\n\n" << experimentTable(study, refs, table) << "\n";
    results["experiments"] = table;

    md << "## Comparisons\n\n" << kComparisonHeader;
    json comparisonList = json::array();
    for (const Comparison& c : comparisons) {
        md << comparisonRow(c);
        comparisonList.push_back(comparisonJson(c));
    }
    results["comparisons"] = comparisonList;
    md << "\n### E1 mean population fitness against 0, per block of 10 generations (one-sample Wilcoxon over runs)\n\n"
       << kComparisonHeader;
    json blockList = json::array();
    for (const Comparison& c : blocks) {
        md << comparisonRow(c);
        blockList.push_back(comparisonJson(c));
    }
    results["e1Blocks"] = blockList;

    const int last = e6b.generations(3) - 1;
    const double pm = e6b.experiment.ga.mutationRate;
    const double factor = e6b.experiment.ga.connectionAddFactor;
    md << "\n### E6b connection layers against neutral drift (SPEC section 6)\n\n"
       << "| generation | measured mean size per layer: median over runs [IQR] | neutral-drift control (random fitness, "
          "100 replicates) | 5 (1 − (1 − p_m)^g), every generation a mutation |\n|---|---|---|---|\n";
    json drift = json::array();
    for (int g : {0, 10, 25, 50, last}) {
        if (g > last) continue;
        const Summary measured = summarize(connectionSizes(e6b, 3, g));
        md << "| " << g << " | " << medianIqr(measured, 2) << " | " << fmt(neutral[static_cast<std::size_t>(g)], 2)
           << " | " << fmt(neutralExpected(pm, factor, g), 2) << " |\n";
        drift.push_back({{"generation", g}, {"measured", summaryJson(measured)},
                         {"neutralControl", number(neutral[static_cast<std::size_t>(g)])},
                         {"neutralFormula", neutralExpected(pm, factor, g)}});
    }
    results["connectionDrift"] = drift;

    json refJson;
    md << "\n## Reference controllers (chance levels and ceilings)\n\n"
       << options.trials << " fresh trials each, mean / worst-of-5 mean; seed " << *options.seed
       << ". `learner` is SPEC section 5's latch (flips on any wrong touch), `ideal-learner` the last-touch rule "
          "in front of the follower and the reflex, `oracle` is told the target; on LEARN, `follower` and "
          "`follower-avoid` always seek light A (their conditional input is 0). The learners are n/a on PHOTO: they "
          "replace the conditional input that carries the target there.\n\n"
       << referenceTable(refs, refJson);
    results["references"] = refJson;
    json chanceJson;
    md << "\nRandom genomes of each stage's own layout (" << options.randomGenomes << " genomes, "
       << std::max(5, options.trials / 5) << " trials each):\n\n"
       << chanceTable(refs, chanceJson);
    results["chance"] = chanceJson;

    json curves;
    md << "\n## Fitness curves (mean over runs of the per-generation best / population mean)\n\n"
       << curveTable(study, curves);
    results["curves"] = curves;

    json diagJson;
    md << "\n## Diagnostic: the ideal learner in front of each E5 run's frozen layers 1 and 2\n\n"
       << options.diagnosticTrials << " LEARN trials per run.\n\n"
       << diagnosticTable(e5, diagnostic, diagJson);
    results["idealLearnerDiagnostic"] = diagJson;

    json learning;
    md << "\n## The learning layer of one evolved controller (paper 3.2.4)\n\n" << learningLayerSection(options, plan, learning);
    results["learningLayer"] = learning;

    // E5 is read from the merging job's stages 0-2, and the merging-connections job took them over from it
    // (evolve --fork-from, tested bit for bit against a run from scratch): both E6 conditions start from the
    // same E5.3 bests. Checked here on the files.
    md << "\n## Consistency: E5 = stages 0-2 of the merging jobs\n\n";
    bool identical = true;
    for (int s = 0; s < 3; ++s)
        for (const char* metric : {"best_fitness", "final_mean"})
            identical = identical && folderOf(study, "merging-connections").metric(s, metric) == e5.metric(s, metric);
    md << (identical ? "E5 is read from the E6a job's stages 0-2 (the layered preset's three stages, same seeds); the "
                       "E6b job took these stages over (`evolve --fork-from`, bit for bit what running them again gives: "
                       "test JobFork.ForkedRunsEndBitForBitWhereARunFromScratchEnds). Every run's stage 0-2 best and "
                       "final mean are equal in both jobs, so E6a and E6b start from the same E5.3 bests.\n"
                     : "**Not identical**: the two merging jobs' first three stages differ.\n");
    results["e6StartsFromE5"] = identical;

    std::vector<SensitivityRow> rows;
    rows.push_back(sensitivityRow("main study", "SPEC defaults", folderOf(study, "monolithic"), e5, options));
    for (const SensitivityVariant& variant : plan.variantsInTableOrder()) {
        const auto l = study.sensitivity.find("layered-" + variant.label);
        if (l == study.sensitivity.end()) continue;
        const std::vector<std::string>& presets = plan.presetsOf(variant);
        if (std::find(presets.begin(), presets.end(), "monolithic") == presets.end()) {
            // The variant changes nothing E1 has: E1 is the main study's.
            rows.push_back(sensitivityRow(variant.label, variant.description + " (E1: the main study's)",
                                          folderOf(study, "monolithic"), l->second, options));
            continue;
        }
        const auto e1 = study.sensitivity.find("monolithic-" + variant.label);
        if (e1 == study.sensitivity.end()) continue;
        rows.push_back(sensitivityRow(variant.label, variant.description, e1->second, l->second, options));
    }
    json sensJson;
    md << "\n## Sensitivity studies (one choice at a time, E1 and E5)\n\n"
          "Medians over runs of the 500-trial re-test means; p: Mann-Whitney U (E5.3 vs E1) and paired Wilcoxon "
          "(E5.2 vs the same controller with L2 lesioned). 'ideal learner on the run's L1+L2': "
       << std::max(5, options.diagnosticTrials / 5) << " trials per run; ceiling: " << std::max(5, options.trials / 5)
       << " trials.\n\n"
       << sensitivityTable(rows, sensJson);
    results["sensitivity"] = sensJson;

    json wall;
    md << "\n## Wall time\n\n" << wallTimeTable(study, options.wallSeconds, wall);
    results["wallTime"] = wall;

    const fs::path docs(options.docs);
    makeFolders(docs);
    for (const auto& [name, f] : study.main)
        if (name != "layered") copyJob(f, docs, "main", name == "merging");  // layered is the merging folder
    // A layered variant's controllers too: its ideal-learner diagnostic replays them, so --analysis-only on data/
    // needs them.
    for (const auto& [name, f] : study.sensitivity) copyJob(f, docs, "sensitivity", f.experiment.name == "layered");
    writeFileAtomic((docs / "results.md").string(), md.str());
    writeFileAtomic((docs / "results.json").string(), results.dump(2) + "\n");
    return "wrote " + (docs / "results.md").string() + ", results.json, data/ and figures/";
}

} // namespace study
