// controller/src/layout_definition.cpp: layout files by signal name, read with strictjson (the reader every file
// format uses), compiled into ControllerLayout.
#include "controller/layout_definition.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "common/error.h"
#include "controller/paper_layouts.h"
#include "embedded_layouts.h"
#include "strictjson/reader.h"

namespace controller {

namespace {

using strictjson::json;

/// Bounds checked before anything is sized from a file (compileLayout is finer): more layers or inputs than any
/// stack can use.
constexpr std::size_t kMaxLayers = 64;
constexpr std::size_t kMaxLayerInputs = 1000;

std::string quoted(const std::string& text) { return "'" + text + "'"; }

std::string joined(const std::vector<std::string>& items)
{
    std::string text;
    for (const std::string& item : items) text += (text.empty() ? "" : ", ") + item;
    return text.empty() ? "none" : text;
}

int externalIndex(const std::string& signal)
{
    for (std::size_t i = 0; i < kExternalSignals.size(); ++i)
        if (signal == kExternalSignals[i]) return static_cast<int>(i);
    return -1;
}

/// Layer and signal names: a safe set, so they can stand in file names, CSV columns and "LAYER.SIGNAL".
bool isSafeName(const std::string& name)
{
    if (name.empty() || name.size() > 64) return false;
    return std::all_of(name.begin(), name.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
}

bool hasWheels(const LayerDefinition& layer)
{
    return std::any_of(layer.outputs.begin(), layer.outputs.end(),
                       [](const OutputDefinition& o) { return o.kind == OutputDefinition::Kind::WheelLeft; });
}

std::vector<std::string> signalsOf(const LayerDefinition& layer)
{
    std::vector<std::string> signals;
    for (const OutputDefinition& o : layer.outputs)
        if (o.kind == OutputDefinition::Kind::Signal) signals.push_back(o.signal);
    return signals;
}

}  // namespace

ControllerLayout compileLayout(const LayoutDefinition& definition, ConditionalReading reading)
{
    const auto& layers = definition.layers;
    const int count = static_cast<int>(layers.size());
    if (count == 0) throw common::Error("layers: expected at least one layer");
    std::map<std::string, int> indexOf;
    for (int i = 0; i < count; ++i) {
        const std::string& name = layers[static_cast<std::size_t>(i)].name;
        const std::string where = "layers[" + std::to_string(i) + "].name";
        if (!isSafeName(name))
            throw common::Error(where + ": " + quoted(name) + ": expected 1 to 64 letters, digits, '_' or '-'");
        if (externalIndex(name + ".a") >= 0 || externalIndex(name + ".left") >= 0 || name == "wheel" ||
            externalIndex(name) >= 0 || name == kBiasSignal)
            throw common::Error(where + ": " + quoted(name) + " is a signal's name; expected another name");
        if (!indexOf.emplace(name, i).second) throw common::Error(where + ": a second layer named " + quoted(name));
    }

    ControllerLayout layout;
    layout.externalInputs = kExternalInputCount;
    std::vector<std::map<std::string, int>> signalIndex(static_cast<std::size_t>(count));
    std::set<std::pair<int, int>> read;  // (layer, output) read by a lower layer
    int motorLayer = -1;
    for (int i = 0; i < count; ++i) {
        const LayerDefinition& layer = layers[static_cast<std::size_t>(i)];
        const std::string label = "layer " + quoted(layer.name);
        if (layer.outputs.empty()) throw common::Error(label + " outputs: expected at least one output");
        for (std::size_t k = 0; k < layer.outputs.size(); ++k) {
            const OutputDefinition& out = layer.outputs[k];
            const std::string where = label + " output " + std::to_string(k);
            const bool left = out.kind == OutputDefinition::Kind::WheelLeft;
            const bool right = out.kind == OutputDefinition::Kind::WheelRight;
            if ((left && k != 0) || (right && k != 1))
                throw common::Error(where + ": the wheels are a layer's first two outputs, " + std::string(kWheelLeft) +
                                    " then " + kWheelRight);
            if (k == 1 && (layer.outputs[0].kind == OutputDefinition::Kind::WheelLeft) != right)
                throw common::Error(label + " outputs: " + std::string(kWheelLeft) + " and " + kWheelRight +
                                    " come as a pair, first and second");
            if (out.kind == OutputDefinition::Kind::Signal) {
                if (!isSafeName(out.signal))
                    throw common::Error(where + ": signal " + quoted(out.signal) +
                                        ": expected 1 to 64 letters, digits, '_' or '-'");
                if (!signalIndex[static_cast<std::size_t>(i)].emplace(out.signal, static_cast<int>(k)).second)
                    throw common::Error(where + ": a second signal named " + quoted(out.signal));
            }
        }
        if (layer.outputs.size() == 1 && layer.outputs[0].kind == OutputDefinition::Kind::WheelLeft)
            throw common::Error(label + " outputs: " + std::string(kWheelLeft) + " without " + kWheelRight);
        if (motorLayer < 0 && hasWheels(layer)) motorLayer = i;
    }
    if (motorLayer < 0)
        throw common::Error("layers: no layer drives the wheels; expected one with outputs " + std::string(kWheelLeft) +
                            " and " + kWheelRight);

    for (int i = 0; i < count; ++i) {
        const LayerDefinition& layer = layers[static_cast<std::size_t>(i)];
        const std::string label = "layer " + quoted(layer.name);
        LayerSpec spec;
        spec.name = layer.name;
        spec.shape.hidden = layer.hidden;
        spec.shape.outputs = static_cast<int>(layer.outputs.size());
        spec.shape.kind = layer.synapses;
        spec.shape.bias = false;
        std::set<std::string> seen;
        for (std::size_t k = 0; k < layer.inputs.size(); ++k) {
            const std::string& signal = layer.inputs[k];
            const std::string where = label + " input " + std::to_string(k) + ": " + quoted(signal);
            if (!seen.insert(signal).second) throw common::Error(where + " is read twice");
            if (signal == kBiasSignal) {
                if (k + 1 != layer.inputs.size())
                    throw common::Error(where + " (the bias) is the last input; expected it after the others");
                spec.shape.bias = true;
                continue;
            }
            const int external = externalIndex(signal);
            if (external >= 0) {
                spec.inputs.push_back(InputSource{InputSource::Kind::External, external, 0, {}});
                continue;
            }
            const std::size_t dot = signal.find('.');
            const auto source = dot == std::string::npos ? indexOf.end() : indexOf.find(signal.substr(0, dot));
            if (source == indexOf.end()) {
                std::vector<std::string> known(kExternalSignals.begin(), kExternalSignals.end());
                known.push_back(kBiasSignal);
                throw common::Error(where + ": unknown signal; expected one of " + joined(known) +
                                    " or LAYER.SIGNAL of a higher layer");
            }
            const int from = source->second;
            if (from == i) throw common::Error(where + ": the layer reads its own output (a cycle)");
            if (from < i)
                throw common::Error(where + ": reads lower layer " +
                                    quoted(layers[static_cast<std::size_t>(from)].name) +
                                    "; the chain of command is one-way: a layer reads only higher layers' signals");
            const std::string name = signal.substr(dot + 1);
            const auto& signals = signalIndex[static_cast<std::size_t>(from)];
            const auto output = signals.find(name);
            if (output == signals.end())
                throw common::Error(where + ": layer " + quoted(source->first) + " has no signal " + quoted(name) +
                                    " (signals: " + joined(signalsOf(layers[static_cast<std::size_t>(from)])) + ")");
            InputSource input{InputSource::Kind::LayerOutput, output->second, from, {}};
            if (reading == ConditionalReading::Binary) input.threshold = kBinaryReadingThreshold;  // SPEC A5 v3
            spec.inputs.push_back(input);
            read.insert({from, output->second});
        }
        spec.shape.inputs = static_cast<int>(spec.inputs.size());
        try {
            validateShape(spec.shape);
        } catch (const common::Error& e) {
            throw common::Error(label + ": " + e.what());
        }
        layout.layers.push_back(std::move(spec));
    }

    // Gates: the highest layer's first, so a higher layer subsumes every layer below it.
    for (int i = count - 1; i >= 0; --i) {
        const LayerDefinition& layer = layers[static_cast<std::size_t>(i)];
        const std::string label = "layer " + quoted(layer.name);
        int gates = 0;
        for (std::size_t k = 0; k < layer.outputs.size(); ++k) {
            const OutputDefinition& out = layer.outputs[k];
            if (out.kind != OutputDefinition::Kind::Gate) continue;
            const std::string where = label + " output " + std::to_string(k) + " (gate)";
            if (++gates > 1) throw common::Error(where + ": a second gate; a layer has at most one");
            if (!hasWheels(layer))
                throw common::Error(where + ": a gate hands the wheels to its layer, which has no " +
                                    std::string(kWheelLeft) + " and " + kWheelRight);
            if (!std::isfinite(out.threshold) || out.threshold <= -1.0 || out.threshold >= 1.0)
                throw common::Error(where + ".threshold: expected a number in (-1, 1), the range of a tanh unit");
            std::vector<std::string> lowerWheels;
            for (int j = 0; j < i; ++j)
                if (hasWheels(layers[static_cast<std::size_t>(j)]))
                    lowerWheels.push_back(layers[static_cast<std::size_t>(j)].name);
            for (const std::string& name : out.over) {
                const auto it = indexOf.find(name);
                if (it == indexOf.end()) throw common::Error(where + ".over: no layer named " + quoted(name));
                if (it->second >= i) throw common::Error(where + ".over: " + quoted(name) + " is not a lower layer");
                if (!hasWheels(layers[static_cast<std::size_t>(it->second)]))
                    throw common::Error(where + ".over: " + quoted(name) + " has no wheels to subsume");
            }
            std::vector<std::string> over = out.over;
            std::sort(over.begin(), over.end());
            over.erase(std::unique(over.begin(), over.end()), over.end());
            std::vector<std::string> expected = lowerWheels;
            std::sort(expected.begin(), expected.end());
            if (over != expected)
                throw common::Error(where + ".over: " + joined(out.over) +
                                    "; the switch hands the wheels over whichever lower layer would drive, so a gate "
                                    "subsumes every lower layer with wheels: expected " +
                                    joined(lowerWheels));
            layout.subsumptions.push_back(Subsumption{i, static_cast<int>(k), out.threshold});
        }
        if (hasWheels(layer) && gates == 0 && i != motorLayer)
            throw common::Error(label + ": its wheels can never drive (only the lowest layer with wheels, " +
                                quoted(layers[static_cast<std::size_t>(motorLayer)].name) +
                                ", drives without a gate); expected a gate output over the lower layers with wheels");
        for (std::size_t k = 0; k < layer.outputs.size(); ++k) {
            const OutputDefinition& out = layer.outputs[k];
            if (out.kind == OutputDefinition::Kind::Signal && !read.count({i, static_cast<int>(k)}))
                throw common::Error(label + " output " + std::to_string(k) + ": signal " + quoted(out.signal) +
                                    " is read by no layer; expected a lower layer's input " + layer.name + "." +
                                    out.signal);
        }
    }
    layout.motorLayer = motorLayer;

    std::set<std::pair<int, int>> pairs;
    for (std::size_t c = 0; c < definition.connections.size(); ++c) {
        const ConnectionDefinition& connection = definition.connections[c];
        const std::string where = "connections[" + std::to_string(c) + "]";
        const auto from = indexOf.find(connection.from);
        const auto to = indexOf.find(connection.to);
        if (from == indexOf.end()) throw common::Error(where + ".from: no layer named " + quoted(connection.from));
        if (to == indexOf.end()) throw common::Error(where + ".to: no layer named " + quoted(connection.to));
        if (from->second <= to->second)
            throw common::Error(where + ": " + quoted(connection.from) + " to " + quoted(connection.to) +
                                ": a connection layer goes from a higher layer to a lower one");
        if (!pairs.insert({from->second, to->second}).second) throw common::Error(where + ": the same pair twice");
        layout.connectionPairs.push_back({from->second, to->second});
    }
    layout.validate();
    return layout;
}

namespace {

using strictjson::Object;
using strictjson::Reader;

OutputDefinition readOutput(const Reader& r, const json& j, const std::string& path)
{
    OutputDefinition out;
    if (j.is_string()) {
        const std::string name = j.get<std::string>();
        if (name == kWheelLeft)
            out.kind = OutputDefinition::Kind::WheelLeft;
        else if (name == kWheelRight)
            out.kind = OutputDefinition::Kind::WheelRight;
        else
            out.signal = name;
        return out;
    }
    if (!j.is_object())
        r.fail(path,
               "expected \"wheel.left\", \"wheel.right\", a signal's name or {\"gate\": [LAYER...]}, got " +
                   strictjson::describe(j));
    const Object o(r, j, path, {"gate", "threshold"});
    out.kind = OutputDefinition::Kind::Gate;
    const json& over = strictjson::asList(r, o.require("gate"), o.path("gate"), kMaxLayers);
    if (over.empty()) r.fail(o.path("gate"), "expected a list of the lower layers it subsumes, got []");
    out.over = strictjson::asStringList(r, over, o.path("gate"), kMaxLayers);
    strictjson::read(o, "threshold", out.threshold);
    return out;
}

LayerDefinition readLayer(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path, {"name", "inputs", "hidden", "outputs", "synapses"});
    LayerDefinition layer;
    layer.name = strictjson::asString(r, o.require("name"), o.path("name"));
    layer.inputs = strictjson::asStringList(r, o.require("inputs"), o.path("inputs"), kMaxLayerInputs);
    layer.hidden = strictjson::asInt(r, o.require("hidden"), o.path("hidden"), 0, kMaxUnits);
    const json& outputs = strictjson::asList(r, o.require("outputs"), o.path("outputs"), kMaxLayerInputs);
    for (std::size_t k = 0; k < outputs.size(); ++k)
        layer.outputs.push_back(readOutput(r, outputs[k], strictjson::item(o.path("outputs"), k)));
    const std::string synapses = strictjson::asString(r, o.require("synapses"), o.path("synapses"));
    try {
        layer.synapses = parseSynapseKind(synapses);
    } catch (const common::Error& e) {
        r.fail(o.path("synapses"), e.what());
    }
    return layer;
}

}  // namespace

LayoutDefinition parseLayoutDefinition(const std::string& text, const std::string& source, bool inlined,
                                       const std::string& path)
{
    json document = strictjson::parse(text, source);
    if (inlined && document.is_object()) {
        if (!document.contains("format")) document["format"] = kLayoutFormat;
        if (!document.contains("version")) document["version"] = 1;
    }
    const Reader r(source);
    const Object o(r, document, path, {"format", "version", "name", "description", "layers", "connections"});
    const std::string format = strictjson::asString(r, o.require("format"), o.path("format"));
    if (format != kLayoutFormat)
        r.fail(o.path("format"),
               "expected \"" + std::string(kLayoutFormat) + "\", got " + strictjson::describe(o.require("format")));
    strictjson::asInt(r, o.require("version"), o.path("version"), 1, 1);
    LayoutDefinition definition;
    definition.name = strictjson::asString(r, o.require("name"), o.path("name"));
    const bool safe = definition.name.find_first_not_of(
                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+") == std::string::npos;
    if (!safe || definition.name.empty() || definition.name.size() > 64)
        r.fail(o.path("name"),
               "expected 1 to 64 letters, digits, '_', '-' or '+', got " + strictjson::describe(o.require("name")));
    strictjson::read(o, "description", definition.description);
    const json& layers = strictjson::asList(r, o.require("layers"), o.path("layers"), kMaxLayers);
    for (std::size_t i = 0; i < layers.size(); ++i)
        definition.layers.push_back(readLayer(r, layers[i], strictjson::item(o.path("layers"), i)));
    if (const json* connections = o.find("connections")) {
        const json& list = strictjson::asList(r, *connections, o.path("connections"), kMaxLayers * kMaxLayers);
        for (std::size_t c = 0; c < list.size(); ++c) {
            const std::string where = strictjson::item(o.path("connections"), c);
            const Object pair(r, list[c], where, {"from", "to"});
            definition.connections.push_back({strictjson::asString(r, pair.require("from"), pair.path("from")),
                                              strictjson::asString(r, pair.require("to"), pair.path("to"))});
        }
    }
    // compileLayout names layers and fields in its own terms ("layer 'x' input 2"), after the key path here.
    try {
        compileLayout(definition);
    } catch (const common::Error& e) {
        r.fail(path, e.what());
    }
    return definition;
}

std::string layoutDefinitionText(const LayoutDefinition& definition)
{
    json layers = json::array();
    for (const LayerDefinition& layer : definition.layers) {
        json outputs = json::array();
        for (const OutputDefinition& out : layer.outputs) {
            switch (out.kind) {
            case OutputDefinition::Kind::WheelLeft: outputs.push_back(kWheelLeft); break;
            case OutputDefinition::Kind::WheelRight: outputs.push_back(kWheelRight); break;
            case OutputDefinition::Kind::Signal: outputs.push_back(out.signal); break;
            case OutputDefinition::Kind::Gate:
                outputs.push_back({{"gate", out.over}, {"threshold", out.threshold}});
                break;
            }
        }
        layers.push_back({{"name", layer.name},
                          {"inputs", layer.inputs},
                          {"hidden", layer.hidden},
                          {"outputs", outputs},
                          {"synapses", toString(layer.synapses)}});
    }
    json document = {{"format", kLayoutFormat}, {"version", 1}, {"name", definition.name}};
    if (!definition.description.empty()) document["description"] = definition.description;
    document["layers"] = layers;
    if (!definition.connections.empty()) {
        json connections = json::array();
        for (const ConnectionDefinition& c : definition.connections)
            connections.push_back({{"from", c.from}, {"to", c.to}});
        document["connections"] = connections;
    }
    return document.dump();
}

namespace {

struct EmbeddedTable {
    std::vector<std::string> names;
    std::vector<LayoutDefinition> definitions;
};

/// Parsed once: the texts are the binary's own, so a bad one is a build error the tests catch.
const EmbeddedTable& embeddedTable()
{
    static const EmbeddedTable table = [] {
        EmbeddedTable t;
        for (const detail::EmbeddedLayout& layout : detail::embeddedLayouts()) {
            const std::string source = "assets/layouts/" + layout.name + ".json";
            t.definitions.push_back(parseLayoutDefinition(layout.json, source));
            if (t.definitions.back().name != layout.name)
                throw common::Error(source + ": name: expected \"" + layout.name + "\", the file's name");
            t.names.push_back(layout.name);
        }
        return t;
    }();
    return table;
}

}  // namespace

std::vector<std::string> embeddedLayoutNames() { return embeddedTable().names; }

bool isEmbeddedLayout(const std::string& name)
{
    const auto& names = embeddedTable().names;
    return std::find(names.begin(), names.end(), name) != names.end();
}

const LayoutDefinition& embeddedLayout(const std::string& name)
{
    const EmbeddedTable& table = embeddedTable();
    for (std::size_t i = 0; i < table.names.size(); ++i)
        if (table.names[i] == name) return table.definitions[i];
    std::vector<std::string> quotedNames;
    for (const std::string& known : table.names) quotedNames.push_back("\"" + known + "\"");
    throw common::Error("layout \"" + name + "\": expected one of " + joined(quotedNames) +
                        ", or a layout file (\"layout\": \"FILE\")");
}

}  // namespace controller
