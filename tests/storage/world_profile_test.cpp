// tests/storage/world_profile_test.cpp: world profiles (assets/worlds/*.json): loading and refusal, the
// precedence profile < experiment overrides < --world < --set world.*, and spec-v2 == today's defaults.
#include "storage/world_profile.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "common/error.h"
#include "file_test_support.h"
#include "storage/atomic_file.h"
#include "storage/checkpoint_file.h"
#include "storage/experiment_file.h"
#include "storage/json_text.h"
#include "storage/presets.h"
#include "storage/world_file.h"

namespace {

using nlohmann::json;

using storage_test::errorOf;

/// A profile file in a fresh temporary folder, removed at the end of the test.
class WorldProfileFile : public ::testing::Test {
protected:
    void SetUp() override
    {
        m_dir = std::filesystem::temp_directory_path() /
            ("le-world-profile-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::create_directories(m_dir);
    }
    void TearDown() override { std::filesystem::remove_all(m_dir); }
    std::string write(const std::string& name, const std::string& text)
    {
        const std::string path = (m_dir / name).string();
        std::ofstream(path) << text;
        return path;
    }
    std::filesystem::path m_dir;
};

/// A one-stage experiment document in the given world profile, with optional world overrides.
json experimentDocument(const std::string& profile, const json& world = nullptr)
{
    json d = {
        {"name", "t"},
        {"worldProfile", profile},
        {"stages",
         json::array({{{"name", "s"}, {"controller", "L1"}, {"task", {{"kind", "phototaxis"}}}, {"generations", 1}}})}};
    if (!world.is_null()) d["world"] = world;
    return d;
}

TEST(WorldProfiles, SpecV2IsTheDefaultsBitForBit)
{
    // dump() prints the shortest text that reads back to the same double, so equal dumps are equal bits.
    EXPECT_EQ(storage::toJson(storage::worldProfile("spec-v2")).dump(), storage::toJson(sim::WorldConfig{}).dump());
    EXPECT_STREQ(storage::kLegacyWorldProfile, "spec-v2");
}

TEST(WorldProfiles, EveryEmbeddedProfileListsEveryKeyAndMatchesItsFile)
{
    const json keys = storage::toJson(sim::WorldConfig{});
    ASSERT_FALSE(storage::worldProfiles().empty());
    for (const storage::WorldProfile& p : storage::worldProfiles()) {
        SCOPED_TRACE(p.name);
        const json text = json::parse(p.json);
        for (const auto& [key, value] : keys.items()) EXPECT_TRUE(text.contains(key)) << key;
        EXPECT_EQ(p.json, storage::readFile(std::string(LE_SOURCE_DIR) + "/assets/worlds/" + p.name + ".json"));
        EXPECT_NO_THROW(storage::worldProfile(p.name));
    }
}

TEST(WorldProfiles, AnUnknownNameListsTheProfiles)
{
    const std::string message = errorOf([] { storage::resolveWorld("spec-v3"); });
    EXPECT_NE(message.find("--world spec-v3"), std::string::npos) << message;
    EXPECT_NE(message.find("spec-v2"), std::string::npos) << message;
}

TEST_F(WorldProfileFile, AFileIsReadStrictlyOverTheDefaults)
{
    const std::string path = write("w.json", R"({"haltSteps": 50, "arenaWidth": 110})");
    const storage::ResolvedWorld w = storage::resolveWorld(path);
    EXPECT_EQ(w.profile, "file:" + path);
    EXPECT_EQ(w.world.haltSteps, 50);
    EXPECT_EQ(w.world.arenaWidth, 110.0);
    EXPECT_EQ(w.world.irRange, sim::WorldConfig{}.irRange);
}

TEST_F(WorldProfileFile, AnUnknownKeyIsRefusedNamingFileAndKey)
{
    const std::string path = write("typo.json", R"({"haltStep": 50})");
    const std::string message = errorOf([&] { storage::resolveWorld(path); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("haltStep: unknown key"), std::string::npos) << message;
}

TEST_F(WorldProfileFile, ABadValueIsRefusedNamingFileAndKey)
{
    const std::string type = write("type.json", R"({"irRange": "far"})");
    std::string message = errorOf([&] { storage::resolveWorld(type); });
    EXPECT_NE(message.find(type), std::string::npos) << message;
    EXPECT_NE(message.find("irRange"), std::string::npos) << message;

    const std::string range = write("range.json", R"({"irRange": -1})");
    message = errorOf([&] { storage::resolveWorld(range); });
    EXPECT_NE(message.find(range), std::string::npos) << message;
    EXPECT_NE(message.find("world.irRange: expected a number in [0.1, 10000] cm, got -1"), std::string::npos)
        << message;

    const std::string syntax = write("syntax.json", R"({"irRange": )");
    message = errorOf([&] { storage::resolveWorld(syntax); });
    EXPECT_NE(message.find(syntax), std::string::npos) << message;
}

TEST_F(WorldProfileFile, PrecedenceProfileThenOverridesThenWorldFlagThenSet)
{
    // The profile alone, then the experiment's overrides over it.
    json d = experimentDocument("spec-v2", {{"haltSteps", 7}});
    evolution::ExperimentConfig e = storage::experimentFromJson(d, "t");
    EXPECT_EQ(e.worldProfile, "spec-v2");
    EXPECT_EQ(e.world.haltSteps, 7);
    EXPECT_EQ(e.world.arenaWidth, 100.0);

    // --world over both: its values, not the experiment's override.
    const std::string path = write("w.json", R"({"arenaWidth": 110, "irRange": 8})");
    storage::applyWorld(d, storage::resolveWorld(path));
    e = storage::experimentFromJson(d, "t");
    EXPECT_EQ(e.worldProfile, "file:" + path);
    EXPECT_EQ(e.world.haltSteps, 0);
    EXPECT_EQ(e.world.arenaWidth, 110.0);

    // --set world.* over --world.
    storage::applySetting(d, "world.irRange=6");
    e = storage::experimentFromJson(d, "t");
    EXPECT_EQ(e.world.irRange, 6.0);
    EXPECT_EQ(e.world.arenaWidth, 110.0);

    // Another embedded profile as the base: its values, then the experiment's overrides.
    const evolution::ExperimentConfig c =
        storage::experimentFromJson(experimentDocument("calibrated", {{"haltSteps", 7}}), "t");
    EXPECT_EQ(c.world.arenaWidth, storage::worldProfile("calibrated").arenaWidth);
    EXPECT_NE(c.world.arenaWidth, 100.0);
    EXPECT_EQ(c.world.haltSteps, 7);

    // An embedded --world drops the overrides too.
    json named = experimentDocument("spec-v2", {{"haltSteps", 7}});
    storage::applyWorld(named, storage::resolveWorld("spec-v2"));
    EXPECT_EQ(storage::experimentFromJson(named, "t").world.haltSteps, 0);
}

TEST_F(WorldProfileFile, TheManifestRecordsProfileAndWorldAndReadsBackWithoutTheFile)
{
    const std::string path = write("w.json", R"({"arenaWidth": 110})");
    json d = experimentDocument("spec-v2");
    storage::applyWorld(d, storage::resolveWorld(path));
    const evolution::ExperimentConfig e = storage::experimentFromJson(d, "t");
    const json manifest = storage::toJson(e);
    EXPECT_EQ(manifest.at("worldProfile"), "file:" + path);
    EXPECT_EQ(manifest.at("world").at("arenaWidth"), 110.0);
    std::filesystem::remove(path);
    EXPECT_EQ(storage::toJson(storage::experimentFromJson(manifest, "manifest")).dump(), manifest.dump());
}

TEST(WorldProfiles, AnExperimentMustNameAKnownProfile)
{
    std::string message = errorOf([] { storage::experimentFromJson(experimentDocument("spec-v3"), "x.json"); });
    EXPECT_NE(message.find("x.json: worldProfile: expected an embedded world profile (calibrated, spec-v2)"),
              std::string::npos)
        << message;
    // A world from a file lists every key, so an experiment cannot lean on a file that is gone.
    message = errorOf([] {
        storage::experimentFromJson(experimentDocument("file:w.json", {{"haltSteps", 1}}), "x.json");
    });
    EXPECT_NE(message.find("x.json: world.arenaHeight: missing key"), std::string::npos) << message;
}

TEST(WorldProfiles, AnExperimentWithoutAProfileIsInSpecV2)
{
    json d = experimentDocument("spec-v2");
    d.erase("worldProfile");
    const evolution::ExperimentConfig e = storage::experimentFromJson(d, "t");
    EXPECT_EQ(e.worldProfile, "spec-v2");
    EXPECT_EQ(storage::toJson(e.world).dump(), storage::toJson(sim::WorldConfig{}).dump());
}

TEST(WorldProfiles, TheCheckpointHashIgnoresTheLabel)
{
    // The label changes no value (the world holds every one), and checkpoints from before profiles stay valid.
    evolution::ExperimentConfig a = storage::experimentFromJson(experimentDocument("spec-v2"), "t");
    evolution::ExperimentConfig b = a;
    b.worldProfile = "file:elsewhere.json";
    const evolution::RunState state;
    EXPECT_EQ(storage::checkpointToJson(state, a).at("experimentHash"),
              storage::checkpointToJson(state, b).at("experimentHash"));
    json before = storage::toJson(a);
    before.erase("worldProfile");
    before["world"]["obstacleCount"] = 10;  // what every world section held before the count was the task's alone
    for (auto& stage : before["stages"]) stage.erase("initialGateBias");  // null: as before the key existed
    EXPECT_EQ(storage::checkpointToJson(state, a).at("experimentHash"), [&] {
        char text[17];
        std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(storage::fnv1a64(before.dump())));
        return std::string(text);
    }());
}

TEST(WorldProfiles, WorldSettingsNameAWorldKey)
{
    const sim::WorldConfig w =
        storage::applyWorldSettings(sim::WorldConfig{}, {"world.haltSteps=50", "world.collisionMode=slide"});
    EXPECT_EQ(w.haltSteps, 50);
    EXPECT_EQ(w.collisionMode, sim::CollisionMode::Slide);
    EXPECT_NE(errorOf([] { storage::applyWorldSettings({}, {"ga.trials=3"}); }).find("expected world.KEY=VALUE"),
              std::string::npos);
    EXPECT_NE(errorOf([] { storage::applyWorldSettings({}, {"world.halt=3"}); }).find("--set world.halt: no such key"),
              std::string::npos);
    EXPECT_NE(errorOf([] {
                  storage::applyWorldSettings({}, {"world.haltSteps=-3"});
              }).find("world.haltSteps: expected a whole number in [0, 1000000], got -3"),
              std::string::npos);
}

TEST_F(WorldProfileFile, TheObstacleCountIsRefusedSayingItIsTheTasks)
{
    const std::string path = write("count.json", R"({"haltSteps": 50, "obstacleCount": 10})");
    EXPECT_EQ(errorOf([&] { storage::resolveWorld(path); }),
              "--world: " + path +
                  ": obstacleCount: not a world key: the obstacle count is each stage's task.obstacles");
    EXPECT_EQ(errorOf([] { storage::applyWorldSettings({}, {"world.obstacleCount=5"}); }),
              "--set world.obstacleCount: not a world key: the obstacle count is each stage's task.obstacles");
    for (const storage::WorldProfile& p : storage::worldProfiles())
        EXPECT_FALSE(json::parse(p.json).contains("obstacleCount")) << p.name;
}

TEST(WorldProfiles, EveryPresetNamesItsWorld)
{
    for (const storage::Preset& p : storage::presets()) {
        SCOPED_TRACE(p.name);
        const json text = json::parse(p.json);
        ASSERT_TRUE(text.contains("worldProfile"));
        EXPECT_TRUE(storage::isWorldProfile(text.at("worldProfile").get<std::string>()));
    }
}

}  // namespace
