// tests/fuzz/fuzz_generations.cpp: libFuzzer target for generations.csv, what plot, report, analyze and a resume
// (its prefix) read. Property: the parse accepts or throws common::Error; an accepted row lies in the bounds a job
// writes; the prefix of the rows it accepted is no longer than the text.
#include "fuzz_common.h"
#include "storage/generations_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string text = fuzz::text(data, size);
    std::vector<storage::GenerationRow> rows;
    if (!fuzz::accepts([&] { rows = storage::parseGenerationsCsv(text, "generations.csv"); })) return 0;
    for (const storage::GenerationRow& row : rows) {
        fuzz::require(row.run >= 0 && row.run <= 99999, "an accepted run number is in 0..99999");
        fuzz::require(row.stage >= 0 && row.stage <= 999, "an accepted stage is in 0..999");
        fuzz::require(row.generation >= 0 && row.generation <= 999999, "an accepted generation is in 0..999999");
    }
    fuzz::accepts([&] {
        const std::size_t prefix =
            storage::generationsCsvPrefix(text, static_cast<std::int64_t>(rows.size()), "generations.csv");
        fuzz::require(prefix <= text.size(), "the prefix lies within the text");
    });
    return 0;
}
