// controller/layout_definition.h: a layer stack as data, by signal name (layout files, assets/layouts/*.json), and
// its compilation into the ControllerLayout the controller runs.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "controller/genome.h"
#include "controller/layered_controller.h"

namespace controller {

/// The external signals a layer may read, by name, in ExternalInput order (index = the external input's).
inline constexpr std::array<const char*, 9> kExternalSignals{
    "light.a", "light.b", "ir.left", "ir.centre", "ir.right", "contact.a", "contact.b", "feedback", "conditional"};
/// The constant-1 input, the paper's "stable": last in a layer's inputs, it gives the layer its bias.
inline constexpr const char* kBiasSignal = "stable";
/// The two wheel outputs; a layer that has them lists them first, left then right.
inline constexpr const char* kWheelLeft = "wheel.left";
inline constexpr const char* kWheelRight = "wheel.right";
/// The "format" value of a layout file.
inline constexpr const char* kLayoutFormat = "layered-evolution-layout";

/// One output unit of a layer.
struct OutputDefinition {
    enum class Kind {
        WheelLeft,
        WheelRight,
        Gate,
        Signal
    };
    Kind kind = Kind::Signal;
    std::string signal;             ///< Signal: its name; lower layers read it as "LAYER.SIGNAL"
    std::vector<std::string> over;  ///< Gate: the lower layers with wheels it subsumes (all of them)
    double threshold = 0.5;         ///< Gate: the layer drives while this output is above it ([P] 0.5, SPEC A25)

    bool operator==(const OutputDefinition&) const = default;
};

/// One layer of a stack.
struct LayerDefinition {
    std::string name;  ///< what frozen lists, lesions, inherit and layer files name
    std::vector<std::string>
        inputs;  ///< signal names: kExternalSignals, "LAYER.SIGNAL" of a higher layer, kBiasSignal last
    int hidden = 0;
    std::vector<OutputDefinition> outputs;
    SynapseKind synapses = SynapseKind::Fixed;

    bool operator==(const LayerDefinition&) const = default;
};

/// A connection layer the merging experiment may evolve, from a higher layer's units into a lower layer's.
struct ConnectionDefinition {
    std::string from;
    std::string to;

    bool operator==(const ConnectionDefinition&) const = default;
};

/// A whole stack: layers in subsumption order, lowest first.
struct LayoutDefinition {
    std::string name;
    std::string description;
    std::vector<LayerDefinition> layers;
    std::vector<ConnectionDefinition> connections;

    bool operator==(const LayoutDefinition&) const = default;
};

/// The ControllerLayout a definition stands for: inputs in file order (the bias last), the subsumption gates highest
/// layer first, the lowest layer with wheels the default driver. Throws common::Error naming the layer and field
/// ("layer 'phototaxis' input 2: 'learning.x': layer 'learning' has no signal 'x' (signals: target)") for unknown
/// signals, a layer reading its own or a lower layer's output (the chain of command is one-way, so no cycle), signals
/// no lower layer reads, wheels that can never drive, gates that do not subsume every lower wheel layer, connections
/// that do not go down the stack, and shapes beyond kMaxUnits. `reading`: how every input that reads a higher layer's
/// signal reads it (binary: through kBinaryReadingThreshold, InputSource::threshold), the experiment's
/// layoutOptions.conditionalReading; a layout file does not say, so one file serves both readings.
ControllerLayout compileLayout(const LayoutDefinition& definition,
                               ConditionalReading reading = ConditionalReading::Raw);

/// Strict parse of a layout file's JSON text (format, version, name, description, layers, connections) with the
/// project's one strict reader (strictjson); errors name SOURCE and the key path ("FILE: layers[1].outputs[2].gate:
/// expected a list, got 3"), or the layer and field compileLayout names. Compiles it, so a returned definition is
/// valid. `inlined`: a stage's layout inside an experiment file, where "format" and "version" may be left out;
/// `path`: where the layout stands in SOURCE ("stages[0].layout"), the start of every key path.
LayoutDefinition parseLayoutDefinition(const std::string& text, const std::string& source, bool inlined = false,
                                       const std::string& path = "");
/// The JSON text parseLayoutDefinition reads (compact; storage's writers indent it).
std::string layoutDefinitionText(const LayoutDefinition& definition);

/// The layouts compiled into the binary from assets/layouts/*.json (the paper's five and the project's), by name.
std::vector<std::string> embeddedLayoutNames();
/// True if `name` is one of embeddedLayoutNames().
bool isEmbeddedLayout(const std::string& name);
/// An embedded layout's definition; throws common::Error listing the names if there is none.
const LayoutDefinition& embeddedLayout(const std::string& name);

}  // namespace controller
