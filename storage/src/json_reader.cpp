// storage/src/json_reader.cpp: the kinds of the project's files and the sections several file formats share.
#include "json_reader.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "storage/json_text.h"

namespace storage::detail {

using namespace evolution;

const char* toString(controller::InputSource::Kind kind)
{
    return kind == controller::InputSource::Kind::External ? "external" : "layer";
}

const char* toString(sim::LightId light) { return light == sim::LightId::A ? "A" : "B"; }

std::vector<std::uint64_t> asUint64List(const Reader& r, const json& j, const std::string& path)
{
    std::vector<std::uint64_t> out;
    const json& list = asList(r, j, path, kMaxConnections);
    out.reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(asUint64(r, list[i], item(path, i)));
    return out;
}

/// Checks the "format" and "version" keys of a self-describing file.
namespace {

// The kind of file a "format" value names; empty if none of this project's.
std::string formatKind(const std::string& format)
{
    if (format == "layered-evolution-controller") return kControllerKind;
    if (format == "layered-evolution-layer") return kLayerKind;
    if (format == "layered-evolution-checkpoint") return kCheckpointKind;
    if (format == "layered-evolution-batch") return kBatchKind;
    if (format == "evolve-manifest") return kManifestKind;
    if (format == "layered-evolution-report") return "a report's data";
    if (format == "layered-evolution-task-check") return "a task check (analyze task --write-json)";
    return "";
}

}  // namespace

Reader fileReader(std::string source, Writer writer, const char* kind)
{
    return Reader(std::move(source), writer, kind, &documentKind);
}

std::string documentKind(const json& j)
{
    if (!j.is_object()) return "";
    const auto format = j.find("format");
    if (format != j.end()) return format->is_string() ? formatKind(format->get<std::string>()) : "";
    if (j.contains("stages")) return kExperimentKind;
    if (j.contains("arenaWidth") || j.contains("robotRadius") || j.contains("irRange")) return kWorldKind;
    return "";
}

void checkFormat(const Object& o, const char* format, int version) { checkFormat(o, format, version, version); }

int checkFormat(const Object& o, const char* format, int oldest, int newest)
{
    const json& f = o.require("format");
    if (!f.is_string() || f.get_ref<const std::string&>() != format) {
        const std::string kind = f.is_string() ? formatKind(f.get<std::string>()) : "";
        if (!kind.empty() && o.path().empty())
            o.reader().fail("", "this is " + kind + "; expected " + formatKind(format));
        o.reader().fail(o.path("format"),
                        "expected \"" + std::string(format) + "\", got " + describe(f) + " (not a file of this kind)");
    }
    const int got = asInt(o.reader(), o.require("version"), o.path("version"));
    if (got < oldest || got > newest) {
        const std::string versions = oldest == newest
            ? "version " + std::to_string(newest)
            : "versions " + std::to_string(oldest) + " to " + std::to_string(newest);
        o.reader().fail(o.path("version"),
                        "unsupported version " + std::to_string(got) + "; this build reads " + versions);
    }
    return got;
}

json worldJson(const sim::WorldConfig& w)
{
    return {{"arenaWidth", w.arenaWidth},
            {"arenaHeight", w.arenaHeight},
            {"robotRadius", w.robotRadius},
            {"wheelBase", w.wheelBase},
            {"maxWheelSpeed", w.maxWheelSpeed},
            {"controlPeriod", w.controlPeriod},
            {"physicsSubsteps", w.physicsSubsteps},
            {"velocityIterations", w.velocityIterations},
            {"positionIterations", w.positionIterations},
            {"continuousPhysics", w.continuousPhysics},
            {"collisionMode", toString(w.collisionMode)},
            {"haltSteps", w.haltSteps},
            {"obstacleMinSide", w.obstacleMinSide},
            {"obstacleMaxSide", w.obstacleMaxSide},
            {"placementAttempts", w.placementAttempts},
            {"irRange", w.irRange},
            {"irAngle", w.irAngle},
            {"lightFalloff", w.lightFalloff},
            {"lightSensorOffsetDeg", w.lightSensorOffsetDeg},
            {"lightOcclusion", w.lightOcclusion},
            {"lightClearance", w.lightClearance},
            {"lightSeparation", w.lightSeparation},
            {"robotClearance", w.robotClearance},
            {"robotLightDistance", w.robotLightDistance},
            {"relocationDistance", w.relocationDistance},
            {"touchMargin", w.touchMargin},
            {"sensorNoise", w.sensorNoise},
            {"motorNoise", w.motorNoise}};
}

sim::WorldConfig readWorld(const Reader& r, const json& j, const std::string& path, const sim::WorldConfig& base)
{
    // The retired key: refused in a user's file; in one this tool wrote, skipped (its value was always replaced).
    json withoutObstacleCount;
    const json* world = &j;
    if (j.is_object() && j.contains(kObstacleCountKey)) {
        if (r.writer() != Writer::Tool) r.fail(child(path, kObstacleCountKey), kObstacleCountRefused);
        withoutObstacleCount = j;
        withoutObstacleCount.erase(kObstacleCountKey);
        world = &withoutObstacleCount;
    }
    const Object o(r, *world, path,
                   {"arenaWidth",
                    "arenaHeight",
                    "robotRadius",
                    "wheelBase",
                    "maxWheelSpeed",
                    "controlPeriod",
                    "physicsSubsteps",
                    "velocityIterations",
                    "positionIterations",
                    "continuousPhysics",
                    "collisionMode",
                    "haltSteps",
                    "obstacleMinSide",
                    "obstacleMaxSide",
                    "placementAttempts",
                    "irRange",
                    "irAngle",
                    "lightFalloff",
                    "lightSensorOffsetDeg",
                    "lightOcclusion",
                    "lightClearance",
                    "lightSeparation",
                    "robotClearance",
                    "robotLightDistance",
                    "relocationDistance",
                    "touchMargin",
                    "sensorNoise",
                    "motorNoise"});
    sim::WorldConfig w = base;  // a profile's values, which the keys given override
    read(o, "arenaWidth", w.arenaWidth);
    read(o, "arenaHeight", w.arenaHeight);
    read(o, "robotRadius", w.robotRadius);
    read(o, "wheelBase", w.wheelBase);
    read(o, "maxWheelSpeed", w.maxWheelSpeed);
    read(o, "controlPeriod", w.controlPeriod);
    read(o, "physicsSubsteps", w.physicsSubsteps);
    read(o, "velocityIterations", w.velocityIterations);
    read(o, "positionIterations", w.positionIterations);
    read(o, "continuousPhysics", w.continuousPhysics);
    readEnum(o, "collisionMode", w.collisionMode, kCollisionModes);
    read(o, "haltSteps", w.haltSteps);
    read(o, "obstacleMinSide", w.obstacleMinSide);
    read(o, "obstacleMaxSide", w.obstacleMaxSide);
    read(o, "placementAttempts", w.placementAttempts);
    read(o, "irRange", w.irRange);
    read(o, "irAngle", w.irAngle);
    read(o, "lightFalloff", w.lightFalloff);
    read(o, "lightSensorOffsetDeg", w.lightSensorOffsetDeg);
    read(o, "lightOcclusion", w.lightOcclusion);
    read(o, "lightClearance", w.lightClearance);
    read(o, "lightSeparation", w.lightSeparation);
    read(o, "robotClearance", w.robotClearance);
    read(o, "robotLightDistance", w.robotLightDistance);
    read(o, "relocationDistance", w.relocationDistance);
    read(o, "touchMargin", w.touchMargin);
    read(o, "sensorNoise", w.sensorNoise);
    read(o, "motorNoise", w.motorNoise);
    return w;
}

json plasticityJson(const controller::PlasticityConfig& p)
{
    return {
        {"activity", toString(p.activity)}, {"weightScale", p.weightScale}, {"initialWeightMax", p.initialWeightMax}};
}

controller::PlasticityConfig readPlasticity(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path, {"activity", "weightScale", "initialWeightMax"});
    controller::PlasticityConfig p;
    readEnum(o, "activity", p.activity, kActivities);
    read(o, "weightScale", p.weightScale);
    read(o, "initialWeightMax", p.initialWeightMax);
    return p;
}

