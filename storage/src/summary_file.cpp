// storage/src/summary_file.cpp: summary.json and summary.csv of a job.
#include "storage/summary_file.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <utility>

#include "common/number_text.h"
#include "evolution/summary.h"
#include "json_reader.h"
#include "storage/atomic_file.h"
#include "storage/csv.h"
#include "storage/json_text.h"
#include "storage/user_file.h"

namespace storage {

using namespace evolution;

namespace fs = std::filesystem;

namespace {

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

// The key order is nlohmann's (sorted), so the order of this list does not reach the file.
nlohmann::json summaryEntry(const Summary& summary)
{
    return {{"n", summary.n},
            {"mean", number(summary.mean)},
            {"median", number(summary.median)},
            {"min", number(summary.min)},
            {"max", number(summary.max)},
            {"q1", number(summary.q1)},
            {"q3", number(summary.q3)},
            {"iqr", number(iqr(summary))}};
}

}  // namespace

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
        add("best_mean_distance", [](const StageResult& r) {
            return meanOf(r.bestTrials, [](const TrialResult& t) { return t.meanDistance; });
        });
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
            add(prefix + "worst_of_5_mean",
                [&](const StageResult& r) { return retest(r) ? retest(r)->worstOf5Mean : nan; });
            add(prefix + "mean_distance",
                [&](const StageResult& r) { return retest(r) ? retest(r)->meanDistance : nan; });
            add(prefix + "mean_right_touches",
                [&](const StageResult& r) { return retest(r) ? retest(r)->meanRightTouches : nan; });
            add(prefix + "mean_wrong_touches",
                [&](const StageResult& r) { return retest(r) ? retest(r)->meanWrongTouches : nan; });
            add(prefix + "trials",
                [&](const StageResult& r) { return retest(r) ? static_cast<double>(retest(r)->trials) : nan; });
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
            nlohmann::json entry = summaryEntry(summarizeFinite(metric.perRun));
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
            const Summary spread = summarizeFinite(metric.perRun);
            text += std::to_string(s) + "," + csvField(experiment.stages[s].name) + "," + csvField(metric.name) + "," +
                std::to_string(spread.n);
            for (double v : {spread.mean, spread.median, spread.min, spread.max, spread.q1, spread.q3, iqr(spread)})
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

namespace {

using detail::Object;
using detail::Reader;

double nullable(const Object& o, const char* key)
{
    return detail::asNullableDouble(o.reader(), o.require(key), o.path(key));
}

/// A metric's entry: its spread (checked, not kept: it is recomputed from the runs) and its per-run values.
SummaryMetric readMetric(const Reader& r, const std::string& name, const nlohmann::json& j, const std::string& path,
                         int runs)
{
    const Object o(r, j, path, {"n", "mean", "median", "min", "max", "q1", "q3", "iqr", "runs"});
    detail::asInt(r, o.require("n"), o.path("n"), 0, runs);
    for (const char* key : {"mean", "median", "min", "max", "q1", "q3", "iqr"}) nullable(o, key);
    const nlohmann::json& values = detail::asList(r, o.require("runs"), o.path("runs"), detail::kMaxRuns);
    if (values.size() != static_cast<std::size_t>(runs))
        r.fail(o.path("runs"),
               "expected " + std::to_string(runs) + " entries (the job's runs), got " + std::to_string(values.size()));
    SummaryMetric metric{name, {}};
    for (std::size_t i = 0; i < values.size(); ++i)
        metric.perRun.push_back(detail::asNullableDouble(r, values[i], detail::item(o.path("runs"), i)));
    return metric;
}

RetestResult readRetest(const Reader& r, const nlohmann::json& j, const std::string& path)
{
    const Object o(r, j, path,
                   {"name", "mean", "worstOf5Mean", "meanDistance", "meanRightTouches", "meanWrongTouches", "trials"});
    RetestResult retest;
    retest.name = detail::asString(r, o.require("name"), o.path("name"));
    retest.mean = nullable(o, "mean");
    retest.worstOf5Mean = nullable(o, "worstOf5Mean");
    retest.meanDistance = nullable(o, "meanDistance");
    retest.meanRightTouches = nullable(o, "meanRightTouches");
    retest.meanWrongTouches = nullable(o, "meanWrongTouches");
    retest.trials = detail::asInt(r, o.require("trials"), o.path("trials"), 0);
    return retest;
}

StageResult readRunStage(const Reader& r, const nlohmann::json& j, const std::string& path, int stages)
{
    const Object o(r, j, path, {"stage", "bestFitness", "finalMean", "generations", "bestTrials", "retests"});
    StageResult result;
    result.stage = detail::asInt(r, o.require("stage"), o.path("stage"), 0, stages - 1);
    result.bestFitness = nullable(o, "bestFitness");
    result.finalMean = nullable(o, "finalMean");
    result.generations = detail::asInt(r, o.require("generations"), o.path("generations"), 0);
    result.bestTrials = detail::readTrials(r, o.require("bestTrials"), o.path("bestTrials"));
    const nlohmann::json& retests = detail::asList(r, o.require("retests"), o.path("retests"), detail::kMaxListEntries);
    for (std::size_t i = 0; i < retests.size(); ++i)
        result.retests.push_back(readRetest(r, retests[i], detail::item(o.path("retests"), i)));
    return result;
}

}  // namespace

SummaryFile summaryFromJson(const nlohmann::json& document, const std::string& source)
{
    const Reader r(source, detail::Writer::Tool);
    const Object o(r, document, "", {"experiment", "id", "runs", "stages", "perRun"});
    SummaryFile file;
    file.experiment = detail::asString(r, o.require("experiment"), o.path("experiment"));
    file.id = detail::asString(r, o.require("id"), o.path("id"));
    file.runs = detail::asInt(r, o.require("runs"), o.path("runs"), 0, static_cast<int>(detail::kMaxRuns));
    const nlohmann::json& stages = detail::asList(r, o.require("stages"), o.path("stages"), detail::kMaxStages);
    for (std::size_t s = 0; s < stages.size(); ++s) {
        const std::string path = detail::item("stages", s);
        const Object so(r, stages[s], path, {"stage", "name", "metrics"});
        detail::asInt(r, so.require("stage"), so.path("stage"), static_cast<int>(s), static_cast<int>(s));
        file.stageNames.push_back(detail::asString(r, so.require("name"), so.path("name")));
        const nlohmann::json& metrics = so.require("metrics");
        if (!metrics.is_object()) r.fail(so.path("metrics"), "expected an object, got " + detail::describe(metrics));
        std::vector<SummaryMetric> stage;
        for (auto it = metrics.begin(); it != metrics.end(); ++it)
            stage.push_back(readMetric(r, it.key(), *it, detail::child(so.path("metrics"), it.key()), file.runs));
        file.metrics.push_back(std::move(stage));
    }
    const nlohmann::json& perRun = detail::asList(r, o.require("perRun"), o.path("perRun"), detail::kMaxRuns);
    if (perRun.size() != static_cast<std::size_t>(file.runs))
        r.fail("perRun",
               "expected " + std::to_string(file.runs) + " entries (the job's runs), got " +
                   std::to_string(perRun.size()));
    for (std::size_t i = 0; i < perRun.size(); ++i) {
        const std::string path = detail::item("perRun", i);
        const Object ro(r, perRun[i], path, {"run", "seed", "finished", "stages"});
        SummaryRun run;
        run.run = detail::asInt(r, ro.require("run"), ro.path("run"), 0);
        run.seed = detail::asUint64(r, ro.require("seed"), ro.path("seed"));
        run.finished = detail::asBool(r, ro.require("finished"), ro.path("finished"));
        const nlohmann::json& runStages =
            detail::asList(r, ro.require("stages"), ro.path("stages"), detail::kMaxStages);
        for (std::size_t k = 0; k < runStages.size(); ++k)
            run.stages.push_back(
                readRunStage(r, runStages[k], detail::item(ro.path("stages"), k), static_cast<int>(stages.size())));
        file.perRun.push_back(std::move(run));
    }
    return file;
}

SummaryFile loadSummary(const std::string& dir)
{
    const std::string path = (fs::path(dir) / "summary.json").string();
    return summaryFromJson(parseJsonText(readUserFile(path, FileKind::Summary), path), path);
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
            if (metric.name != "best_fitness" && metric.name != "final_mean" && metric.name.rfind("retest.", 0) != 0)
                continue;
            if (metric.name.rfind("retest.", 0) == 0 && !metric.name.ends_with(".mean")) continue;
            const Summary sp = summarizeFinite(metric.perRun);
            const auto four = [](double v) { return common::fixedOrWord(v, 4); };
            text << "\n    " << metric.name << ": mean " << four(sp.mean) << ", median " << four(sp.median) << ", min "
                 << four(sp.min) << ", max " << four(sp.max) << ", IQR " << four(iqr(sp)) << " (n = " << sp.n << ")";
        }
        text << "\n";
    }
    return text.str();
}

}  // namespace storage
