// study/src/reproduction_report.cpp: `analyze report`: the Markdown and JSON results of docs/reproduction from the run folders.
#include "study/reproduction_report.h"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "controller/genome.h"
#include "storage/atomic_file.h"
#include "storage/controller_file.h"
#include "storage/folders.h"
#include "storage/json_text.h"
#include "storage/output_folder.h"
#include "study/learning_traces.h"
#include "study/neutral_drift.h"
#include "study/reproduction_steps.h"
#include "study/study_folder.h"
#include "study/study_plan.h"

namespace study {

using namespace evolution;
using namespace storage;

namespace fs = std::filesystem;

namespace {

using nlohmann::json;

// The project's one finite-or-null rule, under the short name this file's writers use.
json number(double v) { return storage::finiteOrNull(v); }

/// The learning layer of one evolved controller: its traced output by phase and its genome.
std::string learningLayerSection(const ReproductionReportOptions& options, const StudyPlan& plan, json& out)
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
        md << "| " << name << " | " << p.steps << " | " << figureText(p.mean) << " | " << figureText(p.min) << " | "
           << figureText(p.max) << " |\n";
    };
    phase("default (before the first touch)", a.beforeFirstTouch);
    phase("after a wrong touch (until the next touch)", a.afterWrongTouch);
    phase("after a right touch (until the next touch)", a.afterRightTouch);
    md << "\nTrials with a wrong touch: " << a.trialsWithWrongTouch << " of " << a.trials << "; in " << a.switched
       << " of them the output went from below 0.5 to above 0.5 within 10 steps of the "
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
                figureText(controller::kLearningRates[g.rateIndex], 1);
        } else {
            value = figureText(g.weight);
        }
        md << "| " << name << " | " << (g.plastic ? "plastic" : "fixed") << " | " << value << " |\n";
        genes.push_back({{"synapse", name},
                         {"plastic", g.plastic},
                         {"weight", g.weight},
                         {"sign", g.sign},
                         {"rule", ruleNames[static_cast<int>(g.rule)]},
                         {"rate", controller::kLearningRates[g.rateIndex]}});
    }
    const auto phaseJson = [](const OutputPhase& p) {
        return json{{"steps", p.steps}, {"mean", number(p.mean)}, {"min", number(p.min)}, {"max", number(p.max)}};
    };
    out = {{"controller", options.learner},
           {"trials", a.trials},
           {"trialsWithWrongTouch", a.trialsWithWrongTouch},
           {"switched", a.switched},
           {"rightTouches", a.rightTouches},
           {"wrongTouches", a.wrongTouches},
           {"beforeFirstTouch", phaseJson(a.beforeFirstTouch)},
           {"afterWrongTouch", phaseJson(a.afterWrongTouch)},
           {"afterRightTouch", phaseJson(a.afterRightTouch)},
           {"genome", genes}};
    return md.str();
}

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
    for (const char* file : {"manifest.json", "summary.json", "summary.csv"})
        copyIfExists(fs::path(f.dir) / file, data / file);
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

}  // namespace

std::string bestLearnerFile(const std::string& dir)
{
    const StudyFolder f = loadStudyFolder(dir);
    const std::vector<double>& retests = f.metric(2, "retest.learning.mean");
    std::size_t best = 0;
    for (std::size_t r = 1; r < retests.size(); ++r)
        if (retests[r] > retests[best]) best = r;
    return stageBestPath(runFolderPath(dir, static_cast<int>(best)), 2);
}

std::string writeReproductionReport(const ReproductionReportOptions& given)
{
    ReproductionReportOptions options = given;
    // Bounded above as analyze task's flags are, so a typo cannot make the report run for days.
    if (options.trials < 5 || options.trials > 1000000)
        throw common::Error("--trials " + std::to_string(options.trials) + ": expected 5..1000000");
    if (options.randomGenomes < 1 || options.randomGenomes > 100000)
        throw common::Error("--random-genomes " + std::to_string(options.randomGenomes) + ": expected 1..100000");
    if (options.diagnosticTrials < 5 || options.diagnosticTrials > 1000000)
        throw common::Error("--diagnostic-trials " + std::to_string(options.diagnosticTrials) +
                            ": expected 5..1000000");
    const StudyPlan plan = loadStudyPlan(given.plan);
    if (!options.seed) options.seed = plan.referenceSeed;
    const ReproductionStudy study = loadReproductionStudy(options.study, plan);
    const ReferenceScores refs = scoreReferences(study, options);
    const StudyFolder& e5 = study.folder("layered");
    const std::vector<TrialScore> diagnostic = idealLearnerDiagnostic(e5, options.diagnosticTrials, options);
    const StudyFolder& e6b = study.folder("merging-connections");
    const std::vector<double> neutral = neutralConnectionDrift(e6b.experiment, 3, 100, *options.seed);
    const std::vector<Comparison> comparisons = mainComparisons(study, refs, diagnostic, neutral);
    const std::vector<Comparison> blocks =
        e1Blocks(study.folder("monolithic"), plan.comparisonClaim("E1 mean population vs 0"));

    json results;
    std::ostringstream md;
    md << "# Reproduction results (generated)\n\n"
          "Written by `analyze report` (scripts/reproduce.sh) from the run folders; do not edit by hand. "
          "Fitness: PHOTO f = 1 − mean distance / arena diagonal (higher is better), LEARN f = right − wrong touches. "
          "Re-tests: each run's final best on 500 fresh trials (mean, and the mean over groups of 5 of the group's "
          "worst). "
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

    json drift;
    md << "\n### E6b connection layers against neutral drift (SPEC section 6)\n\n"
       << connectionDriftTable(e6b, neutral, drift);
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
       << chanceTable(study, refs, chanceJson);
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
    md << "\n## The learning layer of one evolved controller (paper 3.2.4)\n\n"
       << learningLayerSection(options, plan, learning);
    results["learningLayer"] = learning;

    // E5 is read from the merging job's stages 0-2, and the merging-connections job took them over from it
    // (evolve --fork-from, tested bit for bit against a run from scratch): both E6 conditions start from the
    // same E5.3 bests. Checked here on the files.
    md << "\n## Consistency: E5 = stages 0-2 of the merging jobs\n\n";
    bool identical = true;
    for (int s = 0; s < 3; ++s)
        for (const char* metric : {"best_fitness", "final_mean"})
            identical = identical && study.folder("merging-connections").metric(s, metric) == e5.metric(s, metric);
    md << (identical
               ? "E5 is read from the E6a job's stages 0-2 (the layered preset's three stages, same seeds); the "
                 "E6b job took these stages over (`evolve --fork-from`, bit for bit what running them again gives: "
                 "test JobFork.ForkedRunsEndBitForBitWhereARunFromScratchEnds). Every run's stage 0-2 best and "
                 "final mean are equal in both jobs, so E6a and E6b start from the same E5.3 bests.\n"
               : "**Not identical**: the two merging jobs' first three stages differ.\n");
    results["e6StartsFromE5"] = identical;

    const std::vector<SensitivityRow> rows = sensitivityRows(study, options);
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

}  // namespace study