json layoutOptionsJson(const controller::PaperLayoutOptions& l)
{
    return {{"monoConditionalInFeedbackSlot", l.monoConditionalInFeedbackSlot},
            {"l2Bias", l.l2Bias},
            {"l2Hidden", l.l2Hidden},
            {"l3Kind", toString(l.l3Kind)},
            {"monoKind", toString(l.monoKind)},
            {"conditionalReading", toString(l.conditionalReading)}};
}

controller::PaperLayoutOptions readLayoutOptions(const Reader& r, const json& j, const std::string& path,
                                                 const controller::PaperLayoutOptions& base)
{
    const Object o(r, j, path,
                   {"monoConditionalInFeedbackSlot", "l2Bias", "l2Hidden", "l3Kind", "monoKind", "conditionalReading"});
    controller::PaperLayoutOptions l = base;
    read(o, "monoConditionalInFeedbackSlot", l.monoConditionalInFeedbackSlot);
    read(o, "l2Bias", l.l2Bias);
    read(o, "l2Hidden", l.l2Hidden);
    readEnum(o, "l3Kind", l.l3Kind, kSynapseKinds);
    readEnum(o, "monoKind", l.monoKind, kSynapseKinds);
    readEnum(o, "conditionalReading", l.conditionalReading, kConditionalReadings);
    return l;
}

