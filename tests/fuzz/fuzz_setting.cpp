// tests/fuzz/fuzz_setting.cpp: libFuzzer target for --set KEY.PATH=VALUE, applied to a preset document.
// The first byte picks the preset; the rest, split at newlines, are up to four settings applied in turn.
// Property: applySetting and the parse that follows accept or throw common::Error.
#include <string>
#include <vector>

#include "fuzz_common.h"
#include "storage/experiment_file.h"
#include "storage/presets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size == 0) return 0;
    const auto& presets = storage::presets();
    const storage::Preset& preset = presets[data[0] % presets.size()];
    nlohmann::json document = nlohmann::json::parse(preset.json);
    const std::string input = fuzz::text(data + 1, size - 1);
    std::vector<std::string> settings;
    for (std::size_t start = 0; start <= input.size() && settings.size() < 4;) {
        const std::size_t end = input.find('\n', start);
        settings.push_back(input.substr(start, end == std::string::npos ? std::string::npos : end - start));
        if (end == std::string::npos) break;
        start = end + 1;
    }
    for (const std::string& setting : settings) {
        if (!fuzz::accepts([&] { storage::applySetting(document, setting); })) return 0;
    }
    fuzz::accepts([&] { storage::experimentFromJson(document, "--set"); });
    return 0;
}
