// controller/src/paper_layouts.cpp: the paper's four controllers as data (SPEC sections 1 and 8).
#include "controller/paper_layouts.h"

#include "common/error.h"

namespace controller {

namespace {

InputSource external(int index) { return InputSource{InputSource::Kind::External, index, 0}; }

/// L1, conditional phototaxis: light A, light B, conditional + bias / 3 / 2, fixed.
LayerSpec phototaxisLayer()
{
    return LayerSpec{kPhototaxisLayer, LayerShape{3, 3, 2, SynapseKind::Fixed, true},
                     {external(kLightA), external(kLightB), external(kConditional)}};
}

/// L2, obstacle avoidance: IR left, centre, right (+ bias, A2) / l2Hidden (A3) / 3 (wheels, subsume), fixed.
LayerSpec avoidanceLayer(const PaperLayoutOptions& options)
{
    return LayerSpec{kAvoidanceLayer, LayerShape{3, options.l2Hidden, 3, SynapseKind::Fixed, options.l2Bias},
                     {external(kIrLeft), external(kIrCentre), external(kIrRight)}};
}

/// [P] "If L2's output 3 is > 0.5, the wheels take L2's outputs" (output index 2, A25).
Subsumption avoidanceSwitch() { return Subsumption{1, 2, 0.5}; }

} // namespace

ControllerLayout monoLayout(const PaperLayoutOptions& options)
{
    ControllerLayout layout;
    layout.externalInputs = kExternalInputCount;
    const int slot7 = options.monoConditionalInFeedbackSlot ? kConditional : kFeedback;  // A7
    // 8 external inputs + the bias = the paper's nine inputs (A1); 9 * 6 + 6 * 2 = 66 synapses.
    layout.layers.push_back(LayerSpec{kMonoLayer, LayerShape{8, 6, 2, options.monoKind, true},
                                      {external(kLightA), external(kLightB), external(kIrLeft), external(kIrCentre),
                                       external(kIrRight), external(kContactA), external(kContactB),
                                       external(slot7)}});
    return layout;
}

ControllerLayout l1Layout(const PaperLayoutOptions&)
{
    ControllerLayout layout;
    layout.externalInputs = kExternalInputCount;
    layout.layers.push_back(phototaxisLayer());
    return layout;
}

ControllerLayout l1l2Layout(const PaperLayoutOptions& options)
{
    ControllerLayout layout;
    layout.externalInputs = kExternalInputCount;
    layout.layers.push_back(phototaxisLayer());
    layout.layers.push_back(avoidanceLayer(options));
    layout.subsumptions.push_back(avoidanceSwitch());
    layout.connectionPairs = {{1, 0}};
    return layout;
}

ControllerLayout l1l2l3Layout(const PaperLayoutOptions& options)
{
    ControllerLayout layout = l1l2Layout(options);
    // A5: L3's output replaces L1's external conditional input (slot 2).
    layout.layers[0].inputs[2] = InputSource{InputSource::Kind::LayerOutput, 0, 2};
    layout.layers.push_back(LayerSpec{kLearningLayer, LayerShape{3, 2, 1, options.l3Kind, true},
                                      {external(kFeedback), external(kContactA), external(kContactB)}});
    layout.connectionPairs = {{2, 1}, {1, 0}};
    return layout;
}

ControllerLayout paperLayout(const std::string& name, const PaperLayoutOptions& options)
{
    if (name == kMonoLayout) return monoLayout(options);
    if (name == kL1Layout) return l1Layout(options);
    if (name == kL1L2Layout) return l1l2Layout(options);
    if (name == kL1L2L3Layout) return l1l2l3Layout(options);
    std::string names;
    for (const char* known : kPaperLayoutNames) names += (names.empty() ? "" : ", ") + std::string(known);
    throw common::Error("controller layout '" + name + "': expected one of " + names);
}

std::vector<std::string> paperLayoutNames() { return {kPaperLayoutNames.begin(), kPaperLayoutNames.end()}; }

} // namespace controller
