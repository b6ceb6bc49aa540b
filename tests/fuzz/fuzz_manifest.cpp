// tests/fuzz/fuzz_manifest.cpp: libFuzzer target for manifest.json, what evolve --resume reads first.
// Property: reading it the way resume does (manifest, its experiment, its base layers) accepts or throws
// common::Error.
#include "evolution/base_layers.h"
#include "evolution/json_io.h"
#include "evolution/output_folder.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    fuzz::accepts([&] {
        const evolution::Manifest manifest =
            evolution::manifestFromJson(evolution::parseJsonText(fuzz::text(data, size), "manifest.json"), "manifest.json");
        const evolution::ExperimentConfig experiment = evolution::experimentFromJson(manifest.experiment, "manifest.json");
        evolution::checkBaseLayers(experiment, manifest.baseLayers);
        evolution::toJson(manifest);
    });
    return 0;
}
