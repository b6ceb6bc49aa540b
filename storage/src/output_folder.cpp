// storage/src/output_folder.cpp: manifest, run folders, controller files and the summary of a job.
#include "storage/output_folder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/csv_reporter.h"
#include "storage/experiment_file.h"
#include "storage/json_text.h"
#include "evolution/summary.h"

namespace storage {

using namespace evolution;

namespace fs = std::filesystem;

namespace {

std::string twoDigits(int value)
{
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "%02d", value);
    return buffer;
}

std::tm utcParts(std::chrono::system_clock::time_point time)
{
    const std::time_t t = std::chrono::system_clock::to_time_t(time);
    std::tm parts{};
    gmtime_r(&t, &parts);
    return parts;
}

const StageConfig& stageOf(const ExperimentConfig& experiment, int stage)
{
    return experiment.stages[static_cast<std::size_t>(stage)];
}

// A stage's result in a run, or null if the run has not finished it.
const StageResult* stageResult(const RunState& state, int stage)
{
    for (const StageResult& result : state.finished)
        if (result.stage == stage) return &result;
    return nullptr;
}

double meanOf(const std::vector<TrialResult>& trials, double (*field)(const TrialResult&))
{
    if (trials.empty()) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0.0;
    for (const TrialResult& t : trials) sum += field(t);
    return sum / static_cast<double>(trials.size());
}

// The project's one finite-or-null rule, under the short name this file's writers use.
nlohmann::json number(double value) { return finiteOrNull(value); }

nlohmann::json spreadJson(const Spread& spread)
{
    return {{"n", spread.count},           {"mean", number(spread.mean)}, {"median", number(spread.median)},
            {"min", number(spread.min)},   {"max", number(spread.max)},   {"q1", number(spread.q1)},
            {"q3", number(spread.q3)},     {"iqr", number(spread.iqr)}};
}

} // namespace

std::string utcTimestamp(std::chrono::system_clock::time_point time)
{
    const std::tm p = utcParts(time);
    return std::to_string(p.tm_year + 1900) + "-" + twoDigits(p.tm_mon + 1) + "-" + twoDigits(p.tm_mday) + "T" +
           twoDigits(p.tm_hour) + ":" + twoDigits(p.tm_min) + ":" + twoDigits(p.tm_sec) + "Z";
}

std::string defaultOutputFolder(const std::string& experimentName, std::chrono::system_clock::time_point time)
{
    const std::tm p = utcParts(time);
    return "results/" + experimentName + "-" + std::to_string(p.tm_year + 1900) + twoDigits(p.tm_mon + 1) +
           twoDigits(p.tm_mday) + "-" + twoDigits(p.tm_hour) + twoDigits(p.tm_min) + twoDigits(p.tm_sec);
}

void prepareOutputFolder(const std::string& dir, bool force)
{
    std::error_code ec;
    const fs::path path(dir);
    if (fs::exists(path, ec)) {
        if (!fs::is_directory(path, ec)) throw common::Error("--out " + dir + ": exists and is not a folder");
        if (!fs::is_empty(path, ec)) {
            if (!force)
                throw common::Error("--out " + dir +
                                    ": folder exists and is not empty; use --resume DIR to continue it or --force to overwrite");
            // Only what a job writes is removed, so a mistaken --force never empties an unrelated folder.
            removeStaleTemporaries(dir);
            for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
                const std::string name = entry.path().filename().string();
                const bool ours = name == "manifest.json" || name == "summary.json" || name == "summary.csv" ||
                                  name == "figures" || name.rfind("run-", 0) == 0;
                if (ours) fs::remove_all(entry.path(), ec);
                if (ec) throw common::Error("--out " + dir + ": cannot remove " + entry.path().string() + ": " + ec.message());
            }
        }
    }
    const bool created = fs::create_directories(path, ec);
    if (ec) throw common::Error("--out " + dir + ": cannot create the folder: " + ec.message());
    try {
        const std::string probe = (path / ".evolve-write-test").string();
        writeFileAtomic(probe, "");
        fs::remove(probe, ec);
    } catch (const common::Error& e) {
        if (created) fs::remove(path, ec);
        throw common::Error("--out " + dir + ": folder is not writable (" + e.what() + ")");
    }
}

