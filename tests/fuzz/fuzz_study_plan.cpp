// tests/fuzz/fuzz_study_plan.cpp: libFuzzer target for a study plan (assets/studies/*.json, analyze study-plan).
// Property: the parse accepts or throws common::Error; an accepted plan lists its jobs for scripts/reproduce.sh
// and orders its variants without an error.
#include "fuzz_common.h"
#include "study/study_plan.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    study::StudyPlan plan;
    if (!fuzz::accepts([&] { plan = study::parseStudyPlan(fuzz::text(data, size), "plan.json"); })) return 0;
    fuzz::require(plan.variantsInTableOrder().size() == plan.variants.size(), "tableOrder orders every variant");
    for (const bool tiny : {false, true})
        fuzz::require(fuzz::accepts([&] { study::studyPlanLines(plan, "out", tiny, true); }), "an accepted plan lists");
    return 0;
}
