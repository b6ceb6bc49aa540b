// report/page.cpp: reading output folders into the page's data, the comparison, and the HTML around it.
#include "report/page.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "common/error.h"
#include "common/number_text.h"
#include "common/rng.h"
#include "controller/layered_controller.h"
#include "evolution/experiment.h"
#include "evolution/reference_controllers.h"
#include "evolution/stage_plan.h"
#include "evolution/summary.h"
#include "evolution/task.h"
#include "evolution/trace.h"
#include "page_parts.h"
#include "report/comparison.h"
#include "report/replay_data.h"
#include "report_assets.h"
#include "storage/atomic_file.h"
#include "storage/controller_file.h"
#include "storage/experiment_file.h"
#include "storage/generations_csv.h"
#include "storage/manifest.h"
#include "storage/output_folder.h"
#include "study/rank_tests.h"
#include "study/reference_scores.h"
#include "study/study_folder.h"

namespace report {

namespace detail {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

const storage::SummaryMetric* findMetric(const study::StudyFolder& folder, int stage, const std::string& name)
{
    if (stage < 0 || static_cast<std::size_t>(stage) >= folder.metrics.size()) return nullptr;
    for (const storage::SummaryMetric& m : folder.metrics[static_cast<std::size_t>(stage)])
        if (m.name == name) return &m;
    return nullptr;
}

nlohmann::json summaryRow(const std::string& name, const std::vector<double>& values)
{
    std::vector<double> finite;
    for (double v : values)
        if (std::isfinite(v)) finite.push_back(v);
    const evolution::Summary s = evolution::summarize(finite);
    return {{"metric", name},
            {"n", s.n},
            {"mean", number(s.mean)},
            {"median", number(s.median)},
            {"q1", number(s.q1)},
            {"q3", number(s.q3)},
            {"min", number(s.min)},
            {"max", number(s.max)},
            {"iqr", number(s.q3 - s.q1)}};
}

}  // namespace detail

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using detail::findMetric;
using detail::LoadedFolder;
using detail::number;
using detail::summaryRow;

bool endsWith(const std::string& text, const std::string& suffix)
{
    return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string taskText(const evolution::TaskConfig& task)
{
    return std::string(evolution::toString(task.kind)) + ", " + std::to_string(task.obstacles) + " obstacles, " +
        std::to_string(task.steps) + " steps";
}

std::string joined(const std::vector<std::string>& words)
{
    std::string text;
    for (const std::string& w : words) text += (text.empty() ? "" : " ") + w;
    return text;
}

/// Per generation of `stage`: the values over runs of `column` (runs shorter than the first are skipped where they
/// have no row).
std::vector<std::vector<double>> perGeneration(const study::StudyFolder& folder, int stage,
                                               double storage::GenerationRow::*column)
{
    std::vector<std::vector<double>> values;
    for (const std::vector<storage::GenerationRow>& rows : folder.runs) {
        for (const storage::GenerationRow& row : rows) {
            if (row.stage != stage || row.generation < 0) continue;
            const std::size_t g = static_cast<std::size_t>(row.generation);
            if (values.size() <= g) values.resize(g + 1);
            values[g].push_back(row.*column);
        }
    }
    return values;
}

/// The generation whose mean over runs is highest (the first of equals; 0 if none is finite).
std::size_t bestGeneration(const std::vector<std::vector<double>>& values)
{
    std::size_t best = 0;
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t g = 0; g < values.size(); ++g) {
        const double mean = evolution::summarize(values[g]).mean;
        if (std::isfinite(mean) && mean > top) {
            top = mean;
            best = g;
        }
    }
    return best;
}

/// Mean, min and max over runs at each kept generation.
json curve(const std::vector<std::vector<double>>& values, const std::vector<std::size_t>& kept)
{
    json mean = json::array(), min = json::array(), max = json::array();
    for (std::size_t g : kept) {
        const evolution::Summary s = evolution::summarize(values[g]);
        mean.push_back(number(s.mean));
        min.push_back(number(s.min));
        max.push_back(number(s.max));
    }
    return {{"mean", mean}, {"min", min}, {"max", max}};
}

/// A stage's two curves (best and population mean): every generation up to kMaxCurvePoints, else thinned with
/// keptGenerations, the generations kept listed in "x".
json stageCurves(const study::StudyFolder& folder, int stage)
{
    const std::vector<std::vector<double>> best = perGeneration(folder, stage, &storage::GenerationRow::best);
    const std::vector<std::vector<double>> mean = perGeneration(folder, stage, &storage::GenerationRow::mean);
    const std::size_t count = std::max(best.size(), mean.size());
    std::vector<std::vector<double>> bestAll = best, meanAll = mean;
    bestAll.resize(count);
    meanAll.resize(count);
    const std::vector<std::size_t> kept = keptGenerations(count, {bestGeneration(bestAll), bestGeneration(meanAll)});
    json curves = {{"best", curve(bestAll, kept)}, {"mean", curve(meanAll, kept)}};
    if (kept.size() < count) curves["x"] = kept;  // absent: one point per generation, from 0
    return curves;
}

/// The score a reference gets on the stage's task, aggregated like the stage's fitness.
double referenceScore(const std::string& name, const evolution::ExperimentConfig& experiment,
                      const evolution::StageConfig& stage, const ReportOptions& options)
{
    const evolution::ReferenceController reference = evolution::referenceController(name);
    const evolution::TrialScore score =
        study::scoreReference(reference, experiment.plasticity, evolution::trialContext(experiment, stage.task),
                              options.referenceTrials, options.referenceSeed, options.threads);
    return experiment.ga.aggregation == evolution::Aggregation::Min ? score.worstOf5Mean : score.mean;
}

/// The controller file a run's replays use: best.json, or the last stage's best if best.json is missing.
std::string finalBestFile(const std::string& runDir, int stages)
{
    const fs::path best = fs::path(runDir) / "best.json";
    if (fs::exists(best)) return best.string();
    for (int k = stages - 1; k >= 0; --k) {
        const fs::path stage = fs::path(runDir) / ("stage-" + std::to_string(k) + "-best.json");
        if (fs::exists(stage)) return stage.string();
    }
    return {};
}

/// Replays of one controller file: trials 0..count-1 of its recorded trial seeds, each an exact re-run.
void addReplays(const std::string& path, int folder, int run, const std::string& prefix, int count, json& replays,
                json* ids)
{
    const storage::ControllerFile file = storage::loadController(path);
    evolution::TrialContext context;
    context.task = file.task;
    if (!file.experiment.is_null())
        context = evolution::trialContext(storage::recordedExperimentFromJson(file.experiment, path + ": experiment"),
                                          file.task);
    controller::Controller ctrl = [&] {
        try {
            return controller::Controller::build(file.layout, file.genome, file.plasticity);
        } catch (const common::Error& e) {
            common::rethrowWithContext(path, e);
        }
    }();
    const int trials = std::min(count, static_cast<int>(file.trialSeeds.size()));
    for (int t = 0; t < trials; ++t) {
        const std::uint64_t seed = file.trialSeeds[static_cast<std::size_t>(t)];
        evolution::TraceRecorder recorder(ctrl);
        const evolution::TrialResult result = evolution::runTrial(ctrl, context, seed, &recorder);
        ReplayInfo info;
        info.folder = folder;
        info.run = run;
        info.trial = t;
        info.seed = seed;
        info.fitness = result.fitness;
        const char target = result.target == sim::LightId::A ? 'A' : 'B';
        info.label = prefix + "trial " + std::to_string(t) + " (" + evolution::toString(file.task.kind) + ", target " +
            target + ", fitness " + common::fixedNumber(result.fitness, 3) + ")";
        json replay = replayJson(recorder.recording(), ctrl, info);
        // Exact: the recorded trial's fitness, bit for bit (both NaN counts as equal).
        if (static_cast<std::size_t>(t) < file.trials.size()) {
            const double recorded = file.trials[static_cast<std::size_t>(t)].fitness;
            replay["reproduced"] = recorded == result.fitness || (std::isnan(recorded) && std::isnan(result.fitness));
        }
        replay["source"] = path;
        if (ids) ids->push_back(replays.size());
        replays.push_back(std::move(replay));
    }
}

/// Replays of a reference controller on fresh learning trials (as `replay --reference NAME --task learning
/// --seed S` runs them).
void addReferenceReplays(const std::string& name, int count, std::uint64_t seed, json& replays)
{
    const evolution::ReferenceController reference = evolution::referenceController(name);
    evolution::TrialContext context;
    context.task = evolution::defaultTask(evolution::TaskKind::Learning, 10);
    const controller::Controller ctrl = controller::Controller::build(reference.layout, reference.genome);
    for (int t = 0; t < count; ++t) {
        const std::uint64_t trialSeed = common::deriveSeed({seed, static_cast<std::uint64_t>(t)});
        evolution::TraceRecorder recorder(ctrl);
        const evolution::TrialResult result =
            evolution::runReferenceTrial(reference, {}, context, trialSeed, {}, &recorder);
        ReplayInfo info;
        info.trial = t;
        info.seed = trialSeed;
        info.fitness = result.fitness;
        info.label = "reference " + name + " (" + reference.layoutName + "), trial " + std::to_string(t) +
            " (learning, target " + (result.target == sim::LightId::A ? "A" : "B") + ", fitness " +
            common::fixedNumber(result.fitness, 3) + ")";
        json replay = replayJson(recorder.recording(), ctrl, info);
        replay["source"] = "reference " + name;
        replays.push_back(std::move(replay));
    }
}

json folderJson(const LoadedFolder& loaded, int index, const ReportOptions& options, json& replays)
{
    json leftOut = json::array();
    const study::StudyFolder& folder = loaded.study;
    const evolution::ExperimentConfig& experiment = folder.experiment;
    const storage::Manifest& manifest = folder.manifest;
    json f;
    f["dir"] = folder.dir;
    f["label"] = loaded.label;
    json runSeeds = json::array();
    for (std::uint64_t seed : manifest.runSeeds) runSeeds.push_back(std::to_string(seed));
    json resumes = json::array();
    for (const json& r : manifest.resumes) {
        std::vector<std::string> command;
        if (r.contains("commandLine") && r.at("commandLine").is_array())
            for (const json& word : r.at("commandLine"))
                if (word.is_string()) command.push_back(word.get<std::string>());
        resumes.push_back({{"time", r.value("time", std::string())}, {"command", joined(command)}});
    }
    f["manifest"] = {{"experiment", experiment.name},
                     {"id", experiment.id},
                     {"paperSection", experiment.paperSection},
                     {"description", experiment.description},
                     {"jobSeed", std::to_string(experiment.seed)},
                     {"conditionalReading", controller::toString(experiment.layoutOptions.conditionalReading)},
                     {"runSeeds", runSeeds},
                     {"commit", manifest.gitCommit},
                     {"version", manifest.version},
                     {"command", joined(manifest.commandLine)},
                     {"startTime", manifest.startTime},
                     {"endTime", manifest.endTime},
                     {"resumes", resumes}};
    json stages = json::array();
    for (int k = 0; k < static_cast<int>(experiment.stages.size()); ++k) {
        const evolution::StageConfig& stage = experiment.stages[static_cast<std::size_t>(k)];
        json s;
        s["name"] = stage.name;
        s["task"] = taskText(stage.task);
        s["generations"] = stage.generations;
        s["curves"] = stageCurves(folder, k);
        json lines = json::array();
        if (options.referenceTrials > 0) {
            const std::string how = experiment.ga.aggregation == evolution::Aggregation::Min ? "worst-of-5" : "mean";
            lines.push_back({{"label", "chance (stationary, " + how + ")"},
                             {"value", number(loaded.chance[static_cast<std::size_t>(k)])}});
            lines.push_back({{"label", "ceiling (oracle, " + how + ")"},
                             {"value", number(referenceScore("oracle", experiment, stage, options))}});
        }
        s["lines"] = std::move(lines);
        json summary = json::array();
        if (static_cast<std::size_t>(k) < folder.metrics.size())
            for (const storage::SummaryMetric& m : folder.metrics[static_cast<std::size_t>(k)])
                if (!endsWith(m.name, ".trials") && m.name != "generations")
                    summary.push_back(summaryRow(m.name, m.perRun));
        s["summary"] = std::move(summary);
        stages.push_back(std::move(s));
    }
    f["stages"] = std::move(stages);

    json runs = json::array();
    const int stageCount = static_cast<int>(experiment.stages.size());
    for (std::size_t r = 0; r < manifest.runSeeds.size(); ++r) {
        json run;
        run["run"] = r;
        run["seed"] = std::to_string(manifest.runSeeds[r]);
        json stageBest = json::array();
        for (int k = 0; k < stageCount; ++k) {
            const storage::SummaryMetric* m = findMetric(folder, k, "best_fitness");
            stageBest.push_back(m && r < m->perRun.size() ? number(m->perRun[r]) : json(nullptr));
        }
        run["stageBest"] = std::move(stageBest);
        json retests = json::array();
        const int last = stageCount - 1;
        for (const evolution::Retest& retest : experiment.stages[static_cast<std::size_t>(last)].retests) {
            const storage::SummaryMetric* mean = findMetric(folder, last, "retest." + retest.name + ".mean");
            if (!mean || r >= mean->perRun.size()) continue;
            retests.push_back({{"name", retest.name}, {"mean", number(mean->perRun[r])}, {"trials", retest.trials}});
        }
        run["retests"] = std::move(retests);
        json ids = json::array();
        char runDir[32];
        std::snprintf(runDir, sizeof runDir, "run-%03zu", r);
        const std::string file = finalBestFile((fs::path(folder.dir) / runDir).string(), stageCount);
        // Said on the page and by the caller, never dropped in silence.
        if (file.empty() && options.trialsPerRun > 0) {
            const std::string why =
                std::string(runDir) + ": best.json missing (and no stage-N-best.json), so the page has no replay of it";
            run["leftOut"] = why;
            leftOut.push_back(why);
        }
        if (!file.empty() && options.trialsPerRun > 0) {
            const std::string prefix = loaded.label + ", run " + std::to_string(r) + ", final best, ";
            addReplays(file, index, static_cast<int>(r), prefix, options.trialsPerRun, replays, &ids);
        }
        run["replays"] = std::move(ids);
        runs.push_back(std::move(run));
    }
    f["runs"] = std::move(runs);
    if (!leftOut.empty()) f["leftOut"] = std::move(leftOut);
    return f;
}

std::string htmlEscape(const std::string& text)
{
    std::string out;
    for (char c : text) {
        switch (c) {
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '&': out += "&amp;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
        }
    }
    return out;
}

}  // namespace