int removeStaleTemporaries(const std::string& dir)
{
    const auto isTemporary = [](const std::string& name) {
        const std::size_t tmp = name.rfind(".tmp.");
        if (tmp == std::string::npos || tmp == 0 || tmp + 5 == name.size()) return false;
        return name.find_first_not_of("0123456789", tmp + 5) == std::string::npos;
    };
    std::vector<fs::path> folders{fs::path(dir)};
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if ((name.rfind("run-", 0) == 0 || name == "figures") && entry.is_directory(ec)) folders.push_back(entry.path());
    }
    if (ec) throw common::Error("cannot list " + dir + ": " + ec.message());
    int removed = 0;
    for (const fs::path& folder : folders) {
        for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
            if (!isTemporary(entry.path().filename().string()) || !entry.is_regular_file(ec)) continue;
            if (!fs::remove(entry.path(), ec) || ec)
                throw common::Error("cannot remove the stale temporary " + entry.path().string() + ": " + ec.message());
            ++removed;
        }
        if (ec) throw common::Error("cannot list " + folder.string() + ": " + ec.message());
    }
    return removed;
}

std::string runFolderPath(const std::string& dir, int run)
{
    char name[32];
    std::snprintf(name, sizeof name, "run-%03d", run);
    return (fs::path(dir) / name).string();
}

std::string checkpointPath(const std::string& runDir) { return (fs::path(runDir) / "checkpoint.json").string(); }
std::string generationsCsvPath(const std::string& runDir) { return (fs::path(runDir) / "generations.csv").string(); }
std::string stageBestPath(const std::string& runDir, int stage)
{
    return (fs::path(runDir) / ("stage-" + std::to_string(stage) + "-best.json")).string();
}

ControllerFile stageControllerFile(const ExperimentConfig& experiment, const StageResult& result)
{
    const StageConfig& stage = stageOf(experiment, result.stage);
    ControllerFile file;
    file.layout = stageLayout(experiment, result.stage);
    file.layoutName = stage.controller;
    file.genome = result.best;
    file.frozen = stage.frozen;
    file.plasticity = experiment.plasticity;
    file.experiment = toJson(experiment);
    file.stage = result.stage;
    file.task = stage.task;
    file.fitness = result.bestFitness;
    file.trialSeeds = result.bestTrialSeeds;
    file.trials = result.bestTrials;
    return file;
}

RunFolderReporter::RunFolderReporter(const ExperimentConfig& experiment, std::string runDir)
    : m_experiment(experiment), m_runDir(std::move(runDir))
{
}

void RunFolderReporter::onStageEnd(const RunState& state, const StageResult& result)
{
    const ControllerFile file = stageControllerFile(m_experiment, result);
    saveController(stageBestPath(m_runDir, result.stage), file);
    if (result.stage + 1 != static_cast<int>(m_experiment.stages.size())) return;
    saveController((fs::path(m_runDir) / "best.json").string(), file);
    for (std::size_t k = 0; k < file.layout.layers.size(); ++k) {
        LayerFile layer;
        layer.spec = file.layout.layers[k];
        layer.genome = file.genome.layers[k];
        layer.provenance = {{"experiment", m_experiment.name}, {"run", state.run},     {"runSeed", state.seed},
                            {"stage", result.stage},           {"stageName", stageOf(m_experiment, result.stage).name},
                            {"fitness", number(result.bestFitness)}};
        saveLayer((fs::path(m_runDir) / ("layer-" + layer.spec.name + ".json")).string(), layer);
    }
}

Spread spreadOf(const std::vector<double>& values)
{
    std::vector<double> finite;
    for (double v : values)
        if (std::isfinite(v)) finite.push_back(v);
    const Summary summary = summarize(std::move(finite));
    Spread spread;
    spread.count = summary.n;
    spread.mean = summary.mean;
    spread.median = summary.median;
    spread.min = summary.min;
    spread.max = summary.max;
    spread.q1 = summary.q1;
    spread.q3 = summary.q3;
    spread.iqr = summary.q3 - summary.q1;
    return spread;
}

