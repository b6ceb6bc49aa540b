// tests/fuzz/fuzz_manifest.cpp: libFuzzer target for manifest.json, what evolve --resume reads first.
// Property: reading it the way resume does (manifest, its experiment, its base layers) accepts or throws
// common::Error.
#include "fuzz_common.h"
#include "storage/base_layers.h"
#include "storage/experiment_file.h"
#include "storage/json_text.h"
#include "storage/manifest.h"
#include "storage/output_folder.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    fuzz::accepts([&] {
        const storage::Manifest manifest =
            storage::manifestFromJson(storage::parseJsonText(fuzz::text(data, size), "manifest.json"), "manifest.json");
        const evolution::ExperimentConfig experiment =
            storage::recordedExperimentFromJson(manifest.experiment, "manifest.json");
        storage::checkBaseLayers(experiment, manifest.baseLayers);
        storage::toJson(manifest);
    });
    return 0;
}
