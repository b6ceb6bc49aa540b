// tests/fuzz/fuzz_summary.cpp: libFuzzer target for summary.json, what report, analyze and the study read back.
// Property: reading it accepts or throws common::Error; what it accepts has one value per run in every metric and
// one perRun entry per run.
#include "fuzz_common.h"
#include "storage/json_text.h"
#include "storage/summary_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    fuzz::accepts([&] {
        const storage::SummaryFile summary =
            storage::summaryFromJson(storage::parseJsonText(fuzz::text(data, size), "summary.json"), "summary.json");
        fuzz::require(summary.perRun.size() == static_cast<std::size_t>(summary.runs), "one perRun entry per run");
        fuzz::require(summary.metrics.size() == summary.stageNames.size(), "one metric list per stage");
        for (const auto& stage : summary.metrics)
            for (const storage::SummaryMetric& metric : stage)
                fuzz::require(metric.perRun.size() == static_cast<std::size_t>(summary.runs), "one value per run");
    });
    return 0;
}