std::vector<std::vector<SummaryMetric>> summaryMetrics(const ExperimentConfig& experiment,
                                                       const std::vector<RunState>& states)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::vector<SummaryMetric>> stages;
    for (int s = 0; s < static_cast<int>(experiment.stages.size()); ++s) {
        const StageConfig& stage = stageOf(experiment, s);
        std::vector<SummaryMetric> metrics;
        const auto add = [&](const std::string& name, auto&& value) {
            SummaryMetric metric{name, {}};
            for (const RunState& state : states) {
                const StageResult* result = stageResult(state, s);
                metric.perRun.push_back(result ? value(*result) : nan);
            }
            metrics.push_back(std::move(metric));
        };
        add("best_fitness", [](const StageResult& r) { return r.bestFitness; });
        add("final_mean", [](const StageResult& r) { return r.finalMean; });
        add("generations", [](const StageResult& r) { return static_cast<double>(r.generations); });
        add("best_mean_distance",
            [](const StageResult& r) { return meanOf(r.bestTrials, [](const TrialResult& t) { return t.meanDistance; }); });
        add("best_right_touches", [](const StageResult& r) {
            return meanOf(r.bestTrials, [](const TrialResult& t) { return static_cast<double>(t.rightTouches); });
        });
        add("best_wrong_touches", [](const StageResult& r) {
            return meanOf(r.bestTrials, [](const TrialResult& t) { return static_cast<double>(t.wrongTouches); });
        });
        add("best_collisions", [](const StageResult& r) {
            return meanOf(r.bestTrials, [](const TrialResult& t) { return static_cast<double>(t.collisions); });
        });
        for (std::size_t k = 0; k < stage.retests.size(); ++k) {
            const std::string prefix = "retest." + stage.retests[k].name + ".";
            const auto retest = [k](const StageResult& r) -> const RetestResult* {
                return k < r.retests.size() ? &r.retests[k] : nullptr;
            };
            add(prefix + "mean", [&](const StageResult& r) { return retest(r) ? retest(r)->mean : nan; });
            add(prefix + "worst_of_5_mean", [&](const StageResult& r) { return retest(r) ? retest(r)->worstOf5Mean : nan; });
            add(prefix + "mean_distance", [&](const StageResult& r) { return retest(r) ? retest(r)->meanDistance : nan; });
            add(prefix + "mean_right_touches",
                [&](const StageResult& r) { return retest(r) ? retest(r)->meanRightTouches : nan; });
            add(prefix + "mean_wrong_touches",
                [&](const StageResult& r) { return retest(r) ? retest(r)->meanWrongTouches : nan; });
            add(prefix + "trials", [&](const StageResult& r) { return retest(r) ? static_cast<double>(retest(r)->trials) : nan; });
        }
        stages.push_back(std::move(metrics));
    }
    return stages;
}

nlohmann::json summaryJson(const ExperimentConfig& experiment, const std::vector<RunState>& states)
{
    const std::vector<std::vector<SummaryMetric>> metrics = summaryMetrics(experiment, states);
    nlohmann::json json;
    json["experiment"] = experiment.name;
    json["id"] = experiment.id;
    json["runs"] = static_cast<int>(states.size());
    json["stages"] = nlohmann::json::array();
    for (std::size_t s = 0; s < metrics.size(); ++s) {
        nlohmann::json stage;
        stage["stage"] = static_cast<int>(s);
        stage["name"] = experiment.stages[s].name;
        stage["metrics"] = nlohmann::json::object();
        for (const SummaryMetric& metric : metrics[s]) {
            nlohmann::json entry = spreadJson(spreadOf(metric.perRun));
            entry["runs"] = nlohmann::json::array();
            for (double v : metric.perRun) entry["runs"].push_back(number(v));
            stage["metrics"][metric.name] = entry;
        }
        json["stages"].push_back(stage);
    }
    json["perRun"] = nlohmann::json::array();
    for (const RunState& state : states) {
        nlohmann::json run{{"run", state.run}, {"seed", state.seed}, {"finished", state.done(experiment)}};
        run["stages"] = nlohmann::json::array();
        for (const StageResult& result : state.finished) {
            nlohmann::json stage{{"stage", result.stage},
                                 {"bestFitness", number(result.bestFitness)},
                                 {"finalMean", number(result.finalMean)},
                                 {"generations", result.generations}};
            stage["bestTrials"] = nlohmann::json::array();
            for (const TrialResult& t : result.bestTrials)
                stage["bestTrials"].push_back({{"fitness", number(t.fitness)},
                                               {"meanDistance", number(t.meanDistance)},
                                               {"rightTouches", t.rightTouches},
                                               {"wrongTouches", t.wrongTouches},
                                               {"collisions", t.collisions},
                                               {"target", t.target == sim::LightId::A ? "A" : "B"}});
            stage["retests"] = nlohmann::json::array();
            for (const RetestResult& r : result.retests)
                stage["retests"].push_back({{"name", r.name},
                                            {"mean", number(r.mean)},
                                            {"worstOf5Mean", number(r.worstOf5Mean)},
                                            {"meanDistance", number(r.meanDistance)},
                                            {"meanRightTouches", number(r.meanRightTouches)},
                                            {"meanWrongTouches", number(r.meanWrongTouches)},
                                            {"trials", r.trials}});
            run["stages"].push_back(stage);
        }
        json["perRun"].push_back(run);
    }
    return json;
}

