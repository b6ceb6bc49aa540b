// tests/controller/layout_definition_test.cpp: layout files by signal name, their compilation and validation, and
// the embedded paper layouts against the C++ that built them before they were files.
#include "controller/layout_definition.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "common/error.h"
#include "controller/paper_layouts.h"

namespace controller {
namespace {

using nlohmann::json;

// The paper layouts as controller/src/paper_layouts.cpp built them in C++ before they became files (commit 5e9b98f):
// the files must compile to exactly these, for every option, so every result stays bit for bit.
namespace legacy {

InputSource external(int index) { return InputSource{InputSource::Kind::External, index, 0, {}}; }

LayerSpec phototaxisLayer()
{
    return LayerSpec{kPhototaxisLayer,
                     LayerShape{3, 3, 2, SynapseKind::Fixed, true},
                     {external(kLightA), external(kLightB), external(kConditional)}};
}

LayerSpec avoidanceLayer(const PaperLayoutOptions& options)
{
    return LayerSpec{kAvoidanceLayer,
                     LayerShape{3, options.l2Hidden, 3, SynapseKind::Fixed, options.l2Bias},
                     {external(kIrLeft), external(kIrCentre), external(kIrRight)}};
}

ControllerLayout monoLayout(const PaperLayoutOptions& options)
{
    ControllerLayout layout;
    layout.externalInputs = kExternalInputCount;
    const int slot7 = options.monoConditionalInFeedbackSlot ? kConditional : kFeedback;
    layout.layers.push_back(LayerSpec{kMonoLayer,
                                      LayerShape{8, 6, 2, options.monoKind, true},
                                      {external(kLightA), external(kLightB), external(kIrLeft), external(kIrCentre),
                                       external(kIrRight), external(kContactA), external(kContactB), external(slot7)}});
    return layout;
}

ControllerLayout l1Layout()
{
    ControllerLayout layout;
    layout.externalInputs = kExternalInputCount;
    layout.layers.push_back(phototaxisLayer());
    return layout;
}

ControllerLayout l1l2Layout(const PaperLayoutOptions& options)
{
    ControllerLayout layout = legacy::l1Layout();
    layout.layers.push_back(avoidanceLayer(options));
    layout.subsumptions.push_back(Subsumption{1, 2, 0.5});
    layout.connectionPairs = {{1, 0}};
    return layout;
}

ControllerLayout l1l2l3Layout(const PaperLayoutOptions& options)
{
    ControllerLayout layout = legacy::l1l2Layout(options);
    layout.layers[0].inputs[2] = InputSource{InputSource::Kind::LayerOutput, 0, 2, {}};
    layout.layers.push_back(LayerSpec{kLearningLayer,
                                      LayerShape{3, 2, 1, options.l3Kind, true},
                                      {external(kFeedback), external(kContactA), external(kContactB)}});
    layout.connectionPairs = {{2, 1}, {1, 0}};
    return layout;
}

}  // namespace legacy

std::vector<PaperLayoutOptions> everyOption()
{
    std::vector<PaperLayoutOptions> all;
    for (bool conditional : {false, true})
        for (bool bias : {true, false})
            for (int hidden : {0, 2})
                for (SynapseKind l3 : {SynapseKind::Hybrid, SynapseKind::Fixed, SynapseKind::Plastic})
                    for (SynapseKind mono : {SynapseKind::Hybrid, SynapseKind::Fixed}) {
                        PaperLayoutOptions o;
                        o.monoConditionalInFeedbackSlot = conditional;
                        o.l2Bias = bias;
                        o.l2Hidden = hidden;
                        o.l3Kind = l3;
                        o.monoKind = mono;
                        all.push_back(o);
                    }
    return all;
}

TEST(LayoutFiles, ThePaperLayoutsCompileToWhatTheCppBuiltForEveryOption)
{
    for (const PaperLayoutOptions& o : everyOption()) {
        EXPECT_EQ(monoLayout(o), legacy::monoLayout(o));
        EXPECT_EQ(l1Layout(o), legacy::l1Layout());
        EXPECT_EQ(l1l2Layout(o), legacy::l1l2Layout(o));
        EXPECT_EQ(l1l2l3Layout(o), legacy::l1l2l3Layout(o));
    }
    PaperLayoutOptions conditional;
    conditional.monoConditionalInFeedbackSlot = true;
    EXPECT_EQ(compileLayout(embeddedLayout("mono-conditional")), legacy::monoLayout(conditional));
}

TEST(LayoutFiles, EmbeddedInPaperOrderAndEveryOneRoundTrips)
{
    const std::vector<std::string> names = embeddedLayoutNames();
    ASSERT_GE(names.size(), 7U);
    EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 5),
              (std::vector<std::string>{"mono", "mono-conditional", "L1", "L1+L2", "L1+L2+L3"}));
    for (const std::string& name : names) {
        const LayoutDefinition& definition = embeddedLayout(name);
        EXPECT_EQ(definition.name, name);
        EXPECT_EQ(parseLayoutDefinition(layoutDefinitionText(definition), "round trip"), definition) << name;
    }
    EXPECT_TRUE(isEmbeddedLayout("L1+L3"));
    EXPECT_FALSE(isEmbeddedLayout("L2"));
    try {
        embeddedLayout("L2");
        FAIL();
    } catch (const common::Error& e) {
        EXPECT_NE(std::string(e.what()).find("\"L1+L2+L3\""), std::string::npos) << e.what();
    }
}

