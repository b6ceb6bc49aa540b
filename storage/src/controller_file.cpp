// storage/src/controller_file.cpp: controller and layer files, layouts and genomes as JSON.
#include "storage/controller_file.h"

#include <string>
#include <vector>

#include "common/error.h"
#include "json_reader.h"
#include "storage/atomic_file.h"
#include "storage/json_text.h"
#include "storage/user_file.h"

namespace storage {

using namespace detail;

namespace {

constexpr const char* kControllerFormat = "layered-evolution-controller";
constexpr const char* kLayerFormat = "layered-evolution-layer";

}  // namespace

json toJson(const controller::ControllerLayout& layout) { return layoutJson(layout); }

controller::ControllerLayout layoutFromJson(const json& document, const std::string& path)
{
    return readLayout(Reader(path), document, "");
}

json toJson(const controller::ControllerGenome& genome) { return genomeJson(genome); }

controller::ControllerGenome genomeFromJson(const json& document, const std::string& path)
{
    return readGenome(Reader(path), document, "");
}

json toJson(const ControllerFile& file)
{
    return {{"format", kControllerFormat},
            {"version", kControllerFormatVersion},
            {"layout", layoutJson(file.layout)},
            {"layoutName", file.layoutName},
            {"genome", genomeJson(file.genome)},
            {"frozen", file.frozen},
            {"plasticity", plasticityJson(file.plasticity)},
            {"experiment", file.experiment},
            {"stage", file.stage},
            {"task", taskJson(file.task)},
            {"fitness", finiteOrNull(file.fitness)},
            {"trialSeeds", file.trialSeeds},
            {"trials", trialsJson(file.trials)}};
}

ControllerFile controllerFromJson(const json& document, const std::string& source)
{
    const Reader r = fileReader(source, Writer::User, kControllerKind);
    const Object o(r, document, "",
                   {"format", "version", "layout", "layoutName", "genome", "frozen", "plasticity", "experiment",
                    "stage", "task", "fitness", "trialSeeds", "trials"});
    checkFormat(o, kControllerFormat, kControllerFormatVersion);
    ControllerFile file;
    file.layout = readLayout(r, o.require("layout"), "layout");
    read(o, "layoutName", file.layoutName);
    file.genome = readGenome(r, o.require("genome"), "genome");
    checkGenomeFitsLayout(r, file.genome, file.layout, "genome", true);
    read(o, "frozen", file.frozen);
    for (std::size_t i = 0; i < file.frozen.size(); ++i) {
        bool known = false;
        for (const auto& spec : file.layout.layers) known = known || spec.name == file.frozen[i];
        if (!known) r.fail(item("frozen", i), "no layer named '" + file.frozen[i] + "' in the layout");
    }
    if (const json* p = o.find("plasticity")) file.plasticity = readPlasticity(r, *p, "plasticity");
    try {
        file.plasticity.validate();
    } catch (const common::Error& e) {
        r.fail("plasticity", e.what());
    }
    // Whatever loads a controller runs it, so it must build (at most one connection layer per pair).
    try {
        controller::Controller::build(file.layout, file.genome, file.plasticity);
    } catch (const common::Error& e) {
        r.fail("genome", e.what());
    }
    if (const json* e = o.find("experiment")) file.experiment = *e;
    read(o, "stage", file.stage, 0);
    if (const json* t = o.find("task")) file.task = readTask(r, *t, "task");
    readNullable(o, "fitness", file.fitness);
    if (const json* t = o.find("trialSeeds")) file.trialSeeds = asUint64List(r, *t, "trialSeeds");
    if (const json* t = o.find("trials")) file.trials = readTrials(r, *t, "trials");
    if (file.trials.size() != file.trialSeeds.size()) {
        r.fail("trials",
               "expected " + std::to_string(file.trialSeeds.size()) + " entries (one per trial seed), got " +
                   std::to_string(file.trials.size()));
    }
    return file;
}

ControllerFile parseController(const std::string& text, const std::string& source)
{
    return controllerFromJson(parseJsonText(text, source), source);
}

ControllerFile loadController(const std::string& path)
{
    return parseController(readUserFile(path, FileKind::Controller), path);
}

void saveController(const std::string& path, const ControllerFile& file)
{
    writeFileAtomic(path, dumpReadable(toJson(file)));
}

json toJson(const LayerFile& file)
{
    return {{"format", kLayerFormat},
            {"version", kControllerFormatVersion},
            {"name", file.spec.name},
            {"shape", shapeJson(file.spec.shape)},
            {"inputs", inputsJson(file.spec.inputs)},
            {"synapses", layerGenomeJson(file.genome)["synapses"]},
            {"provenance", file.provenance}};
}

LayerFile layerFromJson(const json& document, const std::string& source)
{
    const Reader r = fileReader(source, Writer::User, kLayerKind);
    const Object o(r, document, "", {"format", "version", "name", "shape", "inputs", "synapses", "provenance"});
    checkFormat(o, kLayerFormat, kControllerFormatVersion);
    LayerFile file;
    readLayerSpecFields(o, file.spec);
    file.genome.shape = file.spec.shape;
    file.genome.synapses = readSynapses(r, o.require("synapses"), "synapses", file.genome.shape, "synapses");
    validateLayerGenome(r, file.genome, "synapses");
    if (const json* p = o.find("provenance")) file.provenance = *p;
    return file;
}

LayerFile parseLayer(const std::string& text, const std::string& source)
{
    return layerFromJson(parseJsonText(text, source), source);
}

LayerFile loadLayer(const std::string& path) { return parseLayer(readUserFile(path, FileKind::Layer), path); }

void saveLayer(const std::string& path, const LayerFile& file) { writeFileAtomic(path, dumpReadable(toJson(file))); }

}  // namespace storage
