// tests/storage/presets_test.cpp: the embedded experiment presets, one per experiment of SPEC section 2.
#include "storage/presets.h"

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"
#include "evolution/stage_plan.h"
#include "storage/atomic_file.h"
#include "storage/experiment_file.h"

namespace {

using evolution::ExperimentConfig;

/// preset name -> (experiment ID, paper section), as SPEC section 2 numbers them.
const std::map<std::string, std::pair<std::string, std::string>>& expectedPresets()
{
    static const std::map<std::string, std::pair<std::string, std::string>> expected{
        {"monolithic", {"E1", "3.2.1"}},
        {"monolithic-biased", {"E1b", "3.2.1"}},
        {"monolithic-phototaxis-obstacles", {"E1c", "3.2.1"}},
        {"monolithic-phototaxis", {"E1d", "3.2.1"}},
        {"incremental", {"E2", "3.2.2"}},
        {"modularised", {"E3", "3.2.3"}},
        {"modularised-learning", {"E4", "3.2.3"}},
        {"layered", {"E5", "3.2.4"}},
        {"merging", {"E6a", "4"}},
        {"merging-connections", {"E6b", "4"}},
        // Beyond the paper: layer stacks as data (assets/layouts/), each layered and all at once.
        {"stack-l1l3-layered", {"S1", "new"}},
        {"stack-l1l3-all-at-once", {"S1c", "new"}},
        {"stack-escape-layered", {"S2", "new"}},
        {"stack-escape-all-at-once", {"S2c", "new"}},
    };
    return expected;
}

ExperimentConfig preset(const std::string& name) { return storage::parseExperiment(storage::presetJson(name), name); }

TEST(Presets, OnePerExperimentSortedByName)
{
    std::vector<std::string> names;
    for (const auto& p : storage::presets()) names.push_back(p.name);
    std::vector<std::string> expected;
    for (const auto& [name, ids] : expectedPresets()) expected.push_back(name);  // std::map: sorted
    EXPECT_EQ(names, expected);
    EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
    EXPECT_EQ(&storage::presets(), &storage::presets());
}

TEST(Presets, EveryPresetParsesValidatesAndNamesItsExperiment)
{
    for (const auto& [name, ids] : expectedPresets()) {
        SCOPED_TRACE(name);
        const ExperimentConfig e = preset(name);
        EXPECT_EQ(e.name, name);
        EXPECT_EQ(e.id, ids.first);
        EXPECT_EQ(e.paperSection, ids.second);
        EXPECT_FALSE(e.description.empty());
        EXPECT_EQ(e.description.find('\n'), std::string::npos);
        EXPECT_EQ(e.runs, 10);
        EXPECT_EQ(e.ga.population, 30);
        EXPECT_EQ(e.ga.elites, 5);
        EXPECT_EQ(e.ga.trials, 5);
        EXPECT_EQ(e.ga.aggregation, evolution::Aggregation::Min);
        // The all-at-once controls of the layer-stack presets get their layered partner's generations in one stage.
        const bool control = name.find("all-at-once") != std::string::npos;
        if (control) {
            const ExperimentConfig layered = preset(name.substr(0, name.find("all-at-once")) + "layered");
            EXPECT_EQ(e.stages.size(), 1U);
            EXPECT_EQ(e.stages.back().controller, layered.stages.back().controller);
            EXPECT_EQ(e.stages.back().generations, 100 * static_cast<int>(layered.stages.size()));
        }
        for (const auto& stage : e.stages) {
            if (!control) {
                EXPECT_EQ(stage.generations, 100) << stage.name;
            }
            EXPECT_EQ(stage.task.steps, stage.task.kind == evolution::TaskKind::Learning ? 400 : 200) << stage.name;
            EXPECT_EQ(stage.task.obstacles, stage.name == "photo-free" || stage.name == "phototaxis" ? 0 : 10)
                << stage.name;
        }
    }
}

TEST(Presets, EmbeddedTextIsTheAssetFile)
{
    for (const auto& p : storage::presets()) {
        EXPECT_EQ(p.json, storage::readFile(std::string(LE_SOURCE_DIR) + "/assets/experiments/" + p.name + ".json"))
            << p.name;
    }
}

TEST(Presets, UnknownNameListsTheKnownOnes)
{
    try {
        storage::presetJson("layerd");
        FAIL() << "no error";
    } catch (const common::Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind("no preset named 'layerd'; known presets: incremental, layered, ", 0), 0u) << message;
        EXPECT_NE(message.find("monolithic-phototaxis-obstacles"), std::string::npos);
    }
}

