// study/src/reproduction_tables.cpp: the Markdown and JSON tables of `analyze report` (study/reproduction_steps.h),
// made from what the computing steps measured; nothing here runs a trial or reads a file.
#include "study/reproduction_steps.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/number_text.h"
#include "storage/json_text.h"

namespace study {

using namespace evolution;
using nlohmann::json;

namespace {

// The project's one finite-or-null rule, under the short name this file's writers use.
json number(double v) { return storage::finiteOrNull(v); }

}  // namespace

std::string figureText(double value, int digits)
{
    return std::isfinite(value) ? common::fixedNumber(value, digits) : "–";
}

std::string pValueText(double p)
{
    if (!std::isfinite(p)) return "–";
    return p < 0.001 ? common::scientificNumber(p, 1) : common::fixedNumber(p, 3);
}

std::string medianIqr(const Summary& s, int digits)
{
    return figureText(s.median, digits) + " [" + figureText(s.q1, digits) + ", " + figureText(s.q3, digits) + "]";
}

json summaryJson(const Summary& s)
{
    return {{"n", s.n},           {"mean", number(s.mean)}, {"median", number(s.median)}, {"q1", number(s.q1)},
            {"q3", number(s.q3)}, {"min", number(s.min)},   {"max", number(s.max)}};
}

json scoreJson(const TrialScore& s)
{
    return {{"trials", s.trials},
            {"mean", number(s.mean)},
            {"worstOf5Mean", number(s.worstOf5Mean)},
            {"meanDistance", number(s.meanDistance)},
            {"meanRightTouches", number(s.meanRightTouches)},
            {"meanWrongTouches", number(s.meanWrongTouches)}};
}

json comparisonJson(const Comparison& c)
{
    json j{{"id", c.id},
           {"claim", c.claim},
           {"measure", c.measure},
           {"test", c.test},
           {"expectation", toString(c.expectation)},
           {"a", summaryJson(c.a)},
           {"statistic", number(c.result.statistic)},
           {"p", number(c.result.pValue)},
           {"exact", c.result.exact},
           {"agrees", c.agrees}};
    if (c.b.n > 0)
        j["b"] = summaryJson(c.b);
    else
        j["mu"] = number(c.mu);
    return j;
}

std::string comparisonRow(const Comparison& c)
{
    std::ostringstream row;
    row << "| " << c.id << " | " << c.claim << " | " << c.measure << " | " << medianIqr(c.a) << " | "
        << (c.b.n > 0 ? medianIqr(c.b) : figureText(c.mu)) << " | " << c.test
        << (c.result.exact ? " (exact)" : " (normal)") << " | " << pValueText(c.result.pValue) << " | "
        << (c.agrees ? "yes" : "**no**") << " |\n";
    return row.str();
}

const char* const kComparisonHeader =
    "| comparison | paper | measure (a; b) | a: median [IQR] | b (or value) | test | p | agrees with the paper |\n"
    "|---|---|---|---|---|---|---|---|\n";

std::string experimentTable(const ReproductionStudy& study, const ReferenceScores& refs, json& out)
{
    std::ostringstream md;
    md << "| ID | paper reports | final best (5 trials) median [IQR] | final population mean median [IQR] | "
          "re-test mean (500 trials) median [min, max] | re-test worst-of-5 median | chance (random genomes) | "
          "ceiling (reference) | successes |\n|---|---|---|---|---|---|---|---|---|\n";
    out = json::array();
    for (const ExperimentClaim& row : study.plan.experimentClaims) {
        const StudyFolder& f = study.folder(row.preset);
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
           << figureText(retest.median) << " [" << figureText(retest.min) << ", " << figureText(retest.max) << "] | "
           << figureText(worst.median) << " | " << figureText(chance.mean) << " (w5 " << figureText(chance.worstOf5Mean)
           << ") | " << figureText(ceiling.mean) << " (w5 " << figureText(ceiling.worstOf5Mean) << ", " << ceilingRef
           << ") | " << successes << "/" << retests.size() << " |\n";
        out.push_back({{"id", row.id},
                       {"preset", row.preset},
                       {"stage", row.stage},
                       {"task", row.task},
                       {"paper", row.paper},
                       {"finalBest", summaryJson(best)},
                       {"finalMean", summaryJson(mean)},
                       {"retestMean", summaryJson(retest)},
                       {"retestWorstOf5Mean", summaryJson(worst)},
                       {"retestMeanPerRun", retests},
                       {"chance", scoreJson(chance)},
                       {"ceilingReference", ceilingRef},
                       {"ceiling", scoreJson(ceiling)},
                       {"successes", successes},
                       {"runs", static_cast<int>(retests.size())}});
    }
    return md.str();
}

std::string referenceTable(const ReferenceScores& refs, json& out)
{
    std::ostringstream md;
    md << "| task | ";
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
            md << figureText(found->second.mean) << " / " << figureText(found->second.worstOf5Mean) << " | ";
            out[task][name] = scoreJson(found->second);
        }
        md << "\n";
    }
    return md.str();
}

