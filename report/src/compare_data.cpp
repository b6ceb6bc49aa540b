// report/compare_data.cpp: the comparison block of a page of several folders: stages matched by name and task,
// every run's values per condition, rank tests against the control with Holm's correction, and what differs.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "evolution/task.h"
#include "page_parts.h"
#include "report/comparison.h"
#include "study/rank_tests.h"

namespace report::detail {

namespace {

using nlohmann::json;

bool endsWith(const std::string& text, const std::string& suffix)
{
    return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The metrics compared: the best fitness, the final population mean and every re-test's mean.
bool compared(const std::string& name)
{
    return name == "best_fitness" || name == "final_mean" || (name.rfind("retest.", 0) == 0 && endsWith(name, ".mean"));
}

std::vector<double> finite(const std::vector<double>& values)
{
    std::vector<double> out;
    for (double v : values)
        if (std::isfinite(v)) out.push_back(v);
    return out;
}

}  // namespace

json comparisonJson(const std::vector<LoadedFolder>& folders, std::size_t control)
{
    std::vector<std::vector<StageKey>> keys;
    for (const LoadedFolder& f : folders) {
        keys.emplace_back();
        for (const evolution::StageConfig& stage : f.study.experiment.stages)
            keys.back().push_back({stage.name, evolution::toString(stage.task.kind)});
    }
    const std::vector<MatchedStage> matched = matchStages(keys);

    json stages = json::array();
    json rows = json::array();
    std::vector<double> pValues;         // every Mann-Whitney p of the block, in row order: Holm's family
    std::vector<json::json_pointer> at;  // where each one's corrected value goes
    for (std::size_t m = 0; m < matched.size(); ++m) {
        const MatchedStage& stage = matched[m];
        json s = {{"name", stage.name}, {"task", stage.task}, {"present", stage.present()}};
        json of = json::array();
        json missing = json::array();
        for (std::size_t f = 0; f < folders.size(); ++f) {
            of.push_back(stage.stageOf[f] >= 0 ? json(stage.stageOf[f]) : json(nullptr));
            if (stage.stageOf[f] < 0) missing.push_back(f);
        }
        s["stageOf"] = std::move(of);
        s["missing"] = std::move(missing);
        stages.push_back(std::move(s));

        // The metrics, in the order the first folder with the stage lists them, then any others have.
        std::vector<std::string> names;
        for (std::size_t f = 0; f < folders.size(); ++f) {
            const int k = stage.stageOf[f];
            if (k < 0 || static_cast<std::size_t>(k) >= folders[f].study.metrics.size()) continue;
            for (const storage::SummaryMetric& metric : folders[f].study.metrics[static_cast<std::size_t>(k)])
                if (compared(metric.name) && std::find(names.begin(), names.end(), metric.name) == names.end())
                    names.push_back(metric.name);
        }
        const int controlStage = stage.stageOf[control];
        for (const std::string& name : names) {
            const storage::SummaryMetric* base =
                controlStage >= 0 ? findMetric(folders[control].study, controlStage, name) : nullptr;
            const std::vector<double> baseValues = base ? finite(base->perRun) : std::vector<double>{};
            json row = {{"stage", m}, {"stageName", stage.name}, {"task", stage.task}, {"metric", name}};
            json cells = json::array();
            for (std::size_t f = 0; f < folders.size(); ++f) {
                const int k = stage.stageOf[f];
                const storage::SummaryMetric* metric = k >= 0 ? findMetric(folders[f].study, k, name) : nullptr;
                if (!metric) continue;
                const std::vector<double> values = finite(metric->perRun);
                json cell = summaryRow(name, values);
                cell["folder"] = f;
                cell["values"] = values;
                cell["nonFinite"] = metric->perRun.size() - values.size();
                if (f != control && !values.empty() && !baseValues.empty()) {
                    const study::TestResult test = study::mannWhitneyU(values, baseValues);
                    cell["u"] = test.statistic;
                    cell["p"] = number(test.pValue);
                    cell["exact"] = test.exact;
                    pValues.push_back(test.pValue);
                    at.push_back(json::json_pointer("/" + std::to_string(rows.size()) + "/folders/" +
                                                    std::to_string(cells.size()) + "/pHolm"));
                }
                const double chance = static_cast<std::size_t>(k) < folders[f].chance.size()
                    ? folders[f].chance[static_cast<std::size_t>(k)]
                    : std::nan("");
                if (std::isfinite(chance) && !values.empty())
                    cell["wilcoxonP"] = number(study::wilcoxonSignedRank(values, chance).pValue);
                cells.push_back(std::move(cell));
            }
            row["folders"] = std::move(cells);
            rows.push_back(std::move(row));
        }
    }
    const std::vector<double> holm = holmAdjust(pValues);
    for (std::size_t i = 0; i < at.size(); ++i) rows[at[i]] = number(holm[i]);

    json differs = json::array();
    for (std::size_t f = 0; f < folders.size(); ++f) {
        json list = json::array();
        if (f != control)
            for (const Difference& d :
                 differsIn(folders[control].study.manifest.experiment, folders[f].study.manifest.experiment))
                list.push_back({{"key", d.key}, {"from", d.from}, {"to", d.to}});
        differs.push_back(std::move(list));
    }
    std::size_t tests = 0;
    for (double p : pValues) tests += !std::isnan(p);
    const std::string& controlLabel = folders[control].label;
    return {{"control", control},
            {"stages", stages},
            {"rows", rows},
            {"differs", differs},
            {"tests", tests},
            {"note",
             "Stages are matched by name and task, never by position; a stage only some conditions have is "
             "compared among those, and one only a single condition has is shown alone. Mann-Whitney U (two-sided) "
             "compares each condition's runs with the control's (" +
                 controlLabel +
                 "); U counts the pairs in which this condition's run is higher. The p-values are "
                 "corrected for multiple tests with Holm's step-down method over all " +
                 std::to_string(tests) +
                 " tests of this table (column \"p (Holm)\"; bold: below 0.05); the raw p is shown beside it. The "
                 "Wilcoxon signed-rank test (two-sided, not corrected) compares a condition's runs with its stage's "
                 "chance level (the stationary robot), when the page has one."}};
}

}  // namespace report::detail
