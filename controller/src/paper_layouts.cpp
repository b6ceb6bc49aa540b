// controller/src/paper_layouts.cpp: the paper's four controllers, loaded from their layout files (assets/layouts/)
// with the SPEC's layout options applied.
#include "controller/paper_layouts.h"

#include <algorithm>

#include "common/error.h"
#include "controller/layout_definition.h"

namespace controller {

namespace {

/// SPEC A2, A3, A4 and E1's switches, applied by layer name to an embedded layout before it is compiled.
LayoutDefinition withOptions(LayoutDefinition definition, const PaperLayoutOptions& options)
{
    for (LayerDefinition& layer : definition.layers) {
        if (layer.name == kAvoidanceLayer) {
            layer.hidden = options.l2Hidden;  // A3
            const bool hasBias = !layer.inputs.empty() && layer.inputs.back() == kBiasSignal;
            if (hasBias && !options.l2Bias) layer.inputs.pop_back();  // A2
            if (!hasBias && options.l2Bias) layer.inputs.push_back(kBiasSignal);
        } else if (layer.name == kLearningLayer) {
            layer.synapses = options.l3Kind;  // A4
        } else if (layer.name == kMonoLayer) {
            layer.synapses = options.monoKind;  // E1
        }
    }
    return definition;
}

}  // namespace

ControllerLayout embeddedLayoutWithOptions(const std::string& name, const PaperLayoutOptions& options)
{
    // A7: Mono-9 with the conditional input in the feedback slot is its own file.
    const std::string file = name == kMonoLayout && options.monoConditionalInFeedbackSlot ? "mono-conditional" : name;
    return compileLayout(withOptions(embeddedLayout(file), options), options.conditionalReading);
}

ControllerLayout monoLayout(const PaperLayoutOptions& options)
{
    return embeddedLayoutWithOptions(kMonoLayout, options);
}
ControllerLayout l1Layout(const PaperLayoutOptions& options) { return embeddedLayoutWithOptions(kL1Layout, options); }
ControllerLayout l1l2Layout(const PaperLayoutOptions& options)
{
    return embeddedLayoutWithOptions(kL1L2Layout, options);
}
ControllerLayout l1l2l3Layout(const PaperLayoutOptions& options)
{
    return embeddedLayoutWithOptions(kL1L2L3Layout, options);
}

ControllerLayout paperLayout(const std::string& name, const PaperLayoutOptions& options)
{
    if (std::find(kPaperLayoutNames.begin(), kPaperLayoutNames.end(), name) == kPaperLayoutNames.end()) {
        std::string names;
        for (const char* known : kPaperLayoutNames) names += (names.empty() ? "" : ", ") + std::string(known);
        throw common::Error("controller layout '" + name + "': expected one of " + names);
    }
    return embeddedLayoutWithOptions(name, options);
}

std::vector<std::string> paperLayoutNames() { return {kPaperLayoutNames.begin(), kPaperLayoutNames.end()}; }

}  // namespace controller