std::vector<std::size_t> keptGenerations(std::size_t count, const std::vector<std::size_t>& wanted)
{
    std::vector<std::size_t> kept;
    if (count <= kMaxCurvePoints) {
        for (std::size_t g = 0; g < count; ++g) kept.push_back(g);
        return kept;
    }
    // A uniform subset that includes the first and the last generation, and room for the wanted ones.
    const std::size_t uniform = kMaxCurvePoints - std::min(wanted.size(), kMaxCurvePoints - 2);
    for (std::size_t i = 0; i < uniform; ++i) kept.push_back(i * (count - 1) / (uniform - 1));
    for (std::size_t g : wanted)
        if (g < count) kept.push_back(g);
    std::sort(kept.begin(), kept.end());
    kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
    return kept;
}

void ReportOptions::validate() const
{
    if (trialsPerRun < 0 || trialsPerRun > 100)
        throw common::Error("trialsPerRun: expected 0 to 100, got " + std::to_string(trialsPerRun));
    if (referenceTrials < 0 || referenceTrials > 100000)
        throw common::Error("referenceTrials: expected 0 to 100000, got " + std::to_string(referenceTrials));
    if (threads < 1) throw common::Error("threads: expected at least 1, got " + std::to_string(threads));
}

json reportData(const std::vector<std::string>& dirs, const ReportOptions& options)
{
    options.validate();
    if (dirs.empty()) throw common::Error("no output folder given");
    if (!options.labels.empty() && options.labels.size() != dirs.size())
        throw common::Error("--label given " + std::to_string(options.labels.size()) + " times for " +
                            std::to_string(dirs.size()) + " folders: expected one per folder, in their order");
    std::vector<LoadedFolder> folders;
    for (const std::string& dir : dirs) {
        LoadedFolder loaded{study::loadStudyFolder(dir), {}, {}};
        for (const evolution::StageConfig& stage : loaded.study.experiment.stages)
            loaded.chance.push_back(options.referenceTrials > 0
                                        ? referenceScore("stationary", loaded.study.experiment, stage, options)
                                        : std::nan(""));
        folders.push_back(std::move(loaded));
    }
    // Every folder by its condition's label, everywhere on the page: given (a study's, --label), else derived.
    std::vector<std::string> labels = options.labels;
    if (labels.empty()) {
        std::vector<json> experiments;
        for (const LoadedFolder& f : folders) experiments.push_back(f.study.manifest.experiment);
        labels = derivedLabels(experiments, dirs);
    }
    for (std::size_t i = 0; i < folders.size(); ++i) {
        if (labels[i].empty()) throw common::Error("--label for " + dirs[i] + ": expected a non-empty label");
        for (std::size_t j = 0; j < i; ++j)
            if (labels[j] == labels[i])
                throw common::Error("--label \"" + labels[i] + "\" names both " + dirs[j] + " and " + dirs[i] +
                                    ": expected a label per folder, each different");
        folders[i].label = labels[i];
    }
    std::size_t control = 0;
    if (!options.control.empty()) {
        const auto found = std::find(labels.begin(), labels.end(), options.control);
        std::string known;
        for (const std::string& l : labels) known += (known.empty() ? "" : ", ") + ("\"" + l + "\"");
        if (found == labels.end())
            throw common::Error("--control \"" + options.control + "\": no folder has that label (labels: " + known +
                                ")");
        control = static_cast<std::size_t>(found - labels.begin());
    }
    json data;
    data["format"] = "layered-evolution-report";
    data["version"] = 1;
    data["program"] = options.program;
    data["generated"] =
        options.generated.empty() ? storage::utcTimestamp(std::chrono::system_clock::now()) : options.generated;
    std::string title;
    for (const LoadedFolder& f : folders) title += (title.empty() ? "" : " vs ") + f.label;
    if (!options.study.empty())
        data["title"] = "Study: " + options.study + " (" + std::to_string(folders.size()) + " conditions)";
    else
        data["title"] = (folders.size() > 1 ? "Comparison: " : "Report: ") + title;
    if (!options.study.empty()) data["study"] = options.study;
    json replays = json::array();
    json list = json::array();
    for (std::size_t i = 0; i < folders.size(); ++i)
        list.push_back(folderJson(folders[i], static_cast<int>(i), options, replays));
    data["folders"] = std::move(list);
    data["comparison"] = folders.size() > 1 ? detail::comparisonJson(folders, control) : json(nullptr);
    for (const std::string& path : options.controllers)
        addReplays(path, -1, -1, fs::path(path).filename().string() + ", ", std::max(1, options.trialsPerRun), replays,
                   nullptr);
    for (const std::string& name : options.references)
        addReferenceReplays(name, std::max(1, options.trialsPerRun), options.referenceSeed, replays);
    data["replays"] = std::move(replays);
    return data;
}

