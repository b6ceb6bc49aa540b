// tests/fuzz/fuzz_study.cpp: libFuzzer target for a study plan of conditions (study run PLAN, study/study_conditions.h)
// and a study folder's study.json. Property: each parse accepts or throws common::Error; an accepted plan's jobs have
// unique labels and folders, and its study.json reads back to the same jobs.
#include <set>

#include "fuzz_common.h"
#include "study/study_conditions.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string text = fuzz::text(data, size);
    // The same bytes as a study.json: refused or read, never a crash.
    fuzz::accepts([&] { study::studyFromJson(text, "study.json"); });
    study::Study plan;
    if (!fuzz::accepts([&] { plan = study::parseStudy(text, "plan.json", "/plans"); })) return 0;
    std::set<std::string> labels, folders;
    for (const study::StudyJob& job : plan.jobs) {
        fuzz::require(labels.insert(job.label).second, "labels are unique");
        fuzz::require(folders.insert(job.folder).second, "folders are unique");
        fuzz::require(!job.folder.empty() && job.folder.front() != '/', "a folder is relative");
    }
    const nlohmann::json written = study::studyJson(plan);
    study::Study back;
    fuzz::require(fuzz::accepts([&] { back = study::studyFromJson(written.dump(), "study.json"); }),
                  "study.json of an accepted plan reads back");
    fuzz::require(study::studyJson(back) == written, "study.json reads back to the same jobs");
    return 0;
}