json taskJson(const TaskConfig& t)
{
    return {{"kind", toString(t.kind)},
            {"steps", t.steps},
            {"obstacles", t.obstacles},
            {"targetAProbability", t.targetAProbability}};
}

/// A missing "steps" takes the kind's default (200 PHOTO, 400 LEARN), the other keys the struct's.
TaskConfig readTask(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path, {"kind", "steps", "obstacles", "targetAProbability"});
    const TaskConfig defaults;
    TaskKind kind = defaults.kind;
    readEnum(o, "kind", kind, kTaskKinds);
    int obstacles = defaults.obstacles;
    read(o, "obstacles", obstacles);
    TaskConfig t = defaultTask(kind, obstacles);
    t.kind = kind;
    t.obstacles = obstacles;
    read(o, "steps", t.steps);
    read(o, "targetAProbability", t.targetAProbability);
    return t;
}

json shapeJson(const controller::LayerShape& s)
{
    return {{"inputs", s.inputs},
            {"hidden", s.hidden},
            {"outputs", s.outputs},
            {"kind", toString(s.kind)},
            {"bias", s.bias}};
}

controller::LayerShape readShape(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path, {"inputs", "hidden", "outputs", "kind", "bias"});
    controller::LayerShape s;
    read(o, "inputs", s.inputs);
    read(o, "hidden", s.hidden);
    read(o, "outputs", s.outputs);
    readEnum(o, "kind", s.kind, kSynapseKinds);
    read(o, "bias", s.bias);
    try {
        controller::validateShape(s);
    } catch (const common::Error& e) {
        r.fail(path, e.what());
    }
    return s;
}

json inputsJson(const std::vector<controller::InputSource>& inputs)
{
    json out = json::array();
    for (const auto& in : inputs) {
        json entry = {{"kind", toString(in.kind)}, {"index", in.index}, {"layer", in.layer}};
        // Only when set (the binary reading): files of the raw reading keep the bytes they had before the key.
        if (in.threshold) entry["threshold"] = *in.threshold;
        out.push_back(std::move(entry));
    }
    return out;
}

std::vector<controller::InputSource> readInputs(const Reader& r, const json& j, const std::string& path,
                                                const controller::LayerShape& shape)
{
    const json& list = asList(r, j, path, kMaxListEntries);
    if (list.size() != static_cast<std::size_t>(shape.inputs)) {
        r.fail(path,
               "expected " + std::to_string(shape.inputs) + " entries (one per shape input), got " +
                   std::to_string(list.size()));
    }
    std::vector<controller::InputSource> out;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const Object o(r, list[i], item(path, i), {"kind", "index", "layer", "threshold"});
        controller::InputSource in;
        readEnum(o, "kind", in.kind, kInputKinds);
        read(o, "index", in.index, 0);
        read(o, "layer", in.layer, 0);
        // Absent: the raw reading, as in every file written before the key (SPEC A5 v2).
        if (const json* t = o.find("threshold")) {
            if (in.kind != controller::InputSource::Kind::LayerOutput)
                r.fail(o.path("threshold"), "only an input of kind \"layer\" reads through a threshold");
            const double threshold = asDouble(r, *t, o.path("threshold"));
            if (!(threshold > -1.0 && threshold < 1.0))
                r.fail(o.path("threshold"),
                       "expected a number in (-1, 1), the range of a tanh unit, got " + describe(*t));
            in.threshold = threshold;
        }
        out.push_back(in);
    }
    return out;
}

