// tests/storage/world_file_test.cpp: a world on its own, read by the experiment's "world" reader.
#include "storage/world_file.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "file_test_support.h"

namespace {

using namespace storage_test;

TEST(WorldFile, EveryFieldRoundTripsBitwise)
{
    const sim::WorldConfig w = unusualExperiment().world;
    const sim::WorldConfig back = storage::worldFromJson(json::parse(storage::toJson(w).dump()), "w.json");
    // The experiment writes its "world" section with the same writer, key for key.
    EXPECT_EQ(storage::toJson(back), storage::toJson(w));
    EXPECT_EQ(storage::toJson(unusualExperiment())["world"], storage::toJson(w));
    EXPECT_SAME(back.sensorNoise, w.sensorNoise);
    EXPECT_SAME(back.controlPeriod, w.controlPeriod);
    EXPECT_EQ(back.collisionMode, sim::CollisionMode::Slide);
    EXPECT_EQ(back.physicsSubsteps, w.physicsSubsteps);
}

TEST(WorldFile, MissingKeysTakeTheDefaults)
{
    const sim::WorldConfig w = storage::parseWorld(R"({"irRange": 4.5})", "w.json");
    EXPECT_EQ(w.irRange, 4.5);
    sim::WorldConfig expected;
    expected.irRange = 4.5;
    EXPECT_EQ(storage::toJson(w), storage::toJson(expected));
    EXPECT_EQ(storage::toJson(storage::parseWorld("{}", "w.json")), storage::toJson(sim::WorldConfig{}));
}

TEST(WorldFile, UnknownKeysAndBadValuesNameTheFileAndTheKey)
{
    EXPECT_EQ(errorOf([] {
                  storage::parseWorld(R"({"irRnage": 4.5})", "w.json");
              }).rfind("w.json: irRnage: unknown key; expected one of arenaWidth, ", 0),
              0u);
    EXPECT_EQ(errorOf([] { storage::parseWorld(R"({"collisionMode": "bounce"})", "w.json"); }),
              "w.json: collisionMode: expected \"stop\" or \"slide\", got \"bounce\"");
    EXPECT_EQ(errorOf([] { storage::parseWorld(R"({"irRange": "far"})", "w.json"); }),
              "w.json: irRange: expected a number, got \"far\"");
    EXPECT_EQ(errorOf([] { storage::parseWorld("[]", "w.json"); }), "w.json: expected an object, got a list");
    EXPECT_EQ(errorOf([] { storage::parseWorld(R"({"arenaWidth": -1})", "w.json"); }),
              "w.json: world.arenaWidth: expected a number in [0.1, 10000] cm, got -1");
    EXPECT_EQ(errorOf([] {
                  storage::parseWorld(R"({"irRange": )", "w.json");
              }).rfind("w.json: not valid JSON (truncated or corrupted?) at byte ", 0),
              0u);
}

TEST(WorldFile, TheObstacleCountIsNotAWorldKey)
{
    EXPECT_FALSE(storage::toJson(sim::WorldConfig{}).contains("obstacleCount"));
    EXPECT_EQ(errorOf([] { storage::parseWorld(R"({"obstacleCount": 3})", "w.json"); }),
              "w.json: obstacleCount: not a world key: the obstacle count is each stage's task.obstacles");
    const std::string unknown = errorOf([] { storage::parseWorld(R"({"irRnage": 4.5})", "w.json"); });
    EXPECT_EQ(unknown.find("obstacleCount"), std::string::npos) << unknown;  // not among the keys it lists
}

TEST(WorldFile, AKeyGivenTwiceIsRefused)
{
    // The JSON library would keep the second silently; a copied line edited in one place must not win unseen.
    EXPECT_EQ(errorOf([] { storage::parseWorld(R"({"irRange": 4.5, "arenaWidth": 200, "irRange": 9})", "w.json"); }),
              "w.json: irRange: key given twice; expected each key once");
}

TEST(WorldFile, TheExperimentsWorldSectionFollowsTheSameRules)
{
    json doc = json::parse(R"({"world": {"irRnage": 4.5}, "stages": [{"name": "s"}]})");
    EXPECT_EQ(errorOf([&] {
                  storage::experimentFromJson(doc, "x.json");
              }).rfind("x.json: world.irRnage: unknown key; expected one of arenaWidth, ", 0),
              0u);
    doc["world"] = json::parse(R"({"collisionMode": "bounce"})");
    EXPECT_EQ(errorOf([&] { storage::experimentFromJson(doc, "x.json"); }),
              "x.json: world.collisionMode: expected \"stop\" or \"slide\", got \"bounce\"");
    doc["world"] = json::parse(R"({"irRange": 4.5, "collisionMode": "slide"})");
    EXPECT_EQ(storage::toJson(storage::experimentFromJson(doc, "x.json").world),
              storage::toJson(storage::parseWorld(doc["world"].dump(), "w.json")));
}

TEST(WorldFile, LoadNamesTheFile)
{
    const std::string path = tempPath("world.json");
    {
        std::ofstream out(path);
        out << storage::toJson(unusualExperiment().world).dump(2);
    }
    EXPECT_EQ(storage::toJson(storage::loadWorld(path)), storage::toJson(unusualExperiment().world));
    {
        std::ofstream out(path);
        out << R"({"motorNoise": true})";
    }
    EXPECT_EQ(errorOf([&] { storage::loadWorld(path); }), path + ": motorNoise: expected a number, got true");
    std::filesystem::remove(path);
    EXPECT_NE(errorOf([&] { storage::loadWorld(path); }).find(path), std::string::npos);
}

}  // namespace