std::string chanceTable(const ReproductionStudy& study, const ReferenceScores& refs, json& out)
{
    std::ostringstream md;
    md << "| experiment stage | task | random genomes: mean / worst-of-5 mean | right / wrong touches per trial |\n"
          "|---|---|---|---|\n";
    out = json::object();
    for (const ExperimentClaim& row : study.plan.experimentClaims) {
        const TrialScore& s = refs.chance.at(chanceKey(row.preset, row.stage));
        md << "| " << row.id << " (" << row.preset << " stage " << row.stage << ") | " << row.task << " | "
           << figureText(s.mean) << " / " << figureText(s.worstOf5Mean) << " | " << figureText(s.meanRightTouches, 2)
           << " / " << figureText(s.meanWrongTouches, 2) << " |\n";
        out[chanceKey(row.preset, row.stage)] = scoreJson(s);
    }
    return md.str();
}

std::string diagnosticTable(const StudyFolder& e5, const std::vector<TrialScore>& diagnostic, json& out)
{
    std::ostringstream md;
    md << "| run | L1+L2 PHOTO-obs re-test | evolved L3: LEARN re-test mean (right / wrong) | ideal learner in front "
          "of "
          "the same L1+L2: mean (right / wrong) | worst-of-5 mean: evolved / ideal |\n|---|---|---|---|---|\n";
    out = json::array();
    const std::vector<double>& photo = e5.metric(1, retestMetric("photo-obstacles", "mean"));
    const std::vector<double>& learn = e5.metric(2, retestMetric("learning", "mean"));
    const std::vector<double>& learnW = e5.metric(2, retestMetric("learning", "worst_of_5_mean"));
    const std::vector<double>& right = e5.metric(2, retestMetric("learning", "mean_right_touches"));
    const std::vector<double>& wrong = e5.metric(2, retestMetric("learning", "mean_wrong_touches"));
    for (std::size_t r = 0; r < diagnostic.size(); ++r) {
        const TrialScore& d = diagnostic[r];
        md << "| " << r << " | " << figureText(photo[r]) << " | " << figureText(learn[r], 2) << " ("
           << figureText(right[r], 2) << " / " << figureText(wrong[r], 2) << ") | " << figureText(d.mean, 2) << " ("
           << figureText(d.meanRightTouches, 2) << " / " << figureText(d.meanWrongTouches, 2) << ") | "
           << figureText(learnW[r], 2) << " / " << figureText(d.worstOf5Mean, 2) << " |\n";
        out.push_back({{"run", r}, {"evolvedMean", number(learn[r])}, {"ideal", scoreJson(d)}});
    }
    return md.str();
}

std::string curveTable(const ReproductionStudy& study, json& out)
{
    // The figures' numbers at a few generations: mean over runs of the best and of the population mean.
    std::ostringstream md;
    md << "| experiment | stage | gen 0 best / mean | gen 5 | gen 30 | last gen |\n|---|---|---|---|---|---|\n";
    out = json::object();
    std::vector<std::pair<std::string, int>> stages;
    for (const ExperimentClaim& row : study.plan.experimentClaims) stages.emplace_back(row.preset, row.stage);
    for (const auto& [preset, stage] : stages) {
        const StudyFolder& f = study.folder(preset);
        const std::vector<double> best = f.runMeanCurve(stage, "best");
        const std::vector<double> mean = f.runMeanCurve(stage, "mean");
        const auto at = [&](std::size_t g) {
            g = std::min(g, best.size() - 1);
            return figureText(best[g]) + " / " + figureText(mean[g]);
        };
        md << "| " << preset << " | " << stage << " (" << f.experiment.stages[static_cast<std::size_t>(stage)].name
           << ") | " << at(0) << " | " << at(5) << " | " << at(30) << " | " << at(best.size() - 1) << " |\n";
        out[preset + "/" + std::to_string(stage)] = {{"best", best}, {"mean", mean}};
    }
    return md.str();
}

