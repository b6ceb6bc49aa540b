// tests/storage/base_layers_test.cpp: starting a run from ready-evolved layers (storage/base_layers.h).
#include "storage/base_layers.h"

#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "evolution/stage_plan.h"
#include "storage/experiment_file.h"
#include "storage/manifest.h"
#include "support/tiny_layered.h"

namespace storage {
namespace {

using namespace evolution;

namespace fs = std::filesystem;

// The layered schedule's first stage (L1, layer "phototaxis") and a phototaxis layer drawn by another run.
struct Fixture {
    ExperimentConfig experiment = testing_support::tinyLayered("tiny-base",
                                                               {.seed = 3,
                                                                .runs = 1,
                                                                .population = 6,
                                                                .trials = 2,
                                                                .generations = 2,
                                                                .steps = 30,
                                                                .learningSteps = 40,
                                                                .retestTrials = 5});
    BaseLayer base;
    Fixture()
    {
        const RunState other = startRun(experiment, 1);
        const controller::ControllerGenome drawn =
            initialPopulation(experiment, planStage(experiment, 0), other).front();
        base.source = "photo.json";
        base.layer.spec = planStage(experiment, 0).layout.layers.front();
        base.layer.genome = drawn.layers.front();
        base.layer.provenance = {{"run", 1}};
    }
};

std::string errorOf(const ExperimentConfig& experiment, const std::vector<BaseLayer>& layers)
{
    try {
        checkBaseLayers(experiment, layers);
    } catch (const common::Error& e) {
        return e.what();
    }
    return "no error";
}

TEST(BaseLayers, AFittingLayerPassesAndIsFrozenOnce)
{
    Fixture f;
    EXPECT_EQ(f.base.layer.spec.name, "phototaxis");
    EXPECT_EQ(errorOf(f.experiment, {f.base}), "no error");
    EXPECT_EQ(errorOf(f.experiment, {}), "no error");
    ASSERT_TRUE(f.experiment.stages.front().frozen.empty());
    const ExperimentConfig recorded = withBaseLayers(f.experiment, {f.base});
    EXPECT_EQ(recorded.stages.front().frozen, (std::vector<std::string>{"phototaxis"}));
    EXPECT_EQ(withBaseLayers(recorded, {f.base}).stages.front().frozen, (std::vector<std::string>{"phototaxis"}));
    EXPECT_EQ(recorded.stages[1].frozen, f.experiment.stages[1].frozen);  // later stages untouched
}

TEST(BaseLayers, EachMisfitIsNamed)
{
    Fixture f;
    BaseLayer unknown = f.base;
    unknown.layer.spec.name = "flying";
    EXPECT_EQ(errorOf(f.experiment, {unknown}),
              "--base-layers photo.json: layer 'flying': no layer of that name in the first stage's controller L1 "
              "(layers: phototaxis)");

    BaseLayer shape = f.base;
    shape.layer.genome.shape.hidden += 1;
    const std::string shapeError = errorOf(f.experiment, {shape});
    EXPECT_EQ(shapeError.rfind("--base-layers photo.json: layer 'phototaxis': shape ", 0), 0u) << shapeError;
    EXPECT_NE(shapeError.find("does not fit L1, which expects"), std::string::npos) << shapeError;

    // Same name and shape, other sensors: before, it was swapped in and ran on inputs it was not evolved for.
    BaseLayer rewired = f.base;
    ASSERT_GE(rewired.layer.spec.inputs.size(), 2u);
    std::swap(rewired.layer.spec.inputs[0], rewired.layer.spec.inputs[1]);
    ASSERT_NE(rewired.layer.spec.inputs, f.base.layer.spec.inputs);
    const std::string wiringError = errorOf(f.experiment, {rewired});
    EXPECT_EQ(wiringError.rfind("--base-layers photo.json: layer 'phototaxis': input 0 is wired to ", 0), 0u)
        << wiringError;
    EXPECT_NE(wiringError.find("but layer 0 of L1 takes"), std::string::npos) << wiringError;
    EXPECT_THROW(startRunWithBaseLayers(withBaseLayers(f.experiment, {f.base}), 0, {rewired}), common::Error);

    BaseLayer fromAbove = f.base;
    fromAbove.layer.spec.inputs[0] = controller::InputSource{controller::InputSource::Kind::LayerOutput, 0, 1, {}};
    const std::string aboveError = errorOf(f.experiment, {fromAbove});
    EXPECT_NE(aboveError.find("input 0 is wired to output 0 of layer 1, but layer 0 of L1 takes external input 0"),
              std::string::npos)
        << aboveError;

    // The conditional slot fed by L3 (the layer as L1-L2-L3 wires it, SPEC A5) is the conditional L1 takes.
    BaseLayer fromL3 = f.base;
    ASSERT_EQ(fromL3.layer.spec.inputs[2],
              (controller::InputSource{controller::InputSource::Kind::External, 8, 0, {}}));
    fromL3.layer.spec.inputs[2] = controller::InputSource{controller::InputSource::Kind::LayerOutput, 0, 2, {}};
    EXPECT_EQ(errorOf(f.experiment, {fromL3}), "no error");
    BaseLayer feedback = f.base;
    feedback.layer.spec.inputs[2] = controller::InputSource{controller::InputSource::Kind::External, 7, 0, {}};
    EXPECT_NE(errorOf(f.experiment, {feedback})
                  .find("input 2 is wired to external input 7, but layer 0 of L1 takes "
                        "external input 8 there"),
              std::string::npos);

    BaseLayer twice = f.base;
    twice.source = "again.json";
    EXPECT_EQ(errorOf(f.experiment, {f.base, twice}),
              "--base-layers again.json: layer 'phototaxis': given twice (also in photo.json)");

    BaseLayer bad = f.base;
    bad.layer.genome.synapses.pop_back();
    const std::string genomeError = errorOf(f.experiment, {bad});
    EXPECT_EQ(genomeError.rfind("--base-layers photo.json: layer 'phototaxis': ", 0), 0u) << genomeError;
    EXPECT_NE(genomeError.find("expected"), std::string::npos) << genomeError;
    EXPECT_THROW(withBaseLayers(f.experiment, {bad}), common::Error);
}

TEST(BaseLayers, TheRunStartsFromTheDrawnPopulationWithTheLayerSwappedIn)
{
    Fixture f;
    const ExperimentConfig recorded = withBaseLayers(f.experiment, {f.base});
    const RunState plain = startRun(recorded, 0);
    const std::vector<controller::ControllerGenome> drawn = initialPopulation(recorded, planStage(recorded, 0), plain);
    const RunState state = startRunWithBaseLayers(recorded, 0, {f.base});
    EXPECT_EQ(state.seed, plain.seed);
    ASSERT_EQ(state.population.size(), drawn.size());
    ASSERT_EQ(state.population.size(), 6u);
    for (std::size_t g = 0; g < drawn.size(); ++g) {
        EXPECT_EQ(state.population[g].layers.front(), f.base.layer.genome) << g;
        EXPECT_FALSE(drawn[g].layers.front() == f.base.layer.genome) << g;  // run 0 drew other genes
        for (std::size_t k = 1; k < drawn[g].layers.size(); ++k)
            EXPECT_EQ(state.population[g].layers[k], drawn[g].layers[k]);
    }
    // Without base layers it is startRun itself (the population is drawn by the run loop).
    EXPECT_EQ(startRunWithBaseLayers(recorded, 0, {}).population, plain.population);
}

TEST(BaseLayers, JsonRoundTripsThroughTheManifest)
{
    // The manifest is the one reader of the list (its errors: tests/storage/manifest_test.cpp).
    Fixture f;
    const nlohmann::json json = toJson(std::vector<BaseLayer>{f.base});
    ASSERT_TRUE(json.is_array());
    EXPECT_EQ(json[0]["source"], "photo.json");
    Manifest manifest;
    manifest.experiment = toJson(f.experiment);
    manifest.baseLayers = {f.base};
    manifest.commandLine = {"evolve"};
    const std::vector<BaseLayer> back = manifestFromJson(toJson(manifest), "manifest.json").baseLayers;
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].source, "photo.json");
    EXPECT_EQ(back[0].layer.spec, f.base.layer.spec);
    EXPECT_EQ(back[0].layer.genome, f.base.layer.genome);
    EXPECT_EQ(back[0].layer.provenance, f.base.layer.provenance);
}

TEST(BaseLayers, LoadNamesTheFlagAndTheFile)
{
    const fs::path dir = fs::temp_directory_path() / ("le-base-layers-test-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    Fixture f;
    const std::string path = (dir / "photo.json").string();
    saveLayer(path, f.base.layer);
    const std::vector<BaseLayer> loaded = loadBaseLayers({path});
    ASSERT_EQ(loaded.size(), 1u);
    EXPECT_EQ(loaded[0].source, path);
    EXPECT_EQ(loaded[0].layer.genome, f.base.layer.genome);
    const std::string missing = (dir / "missing.json").string();
    try {
        loadBaseLayers({path, missing});
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind("--base-layers ", 0), 0u) << message;
        EXPECT_NE(message.find(missing), std::string::npos) << message;
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace storage
