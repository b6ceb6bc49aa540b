// study/src/folder_comparison.cpp: two finished jobs' last stages, metric by metric.
#include "study/folder_comparison.h"

#include <algorithm>
#include <cstdio>

#include "common/error.h"
#include "evolution/summary.h"

namespace study {

FolderComparison compareFolders(const StudyFolder& a, const StudyFolder& b, const std::vector<std::string>& metrics)
{
    if (a.metrics.empty() || b.metrics.empty())
        throw common::Error((a.metrics.empty() ? a.dir : b.dir) + ": summary.json has no stage");
    const int lastA = static_cast<int>(a.metrics.size()) - 1;
    const int lastB = static_cast<int>(b.metrics.size()) - 1;
    FolderComparison out;
    out.a = a.dir;
    out.b = b.dir;
    out.experimentA = a.experiment.name;
    out.experimentB = b.experiment.name;
    out.stageA = a.experiment.stages.at(static_cast<std::size_t>(lastA)).name;
    out.stageB = b.experiment.stages.at(static_cast<std::size_t>(lastB)).name;
    std::vector<std::string> names = metrics;
    if (names.empty()) {
        for (const storage::SummaryMetric& m : a.metrics[static_cast<std::size_t>(lastA)]) {
            const auto& other = b.metrics[static_cast<std::size_t>(lastB)];
            if (std::any_of(other.begin(), other.end(),
                            [&](const storage::SummaryMetric& o) { return o.name == m.name; }))
                names.push_back(m.name);
        }
    }
    for (const std::string& name : names) {
        MetricComparison c;
        c.metric = name;
        c.a = a.metric(lastA, name);
        c.b = b.metric(lastB, name);
        c.test = mannWhitneyU(c.a, c.b);
        out.metrics.push_back(std::move(c));
    }
    return out;
}

namespace {

std::string summaryText(const std::vector<double>& values)
{
    const evolution::Summary s = evolution::summarizeFinite(values);
    char text[128];
    std::snprintf(text, sizeof text, "%.3f [%.3f, %.3f] (%d)", s.median, s.q1, s.q3, s.n);
    return text;
}

}  // namespace

std::string formatFolderComparison(const FolderComparison& c)
{
    std::string out = "| metric (last stages: '" + c.stageA + "' of " + c.experimentA + ", '" + c.stageB + "' of " +
        c.experimentB + ") | " + c.experimentA + " median [q1, q3] (runs) | " + c.experimentB +
        " median [q1, q3] (runs) | U | p (two-sided) |\n|---|---|---|---|---|\n";
    for (const MetricComparison& m : c.metrics) {
        char tail[96];
        std::snprintf(tail, sizeof tail, " | %g | %.3g%s |\n", m.test.statistic, m.test.pValue,
                      m.test.exact ? "" : " (normal)");
        out += "| `" + m.metric + "` | " + summaryText(m.a) + " | " + summaryText(m.b) + tail;
    }
    return out;
}

}  // namespace study
