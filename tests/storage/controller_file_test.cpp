// tests/storage/controller_file_test.cpp: controller and layer files: bitwise round trips, readable synapses, strict errors.
#include "storage/controller_file.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "file_test_support.h"
#include "storage/json_text.h"

namespace {

using namespace storage_test;

// ---- controllers and layers ----------------------------------------------------------------------

storage::ControllerFile randomControllerFile(common::Rng& rng)
{
    storage::ControllerFile file;
    file.layout = controller::l1l2l3Layout();
    file.layoutName = controller::kL1L2L3Layout;
    file.genome = randomGenome(file.layout, rng);
    file.frozen = {controller::kPhototaxisLayer, controller::kAvoidanceLayer};
    file.plasticity = {controller::ActivityConvention::Mapped, 2.0, 0.05};
    file.experiment = storage::toJson(storage::parseExperiment(storage::presetJson("layered"), "layered"));
    file.stage = 2;
    file.task = evolution::defaultTask(evolution::TaskKind::Learning, 10);
    file.fitness = randomFinite(rng);
    for (int i = 0; i < 5; ++i) {
        file.trialSeeds.push_back(i == 0 ? std::numeric_limits<std::uint64_t>::max() : rng.nextU64());
        evolution::TrialResult t;
        t.fitness = randomFinite(rng);
        t.meanDistance = rng.uniform(0.0, 141.0);
        t.rightTouches = static_cast<int>(rng.below(20));
        t.wrongTouches = static_cast<int>(rng.below(20));
        t.collisions = static_cast<int>(rng.below(100));
        t.target = rng.bernoulli(0.5) ? sim::LightId::A : sim::LightId::B;
        file.trials.push_back(t);
    }
    return file;
}

void expectSameControllerFile(const storage::ControllerFile& a, const storage::ControllerFile& b)
{
    EXPECT_EQ(a.layout, b.layout);
    EXPECT_EQ(a.layoutName, b.layoutName);
    expectSameGenome(a.genome, b.genome);
    EXPECT_EQ(a.frozen, b.frozen);
    EXPECT_EQ(a.plasticity.activity, b.plasticity.activity);
    EXPECT_SAME(a.plasticity.weightScale, b.plasticity.weightScale);
    EXPECT_SAME(a.plasticity.initialWeightMax, b.plasticity.initialWeightMax);
    EXPECT_EQ(a.experiment, b.experiment);
    EXPECT_EQ(a.stage, b.stage);
    expectSameTask(a.task, b.task);
    EXPECT_SAME(a.fitness, b.fitness);
    EXPECT_EQ(a.trialSeeds, b.trialSeeds);
    ASSERT_EQ(a.trials.size(), b.trials.size());
    for (std::size_t i = 0; i < a.trials.size(); ++i) {
        EXPECT_SAME(a.trials[i].fitness, b.trials[i].fitness);
        EXPECT_SAME(a.trials[i].meanDistance, b.trials[i].meanDistance);
        EXPECT_EQ(a.trials[i].rightTouches, b.trials[i].rightTouches);
        EXPECT_EQ(a.trials[i].wrongTouches, b.trials[i].wrongTouches);
        EXPECT_EQ(a.trials[i].collisions, b.trials[i].collisions);
        EXPECT_EQ(a.trials[i].target, b.trials[i].target);
    }
}

TEST(ControllerJson, RandomFilesRoundTripBitwise)
{
    common::Rng rng(20260101);
    const std::string path = tempPath("controller.json");
    for (int trial = 0; trial < 20; ++trial) {
        const storage::ControllerFile file = randomControllerFile(rng);
        storage::saveController(path, file);
        const storage::ControllerFile back = storage::loadController(path);
        expectSameControllerFile(file, back);
        // Writing again gives the same bytes: the format is canonical.
        EXPECT_EQ(storage::dumpReadable(storage::toJson(back)), storage::readFile(path));
    }
    std::filesystem::remove(path);
}

TEST(ControllerJson, EveryPaperLayoutRoundTrips)
{
    common::Rng rng(7);
    for (const std::string& name : controller::paperLayoutNames()) {
        SCOPED_TRACE(name);
        const controller::ControllerLayout layout = controller::paperLayout(name);
        EXPECT_EQ(storage::layoutFromJson(json::parse(storage::toJson(layout).dump()), "layout.json"), layout);
        const controller::ControllerGenome genome = randomGenome(layout, rng);
        expectSameGenome(storage::genomeFromJson(json::parse(storage::toJson(genome).dump()), "genome.json"), genome);
    }
}

TEST(ControllerJson, SynapsesAreWrittenReadably)
{
    controller::ControllerGenome genome;
    controller::LayerGenome layer;
    layer.shape = {1, 0, 1, controller::SynapseKind::Hybrid, false};
    layer.synapses = {controller::SynapseGene{true, 1.25, -1, controller::PlasticRule::Covariance, 2}};
    genome.layers.push_back(layer);
    const json synapse = storage::toJson(genome)["layers"][0]["synapses"][0];
    EXPECT_EQ(synapse, json::parse(R"({"plastic": true, "weight": 1.25, "sign": -1, "rule": "cov", "rate": 0.7})"));
}

TEST(ControllerJson, WrongGeneCountNamesLayerAndCounts)
{
    common::Rng rng(3);
    json j = storage::toJson(randomControllerFile(rng));
    j["genome"]["layers"][1]["synapses"].erase(0);
    EXPECT_EQ(errorOf([&] { storage::controllerFromJson(j, "c.json"); }),
              "c.json: genome.layers[1]: expected 12 synapses, got 11");
}

TEST(ControllerJson, BadGenesAndMismatchesAreRefused)
{
    common::Rng rng(4);
    const json good = storage::toJson(randomControllerFile(rng));
    const auto errorWith = [&](const char* pointer, json value) {
        json j = good;
        j[json::json_pointer(pointer)] = std::move(value);
        return errorOf([&] { storage::controllerFromJson(j, "c.json"); });
    };
    EXPECT_EQ(errorWith("/genome/layers/0/synapses/3/rate", 0.5),
              "c.json: genome.layers[0].synapses[3].rate: expected one of 0, 0.3, 0.7, 1, got 0.5");
    EXPECT_EQ(errorWith("/genome/layers/0/synapses/3/weight", 2.5),
              "c.json: genome.layers[0].synapses[3].weight: expected a number in [-2, 2], got 2.5");
    EXPECT_EQ(errorWith("/genome/layers/0/synapses/3/sign", 0),
              "c.json: genome.layers[0].synapses[3].sign: expected -1 or 1, got 0");
    EXPECT_EQ(
        errorWith("/genome/layers/0/synapses/3/rule", "oja"),
        "c.json: genome.layers[0].synapses[3].rule: expected one of \"hebb\", \"post\", \"pre\", \"cov\", got \"oja\"");
    EXPECT_NE(errorWith("/genome/layers/0/synapses/3/plastic", true).find("c.json: genome.layers[0]: synapse 3"),
              std::string::npos);
    // A file of another kind of this project is named as such; any other format as what it is.
    EXPECT_EQ(errorWith("/format", "layered-evolution-checkpoint"),
              "c.json: this is a checkpoint; expected a controller file");
    EXPECT_EQ(
        errorWith("/format", "layered-evolution-gizmo"),
        "c.json: format: expected \"layered-evolution-controller\", got \"layered-evolution-gizmo\" (not a file of "
        "this kind)");
    EXPECT_EQ(errorWith("/version", 2), "c.json: version: unsupported version 2; this build reads version 1");
    EXPECT_EQ(errorWith("/frozen/0", "learnin"), "c.json: frozen[0]: no layer named 'learnin' in the layout");
    EXPECT_EQ(errorWith("/genome/connectionLayers/0/connections",
                        json::array({{{"source", 99}, {"target", 0}, {"weight", 1}}})),
              "c.json: genome.connectionLayers[0].connections[0].source: expected an integer in 0..5, got 99");
    EXPECT_EQ(errorWith("/genome/connectionLayers/0/fromLayer", 0),
              "c.json: genome.connectionLayers[0]: the layout allows no connection layer from layer 0 to layer 1");
    EXPECT_EQ(errorWith("/layout/layers/1/shape/kind", "hybrid"),
              "c.json: genome.layers[1].shape: differs from the shape of layout layer 1 'avoidance'");
    EXPECT_EQ(errorWith("/trials", json::array()), "c.json: trials: expected 5 entries (one per trial seed), got 0");
    EXPECT_EQ(errorWith("/genome/layers/2/synapsess", json::array()),
              "c.json: genome.layers[2].synapsess: unknown key; expected one of shape, synapses");
    const std::string layoutError = errorWith("/layout/motorLayer", 7);
    EXPECT_EQ(layoutError.rfind("c.json: layout: ", 0), 0u) << layoutError;
}

TEST(ControllerJson, LoadNamesTheFileOnTruncation)
{
    common::Rng rng(5);
    const std::string path = tempPath("truncated-controller.json");
    const std::string text = storage::dumpReadable(storage::toJson(randomControllerFile(rng)));
    storage::writeFileAtomic(path, text.substr(0, text.size() / 3));
    const std::string error = errorOf([&] { storage::loadController(path); });
    EXPECT_EQ(error.rfind(path + ": not valid JSON (truncated or corrupted?) at byte ", 0), 0u) << error;
    std::filesystem::remove(path);
    EXPECT_EQ(errorOf([&] { storage::loadController(path); }), "cannot read " + path + ": No such file or directory");
}

TEST(LayerJson, RoundTripsBitwise)
{
    common::Rng rng(11);
    const controller::ControllerLayout layout = controller::l1l2l3Layout();
    const std::string path = tempPath("layer.json");
    for (const auto& spec : layout.layers) {
        storage::LayerFile file;
        file.spec = spec;
        file.genome = randomLayer(spec.shape, rng);
        file.provenance = {{"experiment", "layered"}, {"run", 3}, {"fitness", 0.5}};
        storage::saveLayer(path, file);
        const storage::LayerFile back = storage::loadLayer(path);
        EXPECT_EQ(back.spec, file.spec);
        EXPECT_EQ(back.genome, file.genome);
        for (std::size_t i = 0; i < file.genome.synapses.size(); ++i) {
            EXPECT_TRUE(sameBits(back.genome.synapses[i].weight, file.genome.synapses[i].weight));
        }
        EXPECT_EQ(back.provenance, file.provenance);
    }
    json j = json::parse(storage::readFile(path));
    j["synapses"].push_back(j["synapses"][0]);
    EXPECT_EQ(errorOf([&] { storage::layerFromJson(j, "l.json"); }), "l.json: synapses: expected 10 synapses, got 11");
    j = json::parse(storage::readFile(path));
    j["inputs"].erase(0);
    EXPECT_EQ(errorOf([&] { storage::layerFromJson(j, "l.json"); }),
              "l.json: inputs: expected 3 entries (one per shape input), got 2");
    std::filesystem::remove(path);
}

TEST(ControllerJson, EveryCommittedControllerFileLoadsWithItsRecordedExperiment)
{
    // Written when every world section held "obstacleCount" (each stage's task.obstacles now): the embedded
    // experiment reads as a recorded one, the key skipped.
    std::vector<std::filesystem::path> files;
    for (const char* root : {"assets/controllers", "docs/reproduction/data", "docs/reproduction/stacks/data",
                             "tests/fuzz/corpus/controller"}) {
        for (const auto& entry :
             std::filesystem::recursive_directory_iterator(std::filesystem::path(LE_SOURCE_DIR) / root)) {
            const std::string name = entry.path().filename().string();
            if (entry.is_regular_file() && entry.path().extension() == ".json" &&
                (name == "best.json" || name.find("-best.json") != std::string::npos ||
                 std::string(root) == "assets/controllers"))
                files.push_back(entry.path());
        }
    }
    EXPECT_GE(files.size(), 40u);
    for (const std::filesystem::path& path : files) {
        SCOPED_TRACE(path.string());
        storage::ControllerFile file;
        ASSERT_NO_THROW(file = storage::loadController(path.string()));
        ASSERT_FALSE(file.experiment.is_null());
        ExperimentConfig experiment;
        ASSERT_NO_THROW(experiment =
                            storage::recordedExperimentFromJson(file.experiment, path.string() + ": experiment"));
        EXPECT_FALSE(storage::toJson(experiment)["world"].contains("obstacleCount"));
        // Written before layoutOptions.conditionalReading (SPEC A5 v3): the raw reading, no input thresholded.
        EXPECT_EQ(experiment.layoutOptions.conditionalReading, controller::ConditionalReading::Raw);
        for (const controller::LayerSpec& spec : file.layout.layers)
            for (const controller::InputSource& in : spec.inputs) EXPECT_FALSE(in.threshold);
    }
}

TEST(ControllerJson, TheBinaryReadingIsAnInputsThresholdAndRawWritesNone)
{
    controller::PaperLayoutOptions binary;
    binary.conditionalReading = controller::ConditionalReading::Binary;
    common::Rng rng(7);
    storage::ControllerFile file = randomControllerFile(rng);
    file.layout = controller::l1l2l3Layout(binary);
    const json written = storage::toJson(file);
    EXPECT_EQ(written["layout"]["layers"][0]["inputs"][2]["threshold"], 0.5);
    EXPECT_FALSE(written["layout"]["layers"][0]["inputs"][0].contains("threshold"));
    expectSameControllerFile(file, storage::controllerFromJson(written, "c.json"));
    // Raw: the inputs as every file before the key wrote them.
    file.layout = controller::l1l2l3Layout();
    EXPECT_FALSE(storage::toJson(file)["layout"]["layers"][0]["inputs"][2].contains("threshold"));

    json bad = written;
    bad["layout"]["layers"][0]["inputs"][0]["threshold"] = 0.5;
    EXPECT_EQ(
        errorOf([&] { storage::controllerFromJson(bad, "c.json"); }),
        "c.json: layout.layers[0].inputs[0].threshold: only an input of kind \"layer\" reads through a threshold");
    bad = written;
    bad["layout"]["layers"][0]["inputs"][2]["threshold"] = 1.5;
    EXPECT_EQ(errorOf([&] { storage::controllerFromJson(bad, "c.json"); }),
              "c.json: layout.layers[0].inputs[2].threshold: expected a number in (-1, 1), the range of a tanh unit, "
              "got 1.5");
}

}  // namespace
