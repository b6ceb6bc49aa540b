// tests/fuzz/fuzz_world.cpp: libFuzzer target for a world file (evolve --world FILE, assets/worlds/*.json).
// Property: the parse accepts or throws common::Error; an accepted world validates and writes back (toJson) to
// the same world.
#include "fuzz_common.h"
#include "storage/world_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    sim::WorldConfig world;
    if (!fuzz::accepts([&] { world = storage::parseWorld(fuzz::text(data, size), "world.json"); })) return 0;
    fuzz::require(fuzz::accepts([&] { world.validate(); }), "an accepted world validates");
    const nlohmann::json written = storage::toJson(world);
    sim::WorldConfig again;
    fuzz::require(fuzz::accepts([&] { again = storage::worldFromJson(written, "written"); }), "the world reads back");
    fuzz::require(storage::toJson(again) == written, "the world round-trips");
    return 0;
}