std::string summaryCsv(const ExperimentConfig& experiment, const std::vector<RunState>& states)
{
    const std::vector<std::vector<SummaryMetric>> metrics = summaryMetrics(experiment, states);
    std::string text = "stage,stage_name,metric,n,mean,median,min,max,q1,q3,iqr";
    for (const RunState& state : states) {
        char column[32];
        std::snprintf(column, sizeof column, ",run_%03d", state.run);
        text += column;
    }
    text += "\n";
    for (std::size_t s = 0; s < metrics.size(); ++s) {
        for (const SummaryMetric& metric : metrics[s]) {
            const Spread spread = spreadOf(metric.perRun);
            text += std::to_string(s) + "," + experiment.stages[s].name + "," + metric.name + "," +
                    std::to_string(spread.count);
            for (double v : {spread.mean, spread.median, spread.min, spread.max, spread.q1, spread.q3, spread.iqr})
                (text += ',') += formatNumber(v);
            for (double v : metric.perRun) (text += ',') += formatNumber(v);
            text += "\n";
        }
    }
    return text;
}

void writeSummary(const std::string& dir, const ExperimentConfig& experiment, const std::vector<RunState>& states)
{
    writeFileAtomic((fs::path(dir) / "summary.json").string(), summaryJson(experiment, states).dump(2) + "\n");
    writeFileAtomic((fs::path(dir) / "summary.csv").string(), summaryCsv(experiment, states));
}

std::string summaryText(const ExperimentConfig& experiment, const std::vector<RunState>& states)
{
    const std::vector<std::vector<SummaryMetric>> metrics = summaryMetrics(experiment, states);
    std::ostringstream text;
    text << experiment.name << " (" << experiment.id << ", paper section " << experiment.paperSection << "), "
         << states.size() << " run" << (states.size() == 1 ? "" : "s") << ":\n";
    for (std::size_t s = 0; s < metrics.size(); ++s) {
        text << "  stage " << s << " '" << experiment.stages[s].name << "':";
        for (const SummaryMetric& metric : metrics[s]) {
            if (metric.name != "best_fitness" && metric.name != "final_mean" && metric.name.rfind("retest.", 0) != 0) continue;
            if (metric.name.rfind("retest.", 0) == 0 && !metric.name.ends_with(".mean")) continue;
            const Spread sp = spreadOf(metric.perRun);
            const auto four = [](double v) {
                char buffer[64];
                std::snprintf(buffer, sizeof buffer, "%.4f", v);
                return std::isfinite(v) ? std::string(buffer) : formatNumber(v);
            };
            text << "\n    " << metric.name << ": mean " << four(sp.mean) << ", median " << four(sp.median) << ", min "
                 << four(sp.min) << ", max " << four(sp.max) << ", IQR " << four(sp.iqr) << " (n = " << sp.count << ")";
        }
        text << "\n";
    }
    return text.str();
}

} // namespace storage
