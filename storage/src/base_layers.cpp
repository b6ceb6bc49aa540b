// storage/src/base_layers.cpp: ready-evolved layers replacing (and freezing) layers of the first stage.
#include "storage/base_layers.h"

#include <algorithm>
#include <sstream>

#include "common/error.h"
#include "common/rng.h"
#include "controller/paper_layouts.h"
#include "evolution/operators.h"
#include "evolution/stage_plan.h"

namespace storage {

using namespace evolution;

namespace {

std::string describeShape(const controller::LayerShape& shape)
{
    std::ostringstream text;
    text << shape.inputs << "/" << shape.hidden << "/" << shape.outputs << " " << controller::toString(shape.kind)
         << (shape.bias ? " with bias" : " without bias");
    return text.str();
}

/// "external input 3" or "output 0 of layer 1 'phototaxis'", as a layer file's `inputs` name a source.
std::string describeSource(const controller::InputSource& source, const controller::ControllerLayout& layout)
{
    if (source.kind == controller::InputSource::Kind::External) return "external input " + std::to_string(source.index);
    std::string text = "output " + std::to_string(source.index) + " of layer " + std::to_string(source.layer);
    if (source.layer >= 0 && source.layer < static_cast<int>(layout.layers.size()))
        text += " '" + layout.layers[static_cast<std::size_t>(source.layer)].name + "'";
    return text;
}

/// The conditional input: external, or computed by a higher layer (SPEC A5: L3's output replaces L1's
/// conditional slot), the only input a paper layout feeds from another layer.
bool isConditional(const controller::InputSource& source)
{
    return source.kind == controller::InputSource::Kind::LayerOutput || source.index == controller::kConditional;
}

/// The same input in both wirings: equal, or the conditional in both (a phototaxis layer written from L1-L2-L3,
/// where L3 feeds its slot 2, fits L1, where the environment does).
bool sameInput(const controller::InputSource& file, const controller::InputSource& layout)
{
    return file == layout || (isConditional(file) && isConditional(layout));
}

std::string layerNames(const controller::ControllerLayout& layout)
{
    std::string names;
    for (const controller::LayerSpec& spec : layout.layers) names += (names.empty() ? "" : ", ") + spec.name;
    return names;
}

}  // namespace

std::vector<BaseLayer> loadBaseLayers(const std::vector<std::string>& paths)
{
    std::vector<BaseLayer> layers;
    for (const std::string& path : paths) {
        try {
            layers.push_back(BaseLayer{path, loadLayer(path)});
        } catch (const common::Error& e) {
            const std::string message = e.what();
            // loadLayer's messages already name the file; add the flag so the user knows where it came from.
            throw common::Error("--base-layers " + (message.find(path) == std::string::npos ? path + ": " : "") +
                                message);
        }
    }
    return layers;
}

void checkBaseLayers(const ExperimentConfig& experiment, const std::vector<BaseLayer>& layers)
{
    if (layers.empty()) return;
    const controller::ControllerLayout layout = planStage(experiment, 0).layout;
    const std::string& controllerName = experiment.stages.front().controller;
    for (std::size_t i = 0; i < layers.size(); ++i) {
        const BaseLayer& base = layers[i];
        const std::string prefix = "--base-layers " + base.source + ": layer '" + base.layer.spec.name + "': ";
        const auto it =
            std::find_if(layout.layers.begin(), layout.layers.end(),
                         [&](const controller::LayerSpec& spec) { return spec.name == base.layer.spec.name; });
        if (it == layout.layers.end())
            throw common::Error(prefix + "no layer of that name in the first stage's controller " + controllerName +
                                " (layers: " + layerNames(layout) + ")");
        if (!(it->shape == base.layer.genome.shape) || !(it->shape == base.layer.spec.shape))
            throw common::Error(prefix + "shape " + describeShape(base.layer.genome.shape) + " does not fit " +
                                controllerName + ", which expects " + describeShape(it->shape));
        // The layer's weights were evolved for the inputs its file names: wired otherwise, it would run on other
        // sensors without a word (same shape, so nothing else would catch it).
        const std::vector<controller::InputSource>& wired = base.layer.spec.inputs;
        const std::size_t slot = static_cast<std::size_t>(it - layout.layers.begin());
        for (std::size_t k = 0; k < std::max(wired.size(), it->inputs.size()); ++k) {
            if (k < wired.size() && k < it->inputs.size() && sameInput(wired[k], it->inputs[k])) continue;
            throw common::Error(prefix + "input " + std::to_string(k) + " is wired to " +
                                (k < wired.size() ? describeSource(wired[k], layout) : "nothing") + ", but layer " +
                                std::to_string(slot) + " of " + controllerName + " takes " +
                                (k < it->inputs.size() ? describeSource(it->inputs[k], layout) : "nothing") +
                                " there (a layer file's inputs must be the wiring of the layer it replaces)");
        }
        for (std::size_t j = 0; j < i; ++j) {
            if (layers[j].layer.spec.name == base.layer.spec.name)
                throw common::Error(prefix + "given twice (also in " + layers[j].source + ")");
        }
        try {
            controller::validateGenome(base.layer.genome);
        } catch (const common::Error& e) {
            throw common::Error(prefix + e.what());
        }
    }
}

ExperimentConfig withBaseLayers(const ExperimentConfig& experiment, const std::vector<BaseLayer>& layers)
{
    checkBaseLayers(experiment, layers);
    ExperimentConfig recorded = experiment;
    std::vector<std::string>& frozen = recorded.stages.front().frozen;
    for (const BaseLayer& base : layers) {
        if (std::find(frozen.begin(), frozen.end(), base.layer.spec.name) == frozen.end())
            frozen.push_back(base.layer.spec.name);
    }
    return recorded;
}

RunState startRunWithBaseLayers(const ExperimentConfig& recorded, int run, const std::vector<BaseLayer>& layers)
{
    RunState state = startRun(recorded, run);
    if (layers.empty()) return state;
    checkBaseLayers(recorded, layers);
    // The population the run would start from, with the base layers swapped in: the layers not replaced are
    // exactly the ones a run without --base-layers draws. stepRun keeps a population it finds at generation 0.
    const StagePlan plan = planStage(recorded, 0);
    state.population = initialPopulation(recorded, plan, state);
    const controller::ControllerLayout& layout = plan.layout;
    for (controller::ControllerGenome& genome : state.population) {
        for (std::size_t k = 0; k < layout.layers.size(); ++k) {
            for (const BaseLayer& base : layers)
                if (base.layer.spec.name == layout.layers[k].name) genome.layers[k] = base.layer.genome;
        }
    }
    return state;
}

nlohmann::json toJson(const std::vector<BaseLayer>& layers)
{
    nlohmann::json json = nlohmann::json::array();
    for (const BaseLayer& base : layers) json.push_back({{"source", base.source}, {"layer", toJson(base.layer)}});
    return json;
}

}  // namespace storage
