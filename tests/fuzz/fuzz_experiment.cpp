// tests/fuzz/fuzz_experiment.cpp: libFuzzer target for experiment files (evolve --config).
// Property: parseExperiment accepts or throws common::Error; what it accepts writes back (toJson) to a
// document that parses to the same configuration.
#include "fuzz_common.h"
#include "storage/experiment_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    evolution::ExperimentConfig experiment;
    if (!fuzz::accepts([&] { experiment = storage::parseExperiment(fuzz::text(data, size), "fuzz.json"); })) return 0;
    const nlohmann::json written = storage::toJson(experiment);
    evolution::ExperimentConfig again;
    fuzz::require(fuzz::accepts([&] { again = storage::experimentFromJson(written, "written"); }),
                  "an accepted experiment does not read back");
    fuzz::require(storage::toJson(again) == written, "an accepted experiment changes on a round trip");
    return 0;
}
