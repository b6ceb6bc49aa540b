// tests/support/job_folder.h: comparing two job folders file by file with their wall-clock times masked, for the
// tests that kill or interrupt a job and resume it against an uninterrupted one.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/process.h"

namespace testing_support {

// Every file of a job folder, relative, sorted.
inline std::vector<std::string> listing(const std::filesystem::path& job)
{
    std::vector<std::string> files;
    for (const std::filesystem::directory_entry& entry : std::filesystem::recursive_directory_iterator(job))
        files.push_back(std::filesystem::relative(entry.path(), job).string());
    std::sort(files.begin(), files.end());
    return files;
}

// A file's content with its times masked: the manifest's start/end times, resume records and command line (it
// differs where a test stopped the job with --stop-after-generations), generations.csv's seconds column, the
// report's data times. Checkpoints hold no time: compared byte for byte.
inline std::string masked(const std::filesystem::path& file)
{
    const std::string name = file.filename().string();
    if (name == "manifest.json") {
        nlohmann::json manifest = nlohmann::json::parse(slurp(file));
        for (const char* key : {"startTime", "endTime", "resumes", "commandLine"}) manifest.erase(key);
        return manifest.dump(1);
    }
    if (name == "generations.csv") return withoutSeconds(file);
    if (name == "report.html") {
        const std::string text = slurp(file);
        const std::string open = "<script type=\"application/json\" id=\"le-data\">";
        const std::size_t begin = text.find(open);
        if (begin == std::string::npos) return text;
        const std::size_t end = text.find("</script>", begin);
        nlohmann::json data = nlohmann::json::parse(text.substr(begin + open.size(), end - begin - open.size()));
        data.erase("generated");
        for (nlohmann::json& folder : data["folders"])
            for (const char* key : {"startTime", "endTime", "resumes", "command"}) folder["manifest"].erase(key);
        return text.substr(0, begin) + data.dump(1) + text.substr(end);
    }
    return slurp(file);
}

// The two job folders hold the same files with the same content, times masked.
inline void expectSameFiles(const std::filesystem::path& reference, const std::filesystem::path& job)
{
    const std::vector<std::string> files = listing(reference);
    ASSERT_EQ(files, listing(job));
    ASSERT_GT(files.size(), 10u);
    for (const std::string& file : files) {
        if (std::filesystem::is_directory(reference / file)) continue;
        EXPECT_EQ(masked(reference / file), masked(job / file)) << file;
    }
}

}  // namespace testing_support
