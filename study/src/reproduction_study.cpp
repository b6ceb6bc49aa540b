// study/src/reproduction_study.cpp: the computing steps of `analyze report`: the study's folders, the reference
// scores, the comparisons with the plan's claims and the sensitivity rows (study/reproduction_steps.h).
#include "study/reproduction_steps.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "common/rng.h"
#include "controller/connection_layer.h"
#include "evolution/reference_controllers.h"
#include "evolution/stage_plan.h"
#include "storage/controller_file.h"
#include "storage/output_folder.h"
#include "study/reference_scores.h"

namespace study {

using namespace evolution;
using namespace storage;

namespace fs = std::filesystem;

namespace {

// Salts of the report's own streams, all derived from the plan's referenceSeed: they only keep the streams apart
// and are matched by nothing outside this file (changing one changes every table, as a new seed would).
constexpr std::uint64_t kReferenceTrialsSalt = 1;      // the reference controllers' trials
constexpr std::uint64_t kDiagnosticTrialsSalt = 2;     // the ideal-learner diagnostic's trials
constexpr std::uint64_t kRandomGenomeSalt = 77;        // random genome g of a chance level
constexpr std::uint64_t kRandomGenomeTrialsSalt = 78;  // random genome g's trials

/// Random genomes of a stage's layout: the mean over genomes of their scores on trials / 5 trials each.
TrialScore randomGenomeScore(const ExperimentConfig& experiment, int stage, const TaskConfig& task,
                             const ReproductionReportOptions& options)
{
    const controller::ControllerLayout layout = planStage(experiment, stage).layout;
    const int trials = std::max(5, options.trials / 5);
    TrialScore total;
    total.mean = total.worstOf5Mean = total.meanDistance = total.meanRightTouches = total.meanWrongTouches = 0.0;
    for (int g = 0; g < options.randomGenomes; ++g) {
        const ReferenceController random = randomReference(
            layout, common::deriveSeed({*options.seed, kRandomGenomeSalt, static_cast<std::uint64_t>(g)}));
        const TrialScore s =
            scoreReference(random, experiment.plasticity, trialContext(experiment, task), trials,
                           common::deriveSeed({*options.seed, kRandomGenomeTrialsSalt, static_cast<std::uint64_t>(g)}),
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

int lastGeneration(const StudyFolder& folder, int stage) { return folder.generations(stage) - 1; }

SensitivityRow sensitivityRow(const std::string& label, const std::string& what, const StudyFolder& e1,
                              const StudyFolder& e5, const std::string& claim, const ReproductionReportOptions& options)
{
    SensitivityRow row;
    row.label = label;
    row.what = what;
    row.runsE1 = static_cast<int>(e1.runs.size());
    row.runsE5 = static_cast<int>(e5.runs.size());
    const std::string mean = retestMetric("learning", "mean");
    row.e1Retest = summarize(e1.metric(0, mean)).median;
    for (const Comparison& c : e1Blocks(e1, claim)) {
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
    row.idealEvolved =
        summarize(meansOf(idealLearnerDiagnostic(e5, std::max(5, options.diagnosticTrials / 5), options))).median;
    row.idealCeiling =
        scoreReference(referenceController("ideal-learner"), e5.experiment.plasticity,
                       trialContext(e5.experiment, referenceTask("learning")), std::max(5, options.trials / 5),
                       common::deriveSeed({*options.seed, kReferenceTrialsSalt}), options.threads)
            .mean;
    return row;
}

}  // namespace

std::string mainFolderName(const std::string& preset) { return preset == "layered" ? "merging" : preset; }

ReproductionStudy loadReproductionStudy(const std::string& dir, const StudyPlan& plan)
{
    ReproductionStudy study;
    study.plan = plan;
    const fs::path mainDir = fs::path(dir) / "main";
    if (!fs::is_directory(mainDir))
        throw common::Error("--study " + dir + ": no main/ folder (run scripts/reproduce.sh)");
    for (const ExperimentClaim& row : plan.experimentClaims) {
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

TaskConfig referenceTask(const std::string& key)
{
    if (key == "photo-free") return defaultTask(TaskKind::Phototaxis, 0);
    if (key == "photo-obstacles") return defaultTask(TaskKind::Phototaxis, 10);
    TaskConfig task = defaultTask(TaskKind::Learning, 10);
    if (key == "learning-biased") task.targetAProbability = 2.0 / 3.0;
    return task;
}

std::string retestMetric(const std::string& retest, const std::string& field)
{
    return "retest." + retest + "." + field;
}

std::string chanceKey(const std::string& preset, int stage) { return preset + "/" + std::to_string(stage); }

const std::vector<std::string>& referenceNames()
{
    static const std::vector<std::string> names{"stationary", "follower",      "follower-avoid",
                                                "learner",    "ideal-learner", "oracle"};
    return names;
}

ReferenceScores scoreReferences(const ReproductionStudy& study, const ReproductionReportOptions& options)
{
    ReferenceScores scores;
    const ExperimentConfig& base = study.folder("monolithic").experiment;  // the SPEC's world and plasticity
    for (const char* key : {"photo-free", "photo-obstacles", "learning", "learning-biased"}) {
        const TaskConfig task = referenceTask(key);
        for (const std::string& name : referenceNames()) {
            // The learners replace the conditional input, so in PHOTO (no feedback) they ignore the task's target.
            if (task.kind == TaskKind::Phototaxis && (name == "learner" || name == "ideal-learner")) continue;
            const ReferenceController reference = referenceController(name);
            scores.byTask[key][name] =
                scoreReference(reference, base.plasticity, trialContext(base, task), options.trials,
                               common::deriveSeed({*options.seed, kReferenceTrialsSalt}), options.threads);
        }
    }
    for (const ExperimentClaim& row : study.plan.experimentClaims) {
        const std::string k = chanceKey(row.preset, row.stage);
        if (scores.chance.count(k)) continue;
        const StudyFolder& folder = study.folder(row.preset);
        scores.chance[k] = randomGenomeScore(folder.experiment, row.stage, referenceTask(row.task), options);
    }
    return scores;
}

std::string ceilingName(const std::string& task)
{
    if (task == "photo-free") return "follower";
    if (task == "photo-obstacles") return "follower-avoid";
    return "ideal-learner";
}

std::vector<TrialScore> idealLearnerDiagnostic(const StudyFolder& layered, int trials,
                                               const ReproductionReportOptions& options)
{
    std::vector<TrialScore> perRun;
    for (int r = 0; r < static_cast<int>(layered.runs.size()); ++r) {
        const std::string path = stageBestPath(runFolderPath(layered.dir, r), 1);
        const ControllerFile file = loadController(path);
        const ReferenceController ideal = withIdealLearner(path, file.layout, file.genome);
        perRun.push_back(scoreReference(ideal, file.plasticity,
                                        trialContext(layered.experiment, referenceTask("learning")), trials,
                                        common::deriveSeed({*options.seed, kDiagnosticTrialsSalt}), options.threads));
    }
    return perRun;
}

std::vector<double> meansOf(const std::vector<TrialScore>& scores)
{
    std::vector<double> values;
    for (const TrialScore& s : scores) values.push_back(s.mean);
    return values;
}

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

double neutralExpected(double mutationRate, double addFactor, int events)
{
    controller::ConnectionMutation mutation;
    mutation.probability = mutationRate;
    mutation.addFactor = addFactor;
    return controller::neutralExpectedSize(0.0, events, mutation);
}

std::vector<Comparison> mainComparisons(const ReproductionStudy& study, const ReferenceScores& refs,
                                        const std::vector<TrialScore>& diagnostic, const std::vector<double>& neutral)
{
    const auto claim = [&](const std::string& id) { return study.plan.comparisonClaim(id); };
    std::vector<Comparison> out;
    const StudyFolder& e1 = study.folder("monolithic");
    const StudyFolder& e1c = study.folder("monolithic-phototaxis-obstacles");
    const StudyFolder& e1d = study.folder("monolithic-phototaxis");
    const StudyFolder& e2 = study.folder("incremental");
    const StudyFolder& e4 = study.folder("modularised-learning");
    const StudyFolder& e5 = study.folder("layered");
    const StudyFolder& e6a = study.folder("merging");
    const StudyFolder& e6b = study.folder("merging-connections");
    const std::string mean = retestMetric("learning", "mean");
    const std::string worst = retestMetric("learning", "worst_of_5_mean");

    out.push_back(compareSamples("E5.3 vs E1", claim("E5.3 vs E1"), "re-test mean (500 trials)", e5.metric(2, mean),
                                 e1.metric(0, mean), Expectation::Greater));
    out.push_back(compareSamples("E5.3 vs E1", claim("E5.3 vs E1"), "re-test worst-of-5 mean", e5.metric(2, worst),
                                 e1.metric(0, worst), Expectation::Greater));
    out.push_back(compareSamples("E5.3 vs E4", claim("E5.3 vs E4"), "re-test mean (500 trials)", e5.metric(2, mean),
                                 e4.metric(0, mean), Expectation::Greater));
    out.push_back(compareSamples("E5.3 vs E4", claim("E5.3 vs E4"), "re-test worst-of-5 mean", e5.metric(2, worst),
                                 e4.metric(0, worst), Expectation::Greater));
    out.push_back(compareSamples("E4 vs E1", claim("E4 vs E1"), "re-test mean", e4.metric(0, mean), e1.metric(0, mean),
                                 Expectation::NotDifferent));
    const int e1Last = lastGeneration(e1, 0);
    out.push_back(compareToValue("E1 mean population vs 0", claim("E1 mean population vs 0"),
                                 "per-run mean population fitness, all generations", e1.blockMean(0, 0, e1Last, "mean"),
                                 0.0, Expectation::NotDifferent));

    const std::string photoObs = retestMetric("photo-obstacles", "mean");
    const std::string photoFree = retestMetric("photo-free", "mean");
    out.push_back(compareSamples("E1d vs E1c", claim("E1d vs E1c"), "re-test mean (each on its own task)",
                                 e1d.metric(0, photoFree), e1c.metric(0, photoObs), Expectation::Greater));
    out.push_back(compareToValue("E1c vs chance", claim("E1c vs chance"),
                                 "re-test mean; chance = random Mono-9 genomes", e1c.metric(0, photoObs),
                                 refs.chance.at(chanceKey("monolithic-phototaxis-obstacles", 0)).mean,
                                 Expectation::NotDifferent));
    out.push_back(compareToValue("E1d vs chance", claim("E1d vs chance"),
                                 "re-test mean; chance = random Mono-9 genomes", e1d.metric(0, photoFree),
                                 refs.chance.at(chanceKey("monolithic-phototaxis", 0)).mean, Expectation::Greater));

    const int e2Last0 = lastGeneration(e2, 0);
    const int e2Last1 = lastGeneration(e2, 1);
    out.push_back(comparePaired("E2 fall at gen 100", claim("E2 fall at gen 100"), "best fitness: gen 100; gen 99",
                                e2.atGeneration(1, 0, "best"), e2.atGeneration(0, e2Last0, "best"), Expectation::Less));
    out.push_back(comparePaired("E2 fall at gen 100", claim("E2 fall at gen 100"), "mean fitness: gen 100; gen 99",
                                e2.atGeneration(1, 0, "mean"), e2.atGeneration(0, e2Last0, "mean"), Expectation::Less));
    out.push_back(comparePaired("E2 remains low", claim("E2 remains low"), "best fitness: gen 199; gen 99",
                                e2.atGeneration(1, e2Last1, "best"), e2.atGeneration(0, e2Last0, "best"),
                                Expectation::Less));
    out.push_back(comparePaired("E2 re-test", claim("E2 re-test"), "PHOTO-free re-test mean: gen-199 best; gen-99 best",
                                e2.metric(1, photoFree), e2.metric(0, photoFree), Expectation::Less));

    out.push_back(comparePaired("E5.2 vs L1 alone", claim("E5.2 vs L1 alone"),
                                "PHOTO-obs re-test mean: L1+L2; L1 (avoidance lesioned)", e5.metric(1, photoObs),
                                e5.metric(1, retestMetric("photo-obstacles-without-avoidance", "mean")),
                                Expectation::Greater));
    const int e5Last1 = lastGeneration(e5, 1);
    out.push_back(comparePaired("E5.2 early rise", claim("E5.2 early rise"), "mean fitness: gen 5; gen 0",
                                e5.atGeneration(1, std::min(5, e5Last1), "mean"), e5.atGeneration(1, 0, "mean"),
                                Expectation::Greater));
    out.push_back(comparePaired("E5.2 no later rise", claim("E5.2 no later rise"), "mean fitness: last gen; gen 5",
                                e5.atGeneration(1, e5Last1, "mean"), e5.atGeneration(1, std::min(5, e5Last1), "mean"),
                                Expectation::NotGreater));
    const int e5Last2 = lastGeneration(e5, 2);
    out.push_back(comparePaired("E5.3 plateau", claim("E5.3 plateau"), "mean fitness: last gen; gen 30",
                                e5.atGeneration(2, e5Last2, "mean"), e5.atGeneration(2, std::min(30, e5Last2), "mean"),
                                Expectation::NotGreater));
    out.push_back(comparePaired("E5.3 vs ideal learner", claim("E5.3 vs ideal learner"),
                                "LEARN mean: evolved L3; ideal learner on the same L1+L2", e5.metric(2, mean),
                                meansOf(diagnostic), Expectation::Less));

    for (const StudyFolder* e6 : {&e6a, &e6b}) {
        const std::string id = e6 == &e6a ? "E6a" : "E6b";
        const int last = lastGeneration(*e6, 3);
        out.push_back(comparePaired(id + " vs its gen 0", claim(id + " vs its gen 0"),
                                    "mean fitness: mean of the last 10 gens; gen 0",
                                    e6->blockMean(3, std::max(0, last - 9), last, "mean"),
                                    e6->atGeneration(3, 0, "mean"), Expectation::NotGreater));
        out.push_back(comparePaired(id + " early fall", claim(id + " early fall"),
                                    "mean fitness: mean of gens 1-5; gen 0",
                                    e6->blockMean(3, std::min(1, last), std::min(5, last), "mean"),
                                    e6->atGeneration(3, 0, "mean"), Expectation::Less));
        out.push_back(comparePaired(id + " re-test vs E5.3", claim(id + " re-test vs E5.3"),
                                    "LEARN re-test mean: after merging; the seed (E5.3 best)", e6->metric(3, mean),
                                    e5.metric(2, mean), Expectation::NotDifferent));
    }
    out.push_back(compareSamples("E6b vs E6a", claim("E6b vs E6a"), "LEARN re-test mean", e6b.metric(3, mean),
                                 e6a.metric(3, mean), Expectation::NotDifferent));
    const int last = lastGeneration(e6b, 3);
    out.push_back(compareToValue(
        "E6b size vs neutral drift", claim("E6b size vs neutral drift"),
        "mean connections per layer at the last gen; value = neutral-drift control", connectionSizes(e6b, 3, last),
        neutral.empty() ? kNan
                        : neutral[static_cast<std::size_t>(std::min<int>(last, static_cast<int>(neutral.size()) - 1))],
        Expectation::Less));
    return out;
}

std::vector<Comparison> e1Blocks(const StudyFolder& e1, const std::string& claim)
{
    std::vector<Comparison> out;
    const int generations = e1.generations(0);
    const int block = std::max(1, std::min(10, generations));
    for (int first = 0; first < generations; first += block) {
        const int lastInBlock = std::min(first + block - 1, generations - 1);
        out.push_back(compareToValue("gens " + std::to_string(first) + "-" + std::to_string(lastInBlock), claim,
                                     "per-run mean of the population mean", e1.blockMean(0, first, lastInBlock, "mean"),
                                     0.0, Expectation::NotDifferent));
    }
    return out;
}

bool successful(double retestMean, double chance, double ceiling)
{
    return retestMean >= chance + 0.5 * (ceiling - chance);
}

std::vector<SensitivityRow> sensitivityRows(const ReproductionStudy& study, const ReproductionReportOptions& options)
{
    const std::string claim = study.plan.comparisonClaim("E1 mean population vs 0");
    const StudyFolder& e5 = study.folder("layered");
    std::vector<SensitivityRow> rows;
    rows.push_back(sensitivityRow("main study", "SPEC defaults", study.folder("monolithic"), e5, claim, options));
    for (const SensitivityVariant& variant : study.plan.variantsInTableOrder()) {
        const auto l = study.sensitivity.find("layered-" + variant.label);
        if (l == study.sensitivity.end()) continue;
        const std::vector<std::string>& presets = study.plan.presetsOf(variant);
        if (std::find(presets.begin(), presets.end(), "monolithic") == presets.end()) {
            // The variant changes nothing E1 has: E1 is the main study's.
            rows.push_back(sensitivityRow(variant.label, variant.description + " (E1: the main study's)",
                                          study.folder("monolithic"), l->second, claim, options));
            continue;
        }
        const auto e1 = study.sensitivity.find("monolithic-" + variant.label);
        if (e1 == study.sensitivity.end()) continue;
        rows.push_back(sensitivityRow(variant.label, variant.description, e1->second, l->second, claim, options));
    }
    return rows;
}

}  // namespace study