std::string reportHtml(const json& data)
{
    // '<' never appears raw in the JSON, so the data cannot close its <script> element.
    std::string text = data.dump();
    std::string escaped;
    escaped.reserve(text.size());
    for (char c : text) {
        if (c == '<')
            escaped += "\\u003c";
        else
            escaped += c;
    }
    std::string html;
    html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    // No fetch of any kind: every resource is inline, and anything else is a CSP violation in the console.
    html += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
            "style-src 'unsafe-inline'; img-src data:\">\n";
    html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
    html += "<title>" + htmlEscape(data.value("title", std::string("report"))) + "</title>\n";
    html += "<style>\n" + std::string(detail::viewerCss()) + "</style>\n</head>\n<body>\n";
    html += "<noscript><p>This report draws its charts and replays with JavaScript; the data are in the "
            "&lt;script id=\"le-data\"&gt; element of this file.</p></noscript>\n";
    html += "<script type=\"application/json\" id=\"le-data\">" + escaped + "</script>\n";
    html += "<script>\n" + std::string(detail::compareJs()) + "</script>\n";
    html += "<script>\n" + std::string(detail::viewerJs()) + "</script>\n</body>\n</html>\n";
    return html;
}

std::vector<std::string> leftOutRuns(const json& data)
{
    std::vector<std::string> out;
    if (!data.contains("folders")) return out;
    for (const json& folder : data.at("folders"))
        if (folder.contains("leftOut"))
            for (const json& why : folder.at("leftOut"))
                out.push_back(folder.value("dir", std::string()) + "/" + why.get<std::string>());
    return out;
}

std::size_t writeReport(const std::vector<std::string>& dirs, const std::string& path, const ReportOptions& options,
                        storage::PathOrigin origin, std::vector<std::string>* leftOut)
{
    const json data = reportData(dirs, options);
    if (leftOut != nullptr) *leftOut = leftOutRuns(data);
    const std::string html = reportHtml(data);
    storage::writeFileAtomic(path, html, origin);
    return html.size();
}

}  // namespace report
