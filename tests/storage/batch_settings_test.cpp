// tests/storage/batch_settings_test.cpp: evaluation batch settings (what cluster::MpiEvaluator ships): bit-exact round trips, strict errors.
#include "storage/batch_settings.h"

#include <gtest/gtest.h>

#include "evolution/stage_plan.h"
#include "file_test_support.h"

namespace {

using namespace storage_test;

// ---- evaluation batch settings (what cluster::MpiEvaluator ships) ----------------------------------

TEST(BatchSettingsJson, RoundTripsEveryFieldBitExactly)
{
    const ExperimentConfig e = storage::parseExperiment(storage::presetJson("merging-connections"), "preset");
    const controller::ControllerLayout layout = evolution::planStage(e, 3).layout;
    evolution::EvaluationBatch batch;
    batch.layout = &layout;
    batch.plasticity.activity = controller::ActivityConvention::Mapped;
    batch.plasticity.weightScale = 0.1 + 0.2;  // not a short decimal: must come back to the same bits
    batch.context = evolution::trialContext(e, e.stages[2].task);
    batch.context.world.sensorNoise = 1.0 / 3.0;
    batch.context.world.collisionMode = sim::CollisionMode::Slide;
    batch.aggregation = evolution::Aggregation::Mean;
    batch.lesioned = {false, true, false};
    const storage::BatchSettings back =
        storage::batchSettingsFromJson(json::parse(storage::batchSettingsToJson(batch).dump()), "test");
    EXPECT_EQ(back.layout, layout);
    EXPECT_EQ(back.plasticity.activity, controller::ActivityConvention::Mapped);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.plasticity.weightScale), std::bit_cast<std::uint64_t>(0.1 + 0.2));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.context.world.sensorNoise), std::bit_cast<std::uint64_t>(1.0 / 3.0));
    EXPECT_EQ(back.context.world.collisionMode, sim::CollisionMode::Slide);
    EXPECT_EQ(back.context.task.kind, evolution::TaskKind::Learning);
    EXPECT_EQ(back.context.task.steps, batch.context.task.steps);
    EXPECT_EQ(back.aggregation, evolution::Aggregation::Mean);
    EXPECT_EQ(back.lesioned, batch.lesioned);
    // The same settings give the same text, so the evaluator can tell a change by comparing texts.
    EXPECT_EQ(storage::batchSettingsToJson(batch).dump(), storage::batchSettingsToJson(batch).dump());
}

TEST(BatchSettingsJson, AnUnknownKeyOrAForeignFormatIsRefusedNamingIt)
{
    const ExperimentConfig e = storage::parseExperiment(storage::presetJson("layered"), "preset");
    const controller::ControllerLayout layout = evolution::planStage(e, 0).layout;
    evolution::EvaluationBatch batch;
    batch.layout = &layout;
    json document = storage::batchSettingsToJson(batch);
    document["world"]["arenaWidht"] = 3;
    EXPECT_NE(errorOf([&] {
                  storage::batchSettingsFromJson(document, "from rank 0");
              }).find("from rank 0: world.arenaWidht: unknown key"),
              std::string::npos);
    document = storage::batchSettingsToJson(batch);
    document["format"] = "something-else";
    EXPECT_NE(errorOf([&] { storage::batchSettingsFromJson(document, "from rank 0"); }).find("format"),
              std::string::npos);
}

TEST(BatchSettingsJson, TheObstacleCountIsTheTasksAndAnOlderWorldSectionWithItStillReads)
{
    const ExperimentConfig e = storage::parseExperiment(storage::presetJson("layered"), "preset");
    const controller::ControllerLayout layout = evolution::planStage(e, 1).layout;
    evolution::EvaluationBatch batch;
    batch.layout = &layout;
    batch.context = evolution::trialContext(e, e.stages[1].task);
    json document = storage::batchSettingsToJson(batch);
    EXPECT_FALSE(document["world"].contains("obstacleCount"));
    EXPECT_EQ(document["task"]["obstacles"], 10);
    // Written by this tool before the count left the world section: skipped, not refused.
    document["world"]["obstacleCount"] = 10;
    const storage::BatchSettings back = storage::batchSettingsFromJson(document, "from rank 0");
    evolution::EvaluationBatch again = batch;
    again.context = back.context;
    EXPECT_EQ(storage::batchSettingsToJson(again), storage::batchSettingsToJson(batch));
}

}  // namespace