/// name, shape and inputs of a layer (a layout's entry, or a layer file's top level).
void readLayerSpecFields(const Object& o, controller::LayerSpec& spec)
{
    read(o, "name", spec.name);
    spec.shape = readShape(o.reader(), o.require("shape"), o.path("shape"));
    if (const json* inputs = o.find("inputs"))
        spec.inputs = readInputs(o.reader(), *inputs, o.path("inputs"), spec.shape);
    else if (spec.shape.inputs != 0)
        o.reader().fail(o.path("inputs"), "missing key");
}

json synapseJson(const controller::SynapseGene& g)
{
    return {{"plastic", g.plastic},
            {"weight", g.weight},
            {"sign", static_cast<int>(g.sign)},
            {"rule", toString(g.rule)},
            {"rate", controller::kLearningRates[g.rateIndex & 3u]}};
}

/// Every gene field is required: a gene that silently took a default would change the controller.
controller::SynapseGene readSynapse(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path, {"plastic", "weight", "sign", "rule", "rate"});
    controller::SynapseGene g;
    g.plastic = asBool(r, o.require("plastic"), o.path("plastic"));
    g.weight = asDouble(r, o.require("weight"), o.path("weight"));
    if (g.weight < -controller::kMaxWeight || g.weight > controller::kMaxWeight) {
        r.fail(o.path("weight"), "expected a number in [-2, 2], got " + describe(o.require("weight")));
    }
    const json& sign = o.require("sign");
    if (!sign.is_number_integer() || (sign.get<std::int64_t>() != 1 && sign.get<std::int64_t>() != -1)) {
        r.fail(o.path("sign"), "expected -1 or 1, got " + describe(sign));
    }
    g.sign = static_cast<std::int8_t>(sign.get<std::int64_t>());
    g.rule = asEnum(r, o.require("rule"), o.path("rule"), kRules);
    const json& rate = o.require("rate");
    bool found = false;
    if (rate.is_number()) {
        for (std::size_t i = 0; i < controller::kLearningRates.size(); ++i) {
            if (rate.get<double>() == controller::kLearningRates[i]) {
                g.rateIndex = static_cast<std::uint8_t>(i);
                found = true;
            }
        }
    }
    if (!found) r.fail(o.path("rate"), "expected one of 0, 0.3, 0.7, 1, got " + describe(rate));
    return g;
}

json layerGenomeJson(const controller::LayerGenome& layer)
{
    json synapses = json::array();
    for (const auto& g : layer.synapses) synapses.push_back(synapseJson(g));
    return {{"shape", shapeJson(layer.shape)}, {"synapses", synapses}};
}

/// Synapses of a layer of shape `shape`; the count is checked before any gene is read.
std::vector<controller::SynapseGene> readSynapses(const Reader& r, const json& j, const std::string& path,
                                                  const controller::LayerShape& shape, const std::string& countPath)
{
    const json& list = asList(r, j, path, kMaxSynapses);
    const int expected = controller::synapseCount(shape);
    if (list.size() != static_cast<std::size_t>(expected)) {
        r.fail(countPath, "expected " + std::to_string(expected) + " synapses, got " + std::to_string(list.size()));
    }
    std::vector<controller::SynapseGene> out;
    out.reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(readSynapse(r, list[i], item(path, i)));
    return out;
}

void validateLayerGenome(const Reader& r, const controller::LayerGenome& layer, const std::string& path)
{
    try {
        controller::validateGenome(layer);
    } catch (const common::Error& e) {
        r.fail(path, e.what());
    }
}

controller::LayerGenome readLayerGenome(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path, {"shape", "synapses"});
    controller::LayerGenome layer;
    layer.shape = readShape(r, o.require("shape"), o.path("shape"));
    layer.synapses = readSynapses(r, o.require("synapses"), o.path("synapses"), layer.shape, path);
    validateLayerGenome(r, layer, path);
    return layer;
}

json genomeJson(const controller::ControllerGenome& genome)
{
    json layers = json::array();
    for (const auto& layer : genome.layers) layers.push_back(layerGenomeJson(layer));
    json connectionLayers = json::array();
    for (const auto& c : genome.connectionLayers) {
        json connections = json::array();
        for (const auto& k : c.connections) {
            connections.push_back({{"source", k.source}, {"target", k.target}, {"weight", k.weight}});
        }
        connectionLayers.push_back({{"fromLayer", c.fromLayer}, {"toLayer", c.toLayer}, {"connections", connections}});
    }
    return {{"layers", layers}, {"connectionLayers", connectionLayers}};
}

