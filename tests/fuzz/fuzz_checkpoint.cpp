// tests/fuzz/fuzz_checkpoint.cpp: libFuzzer target for checkpoints (run-<r>/checkpoint.json, evolve --resume).
// The experiment is a tiny version of the merging-connections preset (4 stages: inherit best, frozen layers,
// connection layers); kSettings are the ones tests/fuzz/make-seeds.sh passes to evolve for the seed corpus.
// Properties: parseCheckpoint accepts or throws common::Error. Since mutated input almost never keeps its
// checksum, the input is parsed a second time with the checksum and experiment hash made right, which is
// how the fuzzer reaches the state reader; an accepted state must then run two generations without crashing.
#include <cstdio>
#include <memory>

#include "evolution/evaluator.h"
#include "evolution/run.h"
#include "fuzz_common.h"
#include "storage/checkpoint_file.h"
#include "storage/experiment_file.h"
#include "storage/json_text.h"
#include "storage/presets.h"

namespace {

// Keep in step with tests/fuzz/make-seeds.sh.
constexpr const char* kSettings[] = {"runs=1",
                                     "ga.population=4",
                                     "ga.elites=2",
                                     "ga.trials=1",
                                     "stages.0.generations=2",
                                     "stages.1.generations=2",
                                     "stages.2.generations=2",
                                     "stages.3.generations=2",
                                     "stages.0.task.steps=8",
                                     "stages.1.task.steps=8",
                                     "stages.2.task.steps=8",
                                     "stages.3.task.steps=8",
                                     "stages.0.retests.0.trials=1",
                                     "stages.1.retests.0.trials=1",
                                     "stages.1.retests.1.trials=1",
                                     "stages.2.retests.0.trials=1",
                                     "stages.3.retests.0.trials=1",
                                     "stages.0.retests.0.task.steps=8",
                                     "stages.1.retests.0.task.steps=8",
                                     "stages.1.retests.1.task.steps=8",
                                     "stages.2.retests.0.task.steps=8",
                                     "stages.3.retests.0.task.steps=8"};

const evolution::ExperimentConfig& experiment()
{
    static const evolution::ExperimentConfig config = [] {
        nlohmann::json document = nlohmann::json::parse(storage::presetJson("merging-connections"));
        for (const char* setting : kSettings) storage::applySetting(document, setting);
        return storage::experimentFromJson(document, "the fuzz experiment");
    }();
    return config;
}

std::string hex64(std::uint64_t value)
{
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
    return text;
}

// Two generations from the accepted state, as evolve --resume would run them.
void continueRun(evolution::RunState state)
{
    const std::unique_ptr<evolution::Evaluator> evaluator = evolution::makeSerialEvaluator();
    evolution::Reporter nothing;
    for (int g = 0; g < 2 && evolution::stepRun(experiment(), state, *evaluator, nothing); ++g) {}
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string text = fuzz::text(data, size);
    evolution::RunState state;
    if (fuzz::accepts([&] { state = storage::parseCheckpoint(text, experiment(), "checkpoint.json"); })) {
        continueRun(state);
        return 0;
    }
    nlohmann::json document;
    if (!fuzz::accepts([&] { document = storage::parseJsonText(text, "checkpoint.json"); })) return 0;
    if (!document.is_object() || !document.contains("state")) return 0;
    document["checksum"] = hex64(storage::fnv1a64(document["state"].dump()));
    // The hash a checkpoint of this experiment records (its recipe is checkpoint_file.cpp's).
    document["experimentHash"] = storage::checkpointToJson(evolution::RunState{}, experiment()).at("experimentHash");
    if (!fuzz::accepts([&] { state = storage::checkpointFromJson(document, experiment(), "checkpoint.json"); }))
        return 0;
    continueRun(state);
    return 0;
}
