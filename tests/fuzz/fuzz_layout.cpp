// tests/fuzz/fuzz_layout.cpp: libFuzzer target for a layout file (a stage's "layout", assets/layouts/*.json).
// Property: the parse accepts or throws common::Error; an accepted definition compiles and round-trips through
// layoutDefinitionText.
#include "controller/layout_definition.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    controller::LayoutDefinition definition;
    const std::string text = fuzz::text(data, size);
    if (!fuzz::accepts([&] { definition = controller::parseLayoutDefinition(text, "layout.json"); })) return 0;
    fuzz::require(fuzz::accepts([&] { controller::compileLayout(definition); }), "an accepted layout compiles");
    controller::LayoutDefinition again;
    fuzz::require(fuzz::accepts([&] {
                      again =
                          controller::parseLayoutDefinition(controller::layoutDefinitionText(definition), "written");
                  }),
                  "the layout reads back");
    fuzz::require(again == definition, "the layout round-trips");
    // The same text as a stage's inline layout, which may leave out format and version.
    fuzz::accepts([&] { controller::parseLayoutDefinition(text, "experiment.json", true, "stages[0].layout"); });
    return 0;
}