/// A genome on its own: every layer is valid, and connection end-points lie in the ranges the two layers'
/// shapes give (upper: inputs + hidden + outputs; lower: hidden + outputs, see connection_layer.h).
controller::ControllerGenome readGenome(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path, {"layers", "connectionLayers"});
    controller::ControllerGenome genome;
    const json& layers = asList(r, o.require("layers"), o.path("layers"), kMaxListEntries);
    for (std::size_t i = 0; i < layers.size(); ++i) {
        genome.layers.push_back(readLayerGenome(r, layers[i], item(o.path("layers"), i)));
    }
    const int layerCount = static_cast<int>(genome.layers.size());
    if (const json* cls = o.find("connectionLayers")) {
        const std::string listPath = o.path("connectionLayers");
        const json& list = asList(r, *cls, listPath, kMaxListEntries);
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string p = item(listPath, i);
            const Object co(r, list[i], p, {"fromLayer", "toLayer", "connections"});
            controller::ConnectionLayer c;
            c.fromLayer = asInt(r, co.require("fromLayer"), co.path("fromLayer"), 0, layerCount - 1);
            c.toLayer = asInt(r, co.require("toLayer"), co.path("toLayer"), 0, layerCount - 1);
            const auto& upper = genome.layers[static_cast<std::size_t>(c.fromLayer)].shape;
            const auto& lower = genome.layers[static_cast<std::size_t>(c.toLayer)].shape;
            const int sourceUnits = upper.inputs + upper.hidden + upper.outputs;
            const int targetUnits = lower.hidden + lower.outputs;
            const json& conns = asList(r, co.require("connections"), co.path("connections"), kMaxConnections);
            for (std::size_t k = 0; k < conns.size(); ++k) {
                const std::string cp = item(co.path("connections"), k);
                const Object ko(r, conns[k], cp, {"source", "target", "weight"});
                controller::Connection conn;
                conn.source = asInt(r, ko.require("source"), ko.path("source"), 0, sourceUnits - 1);
                conn.target = asInt(r, ko.require("target"), ko.path("target"), 0, targetUnits - 1);
                conn.weight = asDouble(r, ko.require("weight"), ko.path("weight"));
                if (conn.weight < -controller::kMaxWeight || conn.weight > controller::kMaxWeight) {
                    r.fail(ko.path("weight"), "expected a number in [-2, 2], got " + describe(ko.require("weight")));
                }
                c.connections.push_back(conn);
            }
            genome.connectionLayers.push_back(std::move(c));
        }
    }
    return genome;
}

json layoutJson(const controller::ControllerLayout& layout)
{
    json layers = json::array();
    for (const auto& spec : layout.layers) {
        layers.push_back({{"name", spec.name}, {"shape", shapeJson(spec.shape)}, {"inputs", inputsJson(spec.inputs)}});
    }
    json subsumptions = json::array();
    for (const auto& s : layout.subsumptions) {
        subsumptions.push_back({{"layer", s.layer}, {"gateOutput", s.gateOutput}, {"threshold", s.threshold}});
    }
    json pairs = json::array();
    for (const auto& [from, to] : layout.connectionPairs) pairs.push_back(json::array({from, to}));
    return {{"externalInputs", layout.externalInputs},
            {"motorLayer", layout.motorLayer},
            {"layers", layers},
            {"subsumptions", subsumptions},
            {"connectionPairs", pairs},
            {"signedExternalInputs", layout.signedExternalInputs}};
}