TEST(LayoutFiles, TheProjectsStacksAreWiredAsTheirFilesSay)
{
    const ControllerLayout l1l3 = compileLayout(embeddedLayout("L1+L3"));
    ASSERT_EQ(l1l3.layers.size(), 2U);
    EXPECT_EQ(l1l3.layers[0].inputs[2], (InputSource{InputSource::Kind::LayerOutput, 0, 1, {}}));
    EXPECT_TRUE(l1l3.subsumptions.empty());
    EXPECT_EQ(l1l3.motorLayer, 0);

    const ControllerLayout four = compileLayout(embeddedLayout("L1+L2+L3+L4"));
    ASSERT_EQ(four.layers.size(), 4U);
    EXPECT_EQ(four.layers[3].name, "escape");
    EXPECT_EQ(four.layers[3].shape, (LayerShape{3, 2, 3, SynapseKind::Hybrid, true}));
    // The highest gate first: escape subsumes avoidance, which subsumes phototaxis.
    EXPECT_EQ(four.subsumptions, (std::vector<Subsumption>{{3, 2, 0.5}, {1, 2, 0.5}}));
    EXPECT_EQ(four.layers[0].inputs[2], (InputSource{InputSource::Kind::LayerOutput, 0, 2, {}}));
}

/// A small valid stack to break one field at a time.
json stack()
{
    return json::parse(R"({
      "format": "layered-evolution-layout", "version": 1, "name": "test",
      "layers": [
        {"name": "low", "inputs": ["light.a", "light.b", "high.s", "stable"], "hidden": 0,
         "outputs": ["wheel.left", "wheel.right"], "synapses": "fixed"},
        {"name": "high", "inputs": ["feedback", "stable"], "hidden": 1, "outputs": ["s"], "synapses": "plastic"}
      ]})");
}

