// tests/storage/manifest_test.cpp: manifests round-trip byte for byte, are parsed strictly, and every
// manifest committed under docs/reproduction/data (and the fuzz seeds) still loads.
#include "storage/manifest.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "file_test_support.h"
#include "storage/json_text.h"

namespace {

using namespace storage_test;

namespace fs = std::filesystem;

storage::Manifest sampleManifest()
{
    storage::Manifest m;
    m.experiment = storage::toJson(storage::parseExperiment(storage::presetJson("monolithic"), "monolithic"));
    m.runSeeds = {1, 18446744073709551615ULL};
    m.version = "1.2.3";
    m.gitCommit = "abc";
    m.startTime = "2026-12-13T04:15:00Z";
    m.threads = 2;
    m.ranks = 3;
    m.commandLine = {"evolve", "monolithic"};
    m.resumes.push_back(
        {{"time", "2026-12-13T05:00:00Z"}, {"threads", 1}, {"commandLine", {"evolve", "--resume", "x"}}});
    return m;
}

TEST(Manifest, RoundTripsByteForByte)
{
    const json j = storage::toJson(sampleManifest());
    const storage::Manifest back = storage::manifestFromJson(json::parse(j.dump(2)), "manifest.json");
    EXPECT_EQ(storage::toJson(back).dump(2), j.dump(2));
    EXPECT_EQ(back.ranks, 3);
    EXPECT_EQ(back.runSeeds[1], 18446744073709551615ULL);
    EXPECT_TRUE(back.endTime.empty());
}

TEST(Manifest, OlderManifestsWithoutRanksLoad)
{
    json j = storage::toJson(sampleManifest());
    j.erase("ranks");
    j.erase("resumes");
    j.erase("baseLayers");
    const storage::Manifest back = storage::manifestFromJson(j, "manifest.json");
    EXPECT_EQ(back.ranks, 1);
    EXPECT_TRUE(back.resumes.empty());
}

TEST(Manifest, AnUnknownKeyIsRefusedNamingTheFileAndTheKey)
{
    json j = storage::toJson(sampleManifest());
    j["thraeds"] = 2;
    EXPECT_EQ(errorOf([&] {
                  storage::manifestFromJson(j, "job/manifest.json");
              }).rfind("job/manifest.json: thraeds: unknown key; expected one of format, formatVersion, ", 0),
              0u);
    j = storage::toJson(sampleManifest());
    j["resumes"][0]["when"] = "now";
    EXPECT_EQ(
        errorOf([&] { storage::manifestFromJson(j, "job/manifest.json"); })
            .rfind("job/manifest.json: resumes[0].when: unknown key; expected one of time, threads, ranks, commandLine",
                   0),
        0u);
}

TEST(Manifest, TypesAreCheckedNamingTheKeyPath)
{
    const json good = storage::toJson(sampleManifest());
    const auto errorWith = [&](const char* key, const json& value) {
        json j = good;
        j[key] = value;
        return errorOf([&] { storage::manifestFromJson(j, "m.json"); });
    };
    EXPECT_EQ(errorWith("threads", 1e300), "m.json: threads: expected an integer in 1..1024, got 1e+300");
    EXPECT_EQ(errorWith("ranks", "two"), "m.json: ranks: expected an integer in 1..2147483647, got \"two\"");
    EXPECT_EQ(errorWith("runSeeds", json::array({-1})),
              "m.json: runSeeds[0]: expected an unsigned 64-bit integer, got -1");
    EXPECT_EQ(errorWith("commandLine", json::array({"evolve", 3})), "m.json: commandLine[1]: expected a string, got 3");
    EXPECT_EQ(errorWith("endTime", 5), "m.json: endTime: expected a string or null, got 5");
    EXPECT_EQ(errorWith("experiment", json::array()), "m.json: experiment: expected an object, got a list");
    EXPECT_EQ(errorWith("format", "evolve-manifesto"),
              "m.json: format: expected \"evolve-manifest\", got \"evolve-manifesto\" (not a file of this kind)");
    EXPECT_EQ(errorWith("formatVersion", 2),
              "m.json: formatVersion: unsupported version 2; this build reads version 1");
    json j = good;
    j.erase("gitCommit");
    EXPECT_EQ(errorOf([&] { storage::manifestFromJson(j, "m.json"); }), "m.json: gitCommit: missing key");
    j = good;
    j["resumes"][0]["threads"] = "one";
    EXPECT_EQ(errorOf([&] { storage::manifestFromJson(j, "m.json"); }),
              "m.json: resumes[0].threads: expected an integer in 1..1024, got \"one\"");
    j = good;
    j["baseLayers"] = json::array({json{{"source", "l.json"}}});
    EXPECT_EQ(errorOf([&] { storage::manifestFromJson(j, "m.json"); }), "m.json: baseLayers[0].layer: missing key");
}

TEST(Manifest, EveryCommittedManifestLoadsAndRewritesByteForByte)
{
    std::vector<fs::path> manifests;
    for (const char* root : {"docs/reproduction/data", "docs/reproduction/stacks/data", "tests/fuzz/corpus/manifest"}) {
        for (const auto& entry : fs::recursive_directory_iterator(fs::path(LE_SOURCE_DIR) / root)) {
            if (entry.is_regular_file() && entry.path().extension() == ".json" &&
                (entry.path().filename() == "manifest.json" || std::string(root).find("fuzz") != std::string::npos)) {
                manifests.push_back(entry.path());
            }
        }
    }
    EXPECT_GE(manifests.size(), 20u);
    for (const fs::path& path : manifests) {
        SCOPED_TRACE(path.string());
        const std::string text = storage::readFile(path.string());
        storage::Manifest manifest;
        ASSERT_NO_THROW(manifest =
                            storage::manifestFromJson(storage::parseJsonText(text, path.string()), path.string()));
        EXPECT_NO_THROW(storage::recordedExperimentFromJson(manifest.experiment, path.string() + ": experiment"));
        // Written when every world section held "obstacleCount" (each stage's task.obstacles now): a user's
        // experiment may not, a recorded one is read without it.
        if (manifest.experiment.at("world").contains("obstacleCount")) {
            EXPECT_NE(errorOf([&] {
                          storage::experimentFromJson(manifest.experiment, "as a user's");
                      }).find("as a user's: world.obstacleCount: not a world key"),
                      std::string::npos);
        }
        // Rewriting what was read gives back the same document (plus "ranks": 1 where an older one had none).
        const json original = json::parse(text);
        json rewritten = storage::toJson(manifest);
        if (!original.contains("ranks")) {
            EXPECT_EQ(rewritten["ranks"], 1);
            rewritten.erase("ranks");
        }
        EXPECT_EQ(rewritten, original);
    }
}

}  // namespace