TEST(Presets, MonolithicExperiments)
{
    const ExperimentConfig e1 = preset("monolithic");
    ASSERT_EQ(e1.stages.size(), 1u);
    EXPECT_EQ(e1.stages[0].controller, "mono");
    EXPECT_EQ(e1.stages[0].task.kind, evolution::TaskKind::Learning);
    EXPECT_EQ(e1.stages[0].task.targetAProbability, 0.5);
    EXPECT_EQ(preset("monolithic-biased").stages[0].task.targetAProbability, 2.0 / 3.0);
    for (const char* name : {"monolithic-phototaxis-obstacles", "monolithic-phototaxis"}) {
        const ExperimentConfig e = preset(name);
        ASSERT_EQ(e.stages.size(), 1u);
        EXPECT_EQ(e.stages[0].controller, "mono-conditional");
        EXPECT_EQ(e.stages[0].task.kind, evolution::TaskKind::Phototaxis);
    }
}

TEST(Presets, IncrementalKeepsOnePopulation)
{
    const ExperimentConfig e = preset("incremental");
    ASSERT_EQ(e.stages.size(), 2u);
    EXPECT_EQ(e.stages[1].inherit, evolution::Inherit::Population);
    EXPECT_EQ(e.stages[0].controller, e.stages[1].controller);
    ASSERT_EQ(e.stages[1].retests.size(), 2u);
    EXPECT_EQ(e.stages[1].retests[0].name, "photo-free");
    EXPECT_EQ(e.stages[1].retests[0].task.obstacles, 0);
    EXPECT_EQ(e.stages[1].retests[1].task.obstacles, 10);
    EXPECT_EQ(e.stages[1].retests[1].trials, 500);
}

TEST(Presets, ModularisedEvolveEveryLayerAtOnce)
{
    const ExperimentConfig e3 = preset("modularised");
    EXPECT_EQ(e3.stages[0].controller, "L1+L2");
    EXPECT_EQ(e3.stages[0].task.kind, evolution::TaskKind::Phototaxis);
    const ExperimentConfig e4 = preset("modularised-learning");
    EXPECT_EQ(e4.stages[0].controller, "L1+L2+L3");
    EXPECT_EQ(e4.stages[0].task.kind, evolution::TaskKind::Learning);
    EXPECT_TRUE(e4.stages[0].frozen.empty());
}

TEST(Presets, LayeredFreezesLowerLayers)
{
    const ExperimentConfig e = preset("layered");
    ASSERT_EQ(e.stages.size(), 3u);
    EXPECT_EQ(e.stages[0].controller, "L1");
    EXPECT_EQ(e.stages[1].frozen, std::vector<std::string>{"phototaxis"});
    EXPECT_EQ(e.stages[2].frozen, (std::vector<std::string>{"phototaxis", "avoidance"}));
    EXPECT_EQ(e.stages[1].inherit, evolution::Inherit::Best);
    EXPECT_EQ(e.stages[2].inherit, evolution::Inherit::Best);
    ASSERT_EQ(e.stages[1].retests.size(), 2u);
    EXPECT_EQ(e.stages[1].retests[1].lesion, std::vector<std::string>{"avoidance"});
    EXPECT_EQ(e.stages[2].retests[0].task.kind, evolution::TaskKind::Learning);
    // The frozen names are the paper layouts' layer names.
    EXPECT_EQ(evolution::planStage(e, 2).mutableLayers, (std::vector<bool>{false, false, true}));
}

TEST(Presets, MergingExtendsLayered)
{
    const ExperimentConfig layered = preset("layered");
    for (const char* name : {"merging", "merging-connections"}) {
        SCOPED_TRACE(name);
        const ExperimentConfig e = preset(name);
        ASSERT_EQ(e.stages.size(), 4u);
        for (std::size_t s = 0; s < 3; ++s) {
            EXPECT_EQ(storage::toJson(e)["stages"][s], storage::toJson(layered)["stages"][s]);
        }
        EXPECT_EQ(e.seed, layered.seed);  // so the first three stages repeat the layered runs exactly
        EXPECT_TRUE(e.stages[3].frozen.empty());
        EXPECT_EQ(e.stages[3].inherit, evolution::Inherit::Best);
        EXPECT_EQ(e.stages[3].controller, "L1+L2+L3");
    }
    EXPECT_FALSE(preset("merging").stages[3].connectionLayers);
    EXPECT_TRUE(preset("merging-connections").stages[3].connectionLayers);
    EXPECT_EQ(evolution::planStage(preset("merging-connections"), 3).layout.connectionPairs.size(), 2u);
}

}  // namespace