std::string errorOf(const json& document)
{
    try {
        parseLayoutDefinition(document.dump(), "F.json");
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

void expectError(const json& document, const std::string& part)
{
    const std::string message = errorOf(document);
    EXPECT_NE(message.find(part), std::string::npos) << "expected '" << part << "' in: " << message;
    EXPECT_EQ(message.rfind("F.json: ", 0), 0U) << message;
}

TEST(LayoutFiles, AValidStackCompiles)
{
    EXPECT_EQ(errorOf(stack()), "");
    const ControllerLayout layout = compileLayout(parseLayoutDefinition(stack().dump(), "F.json"));
    EXPECT_EQ(layout.layers[0].shape, (LayerShape{3, 0, 2, SynapseKind::Fixed, true}));
    EXPECT_EQ(layout.layers[1].shape, (LayerShape{1, 1, 1, SynapseKind::Plastic, true}));
}

TEST(LayoutFiles, ValidationNamesTheLayerAndField)
{
    json d = stack();
    d["layers"][0]["inputs"][0] = "light.c";
    expectError(d, "layer 'low' input 0: 'light.c': unknown signal");

    d = stack();
    d["layers"][1]["inputs"] = {"low.x", "stable"};
    d["layers"][0]["inputs"] = {"light.a", "high.s"};
    expectError(d, "layer 'high' input 0: 'low.x': reads lower layer 'low'; the chain of command is one-way");

    d = stack();
    d["layers"][1]["inputs"] = {"high.s", "stable"};
    expectError(d, "layer 'high' input 0: 'high.s': the layer reads its own output (a cycle)");

    d = stack();
    d["layers"][0]["inputs"] = {"light.a", "high.t"};
    expectError(d, "layer 'low' input 1: 'high.t': layer 'high' has no signal 't' (signals: s)");

    d = stack();
    d["layers"][0]["inputs"] = {"light.a", "stable"};
    expectError(d, "layer 'high' output 0: signal 's' is read by no layer");

    d = stack();
    d["layers"][0]["inputs"] = {"stable", "light.a", "high.s"};
    expectError(d, "layer 'low' input 0: 'stable' (the bias) is the last input");

    d = stack();
    d["layers"][0]["inputs"] = {"light.a", "light.a", "high.s"};
    expectError(d, "layer 'low' input 1: 'light.a' is read twice");

    d = stack();
    d["layers"][1]["outputs"] = {"s", "wheel.left", "wheel.right"};
    expectError(d, "layer 'high' output 1: the wheels are a layer's first two outputs");

    d = stack();
    d["layers"][1]["outputs"] = {"wheel.left", "wheel.right", "s"};
    expectError(d, "layer 'high': its wheels can never drive");

    d = stack();
    d["layers"][1]["outputs"] = {"wheel.left", "wheel.right", "s", json{{"gate", {"high"}}}};
    expectError(d, "layer 'high' output 3 (gate).over: 'high' is not a lower layer");

    d = stack();
    d["layers"][1]["outputs"] = {"s", json{{"gate", {"low"}}}};
    expectError(d, "layer 'high' output 1 (gate): a gate hands the wheels to its layer");

    d = stack();
    d["layers"][1]["outputs"] = {"wheel.left", "wheel.right", "s", json{{"gate", {"low"}}, {"threshold", 1.5}}};
    expectError(d, "(gate).threshold: expected a number in (-1, 1)");

    d = stack();
    d["layers"][0]["outputs"] = {"x"};
    d["layers"][0]["inputs"] = {"light.a", "high.s"};
    expectError(d, "no layer drives the wheels");

    d = stack();
    d["layers"][1]["name"] = "low";
    expectError(d, "layers[1].name: a second layer named 'low'");

    d = stack();
    d["layers"][1]["name"] = "ir";
    expectError(d, "layers[1].name: 'ir' is a signal's name");

    d = stack();
    d["layers"][1]["hidden"] = 65;
    expectError(d, "layers[1].hidden: expected an integer in 0..64, got 65");

    d = stack();
    d["connections"] = {{{"from", "low"}, {"to", "high"}}};
    expectError(d, "connections[0]: 'low' to 'high': a connection layer goes from a higher layer to a lower one");

    d = stack();
    d["layers"][0]["synapses"] = "elastic";
    expectError(d, "layers[0].synapses:");

    d = stack();
    d["layers"][0]["bias"] = true;
    expectError(d, "layers[0].bias: unknown key");

    d = stack();
    d["format"] = "layered-evolution-layer";
    expectError(d, "format: expected \"layered-evolution-layout\"");

    d = stack();
    d["layers"] = json::array();
    expectError(d, "layers: expected at least one layer");
}

TEST(LayoutFiles, ReadByTheOneStrictReaderWithFullKeyPaths)
{
    // A key given twice is refused (JSON libraries keep one of the two silently).
    const std::string text = stack().dump();
    const std::string twice = "{\"name\": \"again\", " + text.substr(1);
    try {
        parseLayoutDefinition(twice, "F.json");
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()), "F.json: name: key given twice; expected each key once");
    }
    // What was got is named, and an inline layout's paths start where it stands in its file.
    json d = stack();
    d["layers"][1]["outputs"] = 3;
    expectError(d, "F.json: layers[1].outputs: expected a list, got 3");
    d = stack();
    d["layers"][0]["inputs"][1] = 7;
    expectError(d, "F.json: layers[0].inputs[1]: expected a string, got 7");
    d = stack();
    d.erase("format");
    d.erase("version");
    d["layers"][1]["hidden"] = "two";
    try {
        parseLayoutDefinition(d.dump(), "own.json", /*inlined=*/true, "stages[2].layout");
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "own.json: stages[2].layout.layers[1].hidden: expected an integer in 0..64, got \"two\"");
    }
}

TEST(LayoutFiles, AGateSubsumesEveryLowerWheelLayer)
{
    json d = json::parse(R"({
      "format": "layered-evolution-layout", "version": 1, "name": "three",
      "layers": [
        {"name": "a", "inputs": ["light.a", "stable"], "hidden": 0, "outputs": ["wheel.left", "wheel.right"],
         "synapses": "fixed"},
        {"name": "b", "inputs": ["ir.left", "stable"], "hidden": 0,
         "outputs": ["wheel.left", "wheel.right", {"gate": ["a"]}], "synapses": "fixed"},
        {"name": "c", "inputs": ["ir.right", "stable"], "hidden": 0,
         "outputs": ["wheel.left", "wheel.right", {"gate": ["b"]}], "synapses": "fixed"}
      ]})");
    expectError(d,
                "layer 'c' output 2 (gate).over: b; the switch hands the wheels over whichever lower layer would "
                "drive, so a gate subsumes every lower layer with wheels: expected a, b");
    d["layers"][2]["outputs"][2]["gate"] = {"b", "a"};
    EXPECT_EQ(errorOf(d), "");
}

}  // namespace
}  // namespace controller