std::string connectionDriftTable(const StudyFolder& e6b, const std::vector<double>& neutral, json& out)
{
    const int last = e6b.generations(3) - 1;
    const double pm = e6b.experiment.ga.mutationRate;
    const double factor = e6b.experiment.ga.connectionAddFactor;
    std::ostringstream md;
    md << "| generation | measured mean size per layer: median over runs [IQR] | neutral-drift control (random "
          "fitness, "
          "100 replicates) | 5 (1 − (1 − p_m)^g), every generation a mutation |\n|---|---|---|---|\n";
    out = json::array();
    for (int g : {0, 10, 25, 50, last}) {
        if (g > last) continue;
        const Summary measured = summarize(connectionSizes(e6b, 3, g));
        md << "| " << g << " | " << medianIqr(measured, 2) << " | "
           << figureText(neutral[static_cast<std::size_t>(g)], 2) << " | "
           << figureText(neutralExpected(pm, factor, g), 2) << " |\n";
        out.push_back({{"generation", g},
                       {"measured", summaryJson(measured)},
                       {"neutralControl", number(neutral[static_cast<std::size_t>(g)])},
                       {"neutralFormula", neutralExpected(pm, factor, g)}});
    }
    return md.str();
}

std::string sensitivityTable(const std::vector<SensitivityRow>& rows, json& out)
{
    std::ostringstream md;
    md << "| variant (one choice changed) | runs E1 / E5 | E1 re-test | E1 mean pop. = 0 (blocks) | E5.1 re-test | "
          "E5.2 re-test vs L1 alone (p) | E5.3 re-test | E5.3 > E1 (p) | ideal learner on the run's L1+L2 | "
          "ideal-learner ceiling |\n|---|---|---|---|---|---|---|---|---|---|\n";
    out = json::array();
    for (const SensitivityRow& r : rows) {
        md << "| " << r.label << ": " << r.what << " | " << r.runsE1 << " / " << r.runsE5 << " | "
           << figureText(r.e1Retest, 2) << " | " << r.e1BlocksZero << "/" << r.e1Blocks
           << (r.e1AtZero ? " yes" : " **no**") << " | " << figureText(r.e51) << " | " << figureText(r.e52) << " vs "
           << figureText(r.e52Lesion) << " (" << pValueText(r.pE52) << ")" << (r.e52BeatsL1 ? " yes" : " **no**")
           << " | " << figureText(r.e53, 2) << " | " << pValueText(r.pE53vsE1) << (r.e53BeatsE1 ? " yes" : " **no**")
           << " | " << figureText(r.idealEvolved, 2) << " | " << figureText(r.idealCeiling, 2) << " |\n";
        out.push_back({{"variant", r.label},
                       {"what", r.what},
                       {"runsE1", r.runsE1},
                       {"runsE5", r.runsE5},
                       {"e1RetestMedian", number(r.e1Retest)},
                       {"e1BlocksAtZero", r.e1BlocksZero},
                       {"e1Blocks", r.e1Blocks},
                       {"e51RetestMedian", number(r.e51)},
                       {"e52RetestMedian", number(r.e52)},
                       {"e52LesionMedian", number(r.e52Lesion)},
                       {"pE52", number(r.pE52)},
                       {"e53RetestMedian", number(r.e53)},
                       {"pE53vsE1", number(r.pE53vsE1)},
                       {"idealOnEvolvedL1L2Median", number(r.idealEvolved)},
                       {"idealCeiling", number(r.idealCeiling)},
                       {"e53BeatsE1", r.e53BeatsE1},
                       {"e1AtZero", r.e1AtZero},
                       {"e52BeatsL1", r.e52BeatsL1}});
    }
    return md.str();
}

std::string wallTimeTable(const ReproductionStudy& study, double scriptSeconds, json& out)
{
    std::ostringstream md;
    md << "| job | runs | wall time (from its manifest) |\n|---|---|---|\n";
    double total = 0.0;
    out = json::object();
    const auto add = [&](const std::string& name, const StudyFolder& f) {
        md << "| " << name << " | " << f.runs.size() << " | " << figureText(f.wallSeconds / 60.0, 1) << " min |\n";
        total += f.wallSeconds;
        out[name] = f.wallSeconds;
    };
    for (const auto& [name, f] : study.main)
        if (name != "layered") add("main/" + name, f);  // layered is read from the merging folder
    for (const auto& [name, f] : study.sensitivity) add("sensitivity/" + name, f);
    md << "| **all evolve jobs** | | **" << figureText(total / 60.0, 1) << " min** |\n";
    out["totalEvolveSeconds"] = total;
    out["scriptSecondsBeforeReport"] = scriptSeconds;
    return md.str();
}

}  // namespace study