controller::ControllerLayout readLayout(const Reader& r, const json& j, const std::string& path)
{
    const Object o(
        r, j, path,
        {"externalInputs", "motorLayer", "layers", "subsumptions", "connectionPairs", "signedExternalInputs"});
    controller::ControllerLayout layout;
    read(o, "externalInputs", layout.externalInputs, 0, 1000);
    read(o, "motorLayer", layout.motorLayer);
    const json& layers = asList(r, o.require("layers"), o.path("layers"), kMaxListEntries);
    for (std::size_t i = 0; i < layers.size(); ++i) {
        const Object lo(r, layers[i], item(o.path("layers"), i), {"name", "shape", "inputs"});
        controller::LayerSpec spec;
        readLayerSpecFields(lo, spec);
        layout.layers.push_back(std::move(spec));
    }
    if (const json* subs = o.find("subsumptions")) {
        const json& list = asList(r, *subs, o.path("subsumptions"), kMaxListEntries);
        for (std::size_t i = 0; i < list.size(); ++i) {
            const Object so(r, list[i], item(o.path("subsumptions"), i), {"layer", "gateOutput", "threshold"});
            controller::Subsumption s;
            read(so, "layer", s.layer);
            read(so, "gateOutput", s.gateOutput);
            read(so, "threshold", s.threshold);
            layout.subsumptions.push_back(s);
        }
    }
    if (const json* pairs = o.find("connectionPairs")) {
        const json& list = asList(r, *pairs, o.path("connectionPairs"), kMaxListEntries);
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string p = item(o.path("connectionPairs"), i);
            if (!list[i].is_array() || list[i].size() != 2) r.fail(p, "expected [from, to], got " + describe(list[i]));
            layout.connectionPairs.emplace_back(asInt(r, list[i][0], item(p, 0)), asInt(r, list[i][1], item(p, 1)));
        }
    }
    if (const json* signedInputs = o.find("signedExternalInputs")) {
        const std::string p = o.path("signedExternalInputs");
        const json& list = asList(r, *signedInputs, p, kMaxListEntries);
        layout.signedExternalInputs.clear();
        for (std::size_t i = 0; i < list.size(); ++i) {
            layout.signedExternalInputs.push_back(asInt(r, list[i], item(p, i), 0, layout.externalInputs - 1));
        }
    }
    try {
        layout.validate();
    } catch (const common::Error& e) {
        r.fail(path, e.what());
    }
    return layout;
}

/// The genome has the layout's layers, shape for shape, and only the layout's connection pairs.
void checkGenomeFitsLayout(const Reader& r, const controller::ControllerGenome& genome,
                           const controller::ControllerLayout& layout, const std::string& path, bool checkPairs)
{
    if (genome.layers.size() != layout.layers.size()) {
        r.fail(child(path, "layers"),
               "expected " + std::to_string(layout.layers.size()) + " layers (the layout's), got " +
                   std::to_string(genome.layers.size()));
    }
    for (std::size_t i = 0; i < genome.layers.size(); ++i) {
        if (!(genome.layers[i].shape == layout.layers[i].shape)) {
            r.fail(item(child(path, "layers"), i) + ".shape",
                   "differs from the shape of layout layer " + std::to_string(i) + " '" + layout.layers[i].name + "'");
        }
    }
    if (!checkPairs) return;
    for (std::size_t i = 0; i < genome.connectionLayers.size(); ++i) {
        const auto& c = genome.connectionLayers[i];
        bool allowed = false;
        for (const auto& [from, to] : layout.connectionPairs)
            allowed = allowed || (from == c.fromLayer && to == c.toLayer);
        if (!allowed) {
            r.fail(item(child(path, "connectionLayers"), i),
                   "the layout allows no connection layer from layer " + std::to_string(c.fromLayer) + " to layer " +
                       std::to_string(c.toLayer));
        }
    }
}

json trialJson(const TrialResult& t)
{
    return {{"fitness", finiteOrNull(t.fitness)}, {"meanDistance", finiteOrNull(t.meanDistance)},
            {"rightTouches", t.rightTouches},     {"wrongTouches", t.wrongTouches},
            {"collisions", t.collisions},         {"target", toString(t.target)}};
}

TrialResult readTrial(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path, {"fitness", "meanDistance", "rightTouches", "wrongTouches", "collisions", "target"});
    TrialResult t;
    readNullable(o, "fitness", t.fitness);
    readNullable(o, "meanDistance", t.meanDistance);
    read(o, "rightTouches", t.rightTouches, 0);
    read(o, "wrongTouches", t.wrongTouches, 0);
    read(o, "collisions", t.collisions, 0);
    readEnum(o, "target", t.target, kLights);
    return t;
}

json trialsJson(const std::vector<TrialResult>& trials)
{
    json out = json::array();
    for (const auto& t : trials) out.push_back(trialJson(t));
    return out;
}

std::vector<TrialResult> readTrials(const Reader& r, const json& j, const std::string& path)
{
    const json& list = asList(r, j, path, kMaxConnections);
    std::vector<TrialResult> out;
    out.reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(readTrial(r, list[i], item(path, i)));
    return out;
}

}  // namespace storage::detail
