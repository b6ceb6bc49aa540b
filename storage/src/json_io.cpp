// storage/src/json_io.cpp: every file format of the project (experiments, controllers, layers,
// checkpoints), written canonically and parsed strictly: unknown keys, wrong types and bad values are
// errors naming the source, the key path and what was expected.
#include "storage/json_io.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "storage/atomic_file.h"

namespace storage {

using namespace evolution;

namespace {

using nlohmann::json;

constexpr const char* kControllerFormat = "layered-evolution-controller";
constexpr const char* kLayerFormat = "layered-evolution-layer";
constexpr const char* kCheckpointFormat = "layered-evolution-checkpoint";
constexpr const char* kBatchFormat = "layered-evolution-batch";

// Bounds checked before anything is sized from a file, so an absurd value fails with a message, not
// with an allocation failure or a run that never ends. The configs' own validate() is finer.
constexpr long long kMaxRuns = 100000;
constexpr std::size_t kMaxStages = 1000;
constexpr std::size_t kMaxListEntries = 1000;    // retests per stage, frozen or lesioned names, layers
constexpr std::size_t kMaxPopulation = 100000;   // genomes in a checkpoint
constexpr std::size_t kMaxSynapses = 64 * 65 * 2;  // more than any shape validateShape accepts can need
constexpr std::size_t kMaxConnections = 100000;  // per connection layer

/// The controller names a stage may ask for.
constexpr std::array<const char*, 5> kStageControllers{"mono", "mono-conditional", "L1", "L1+L2", "L1+L2+L3"};

// ---- reading with context ------------------------------------------------------------------------

/// The source being read (a file name, "--set ...") and the error format "SOURCE: path: what".
class Reader {
public:
    explicit Reader(std::string source) : m_source(std::move(source)) {}

    [[noreturn]] void fail(const std::string& path, const std::string& what) const
    {
        throw common::Error(m_source + ": " + (path.empty() ? "" : path + ": ") + what);
    }

    const std::string& source() const { return m_source; }

private:
    std::string m_source;
};

std::string child(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string item(const std::string& path, std::size_t index) { return path + "[" + std::to_string(index) + "]"; }

/// A short rendering of what was found, for "expected X, got Y".
std::string describe(const json& j)
{
    if (j.is_object()) return "an object";
    if (j.is_array()) return "a list";
    if (j.is_null()) return "null";
    // Only a document built in code can hold these (the parser refuses 1e999); dump() would print null.
    if (j.is_number_float() && std::isnan(j.get<double>())) return "NaN";
    if (j.is_number_float() && std::isinf(j.get<double>())) return j.get<double>() > 0 ? "infinity" : "-infinity";
    std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
    if (text.size() > 60) text = text.substr(0, 57) + "...";
    return text;
}

/// An object whose keys were checked against the allowed list on construction.
class Object {
public:
    Object(const Reader& reader, const json& j, std::string path, std::initializer_list<const char*> keys)
        : m_reader(reader), m_json(j), m_path(std::move(path))
    {
        if (!j.is_object()) m_reader.fail(m_path, "expected an object, got " + describe(j));
        for (auto it = j.begin(); it != j.end(); ++it) {
            const std::string& key = it.key();
            bool known = false;
            for (const char* k : keys) known = known || key == k;
            if (known) continue;
            std::string list;
            for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
            m_reader.fail(child(m_path, key), "unknown key; expected one of " + list);
        }
    }

    /// The value at `key`, or nullptr when absent.
    const json* find(const char* key) const
    {
        const auto it = m_json.find(key);
        return it == m_json.end() ? nullptr : &*it;
    }

    const json& require(const char* key) const
    {
        const json* value = find(key);
        if (value == nullptr) m_reader.fail(child(m_path, key), "missing key");
        return *value;
    }

    std::string path(const char* key) const { return child(m_path, key); }
    const std::string& path() const { return m_path; }
    const Reader& reader() const { return m_reader; }

private:
    const Reader& m_reader;
    const json& m_json;
    std::string m_path;
};

std::int64_t asInt64(const Reader& r, const json& j, const std::string& path, std::int64_t lo, std::int64_t hi)
{
    const std::string expected = "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
    if (j.is_number_unsigned()) {
        const auto value = j.get<std::uint64_t>();
        if (hi < 0 || value > static_cast<std::uint64_t>(hi)) r.fail(path, expected + ", got " + describe(j));
        return static_cast<std::int64_t>(value);
    }
    if (j.is_number_integer()) {
        const auto value = j.get<std::int64_t>();
        if (value < lo || value > hi) r.fail(path, expected + ", got " + describe(j));
        return value;
    }
    if (j.is_number_float()) {
        // 50.0 is accepted as 50; 1.5 and 1e300 are not.
        const double value = j.get<double>();
        if (!std::isfinite(value) || value != std::floor(value) || std::fabs(value) >= 9.0e18 ||
            value < static_cast<double>(lo) || value > static_cast<double>(hi)) {
            r.fail(path, expected + ", got " + describe(j));
        }
        return static_cast<std::int64_t>(value);
    }
    r.fail(path, expected + ", got " + describe(j));
}

int asInt(const Reader& r, const json& j, const std::string& path, int lo = std::numeric_limits<int>::min(),
          int hi = std::numeric_limits<int>::max())
{
    return static_cast<int>(asInt64(r, j, path, lo, hi));
}

std::uint64_t asUint64(const Reader& r, const json& j, const std::string& path)
{
    if (j.is_number_unsigned()) return j.get<std::uint64_t>();
    if (j.is_number_integer() && j.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(j.get<std::int64_t>());
    r.fail(path, "expected an unsigned 64-bit integer, got " + describe(j));
}

double asDouble(const Reader& r, const json& j, const std::string& path)
{
    if (!j.is_number()) r.fail(path, "expected a number, got " + describe(j));
    const double value = j.get<double>();
    if (!std::isfinite(value)) r.fail(path, "expected a finite number, got " + describe(j));
    return value;
}

/// JSON has no NaN: a non-finite result is written as null and read back as NaN.
double asNullableDouble(const Reader& r, const json& j, const std::string& path)
{
    if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!j.is_number()) r.fail(path, "expected a number or null, got " + describe(j));
    return j.get<double>();
}

json nullableJson(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

bool asBool(const Reader& r, const json& j, const std::string& path)
{
    if (!j.is_boolean()) r.fail(path, "expected true or false, got " + describe(j));
    return j.get<bool>();
}

std::string asString(const Reader& r, const json& j, const std::string& path)
{
    if (!j.is_string()) r.fail(path, "expected a string, got " + describe(j));
    return j.get<std::string>();
}

const json& asList(const Reader& r, const json& j, const std::string& path, std::size_t maxEntries)
{
    if (!j.is_array()) r.fail(path, "expected a list, got " + describe(j));
    if (j.size() > maxEntries) {
        r.fail(path, "expected at most " + std::to_string(maxEntries) + " entries, got " + std::to_string(j.size()));
    }
    return j;
}

std::vector<std::string> asStringList(const Reader& r, const json& j, const std::string& path)
{
    std::vector<std::string> out;
    const json& list = asList(r, j, path, kMaxListEntries);
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(asString(r, list[i], item(path, i)));
    return out;
}

std::vector<std::uint64_t> asUint64List(const Reader& r, const json& j, const std::string& path)
{
    std::vector<std::uint64_t> out;
    const json& list = asList(r, j, path, kMaxConnections);
    out.reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(asUint64(r, list[i], item(path, i)));
    return out;
}

// Optional fields: an absent key leaves the default in place.
void read(const Object& o, const char* key, int& out, int lo = std::numeric_limits<int>::min(),
          int hi = std::numeric_limits<int>::max())
{
    if (const json* j = o.find(key)) out = asInt(o.reader(), *j, o.path(key), lo, hi);
}
void read(const Object& o, const char* key, std::int64_t& out)
{
    if (const json* j = o.find(key)) {
        out = asInt64(o.reader(), *j, o.path(key), std::numeric_limits<std::int64_t>::min(),
                      std::numeric_limits<std::int64_t>::max());
    }
}
void read(const Object& o, const char* key, std::uint64_t& out)
{
    if (const json* j = o.find(key)) out = asUint64(o.reader(), *j, o.path(key));
}
void read(const Object& o, const char* key, double& out)
{
    if (const json* j = o.find(key)) out = asDouble(o.reader(), *j, o.path(key));
}
void readNullable(const Object& o, const char* key, double& out)
{
    if (const json* j = o.find(key)) out = asNullableDouble(o.reader(), *j, o.path(key));
}
void read(const Object& o, const char* key, bool& out)
{
    if (const json* j = o.find(key)) out = asBool(o.reader(), *j, o.path(key));
}
void read(const Object& o, const char* key, std::string& out)
{
    if (const json* j = o.find(key)) out = asString(o.reader(), *j, o.path(key));
}
void read(const Object& o, const char* key, std::vector<std::string>& out)
{
    if (const json* j = o.find(key)) out = asStringList(o.reader(), *j, o.path(key));
}

// ---- enums as strings ----------------------------------------------------------------------------

template <typename E>
struct EnumName {
    E value;
    const char* name;
};

constexpr std::array<EnumName<TaskKind>, 2> kTaskKinds{{{TaskKind::Phototaxis, "phototaxis"},
                                                        {TaskKind::Learning, "learning"}}};
constexpr std::array<EnumName<Aggregation>, 2> kAggregations{{{Aggregation::Min, "min"}, {Aggregation::Mean, "mean"}}};
constexpr std::array<EnumName<Inherit>, 3> kInherits{
    {{Inherit::None, "none"}, {Inherit::Population, "population"}, {Inherit::Best, "best"}}};
constexpr std::array<EnumName<sim::CollisionMode>, 2> kCollisionModes{
    {{sim::CollisionMode::Stop, "stop"}, {sim::CollisionMode::Slide, "slide"}}};
constexpr std::array<EnumName<controller::ActivityConvention>, 2> kActivities{
    {{controller::ActivityConvention::Raw, "raw"}, {controller::ActivityConvention::Mapped, "mapped"}}};
constexpr std::array<EnumName<controller::SynapseKind>, 3> kSynapseKinds{{{controller::SynapseKind::Fixed, "fixed"},
                                                                          {controller::SynapseKind::Plastic, "plastic"},
                                                                          {controller::SynapseKind::Hybrid, "hybrid"}}};
constexpr std::array<EnumName<controller::PlasticRule>, 4> kRules{{{controller::PlasticRule::Hebb, "hebb"},
                                                                   {controller::PlasticRule::Postsynaptic, "post"},
                                                                   {controller::PlasticRule::Presynaptic, "pre"},
                                                                   {controller::PlasticRule::Covariance, "cov"}}};
constexpr std::array<EnumName<controller::InputSource::Kind>, 2> kInputKinds{
    {{controller::InputSource::Kind::External, "external"}, {controller::InputSource::Kind::LayerOutput, "layer"}}};
constexpr std::array<EnumName<sim::LightId>, 2> kLights{{{sim::LightId::A, "A"}, {sim::LightId::B, "B"}}};

template <typename E, std::size_t N>
const char* nameOf(E value, const std::array<EnumName<E>, N>& table)
{
    for (const auto& entry : table) {
        if (entry.value == value) return entry.name;
    }
    return "?";
}

/// "\"a\" or \"b\"", or "one of \"a\", \"b\", \"c\"".
std::string quotedChoices(const char* const* names, std::size_t count)
{
    std::string out = count > 2 ? "one of " : "";
    for (std::size_t i = 0; i < count; ++i) {
        if (i > 0) out += count == 2 ? " or " : ", ";
        // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "\"" + std::string(...).
        out += '"';
        out += names[i];
        out += '"';
    }
    return out;
}

template <typename E, std::size_t N>
E asEnum(const Reader& r, const json& j, const std::string& path, const std::array<EnumName<E>, N>& table)
{
    if (j.is_string()) {
        const auto& text = j.get_ref<const std::string&>();
        for (const auto& entry : table) {
            if (text == entry.name) return entry.value;
        }
    }
    std::array<const char*, N> names{};
    for (std::size_t i = 0; i < N; ++i) names[i] = table[i].name;
    r.fail(path, "expected " + quotedChoices(names.data(), N) + ", got " + describe(j));
}

template <typename E, std::size_t N>
void readEnum(const Object& o, const char* key, E& out, const std::array<EnumName<E>, N>& table)
{
    if (const json* j = o.find(key)) out = asEnum(o.reader(), *j, o.path(key), table);
}

/// Checks the "format" and "version" keys of a self-describing file.
void checkFormat(const Object& o, const char* format, int version)
{
    const json& f = o.require("format");
    if (!f.is_string() || f.get_ref<const std::string&>() != format) {
        o.reader().fail(o.path("format"), "expected \"" + std::string(format) + "\", got " + describe(f) +
                                              " (not a file of this kind)");
    }
    const int got = asInt(o.reader(), o.require("version"), o.path("version"));
    if (got != version) {
        o.reader().fail(o.path("version"), "unsupported version " + std::to_string(got) + "; this build reads version " +
                                               std::to_string(version));
    }
}

// ---- experiments ---------------------------------------------------------------------------------

json gaJson(const GaConfig& ga)
{
    return {{"population", ga.population},     {"elites", ga.elites},
            {"trials", ga.trials},             {"aggregation", nameOf(ga.aggregation, kAggregations)},
            {"mutationRate", ga.mutationRate}, {"weightSigma", ga.weightSigma},
            {"connectionAddFactor", ga.connectionAddFactor}};
}

GaConfig readGa(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path,
                   {"population", "elites", "trials", "aggregation", "mutationRate", "weightSigma", "connectionAddFactor"});
    GaConfig ga;
    read(o, "population", ga.population);
    read(o, "elites", ga.elites);
    read(o, "trials", ga.trials);
    readEnum(o, "aggregation", ga.aggregation, kAggregations);
    read(o, "mutationRate", ga.mutationRate);
    read(o, "weightSigma", ga.weightSigma);
    read(o, "connectionAddFactor", ga.connectionAddFactor);
    return ga;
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
            {"collisionMode", nameOf(w.collisionMode, kCollisionModes)},
            {"haltSteps", w.haltSteps},
            {"obstacleCount", w.obstacleCount},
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
            {"touchMargin", w.touchMargin},
            {"sensorNoise", w.sensorNoise},
            {"motorNoise", w.motorNoise}};
}

sim::WorldConfig readWorld(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path,
                   {"arenaWidth",      "arenaHeight",       "robotRadius",       "wheelBase",
                    "maxWheelSpeed",   "controlPeriod",     "physicsSubsteps",   "velocityIterations",
                    "positionIterations", "continuousPhysics", "collisionMode",  "haltSteps",
                    "obstacleCount",   "obstacleMinSide",   "obstacleMaxSide",   "placementAttempts",
                    "irRange",         "irAngle",           "lightFalloff",      "lightSensorOffsetDeg",
                    "lightOcclusion",  "lightClearance",    "lightSeparation",   "robotClearance",
                    "robotLightDistance", "touchMargin",    "sensorNoise",       "motorNoise"});
    sim::WorldConfig w;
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
    read(o, "obstacleCount", w.obstacleCount);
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
    read(o, "touchMargin", w.touchMargin);
    read(o, "sensorNoise", w.sensorNoise);
    read(o, "motorNoise", w.motorNoise);
    return w;
}

json plasticityJson(const controller::PlasticityConfig& p)
{
    return {{"activity", nameOf(p.activity, kActivities)},
            {"weightScale", p.weightScale},
            {"initialWeightMax", p.initialWeightMax}};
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
            {"l3Kind", nameOf(l.l3Kind, kSynapseKinds)},
            {"monoKind", nameOf(l.monoKind, kSynapseKinds)}};
}

controller::PaperLayoutOptions readLayoutOptions(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path, {"monoConditionalInFeedbackSlot", "l2Bias", "l2Hidden", "l3Kind", "monoKind"});
    controller::PaperLayoutOptions l;
    read(o, "monoConditionalInFeedbackSlot", l.monoConditionalInFeedbackSlot);
    read(o, "l2Bias", l.l2Bias);
    read(o, "l2Hidden", l.l2Hidden);
    readEnum(o, "l3Kind", l.l3Kind, kSynapseKinds);
    readEnum(o, "monoKind", l.monoKind, kSynapseKinds);
    return l;
}

json taskJson(const TaskConfig& t)
{
    return {{"kind", nameOf(t.kind, kTaskKinds)},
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

json retestJson(const Retest& t)
{
    return {{"name", t.name}, {"task", taskJson(t.task)}, {"trials", t.trials}, {"lesion", t.lesion}};
}

Retest readRetest(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path, {"name", "task", "trials", "lesion"});
    Retest t;
    read(o, "name", t.name);
    if (const json* task = o.find("task")) t.task = readTask(r, *task, o.path("task"));
    read(o, "trials", t.trials);
    read(o, "lesion", t.lesion);
    return t;
}

json stageJson(const StageConfig& s)
{
    json retests = json::array();
    for (const Retest& t : s.retests) retests.push_back(retestJson(t));
    json stopRule = nullptr;
    if (s.stopRule) stopRule = {{"threshold", s.stopRule->threshold}, {"generations", s.stopRule->generations}};
    return {{"name", s.name},
            {"controller", s.controller},
            {"task", taskJson(s.task)},
            {"generations", s.generations},
            {"inherit", nameOf(s.inherit, kInherits)},
            {"frozen", s.frozen},
            {"connectionLayers", s.connectionLayers},
            {"stopRule", stopRule},
            {"retests", retests}};
}

StageConfig readStage(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path,
                   {"name", "controller", "task", "generations", "inherit", "frozen", "connectionLayers", "stopRule",
                    "retests"});
    StageConfig s;
    read(o, "name", s.name);
    read(o, "controller", s.controller);
    bool knownController = false;
    for (const char* name : kStageControllers) knownController = knownController || s.controller == name;
    if (!knownController) {
        r.fail(o.path("controller"), "expected " + quotedChoices(kStageControllers.data(), kStageControllers.size()) +
                                         ", got \"" + s.controller + "\"");
    }
    if (const json* task = o.find("task")) s.task = readTask(r, *task, o.path("task"));
    read(o, "generations", s.generations);
    readEnum(o, "inherit", s.inherit, kInherits);
    read(o, "frozen", s.frozen);
    read(o, "connectionLayers", s.connectionLayers);
    if (const json* rule = o.find("stopRule"); rule != nullptr && !rule->is_null()) {
        const Object ro(r, *rule, o.path("stopRule"), {"threshold", "generations"});
        StopRule stop;
        read(ro, "threshold", stop.threshold);
        read(ro, "generations", stop.generations);
        s.stopRule = stop;
    }
    if (const json* retests = o.find("retests")) {
        const json& list = asList(r, *retests, o.path("retests"), kMaxListEntries);
        for (std::size_t i = 0; i < list.size(); ++i) s.retests.push_back(readRetest(r, list[i], item(o.path("retests"), i)));
    }
    return s;
}

/// The parse without ExperimentConfig::validate(): what applySetting expands a document with.
ExperimentConfig readExperiment(const Reader& r, const json& j)
{
    const Object o(r, j, "",
                   {"name", "id", "paperSection", "description", "seed", "runs", "ga", "world", "plasticity",
                    "layoutOptions", "stages"});
    ExperimentConfig e;
    read(o, "name", e.name);
    read(o, "id", e.id);
    read(o, "paperSection", e.paperSection);
    read(o, "description", e.description);
    read(o, "seed", e.seed);
    read(o, "runs", e.runs, 1, static_cast<int>(kMaxRuns));
    if (const json* ga = o.find("ga")) e.ga = readGa(r, *ga, "ga");
    if (const json* world = o.find("world")) e.world = readWorld(r, *world, "world");
    if (const json* p = o.find("plasticity")) e.plasticity = readPlasticity(r, *p, "plasticity");
    if (const json* l = o.find("layoutOptions")) e.layoutOptions = readLayoutOptions(r, *l, "layoutOptions");
    const json& stages = o.require("stages");
    asList(r, stages, "stages", kMaxStages);
    if (stages.empty()) r.fail("stages", "expected at least one stage, got an empty list");
    for (std::size_t i = 0; i < stages.size(); ++i) e.stages.push_back(readStage(r, stages[i], item("stages", i)));
    return e;
}

/// nlohmann's messages start with "[json.exception.parse_error.101] "; the rest names line and column.
/// A number beyond a double's range ("1e999") is reported as out_of_range.406, not as a parse_error.
std::string parseErrorText(const json::exception& e)
{
    std::string text = e.what();
    const std::size_t close = text.find("] ");
    if (text.rfind("[json.exception", 0) == 0 && close != std::string::npos) text = text.substr(close + 2);
    return text;
}

// ---- controllers ---------------------------------------------------------------------------------

json shapeJson(const controller::LayerShape& s)
{
    return {{"inputs", s.inputs},
            {"hidden", s.hidden},
            {"outputs", s.outputs},
            {"kind", nameOf(s.kind, kSynapseKinds)},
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
        out.push_back({{"kind", nameOf(in.kind, kInputKinds)}, {"index", in.index}, {"layer", in.layer}});
    }
    return out;
}

std::vector<controller::InputSource> readInputs(const Reader& r, const json& j, const std::string& path,
                                                const controller::LayerShape& shape)
{
    const json& list = asList(r, j, path, kMaxListEntries);
    if (list.size() != static_cast<std::size_t>(shape.inputs)) {
        r.fail(path, "expected " + std::to_string(shape.inputs) + " entries (one per shape input), got " +
                         std::to_string(list.size()));
    }
    std::vector<controller::InputSource> out;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const Object o(r, list[i], item(path, i), {"kind", "index", "layer"});
        controller::InputSource in;
        readEnum(o, "kind", in.kind, kInputKinds);
        read(o, "index", in.index, 0);
        read(o, "layer", in.layer, 0);
        out.push_back(in);
    }
    return out;
}

/// name, shape and inputs of a layer (a layout's entry, or a layer file's top level).
void readLayerSpecFields(const Object& o, controller::LayerSpec& spec)
{
    read(o, "name", spec.name);
    spec.shape = readShape(o.reader(), o.require("shape"), o.path("shape"));
    if (const json* inputs = o.find("inputs")) spec.inputs = readInputs(o.reader(), *inputs, o.path("inputs"), spec.shape);
    else if (spec.shape.inputs != 0) o.reader().fail(o.path("inputs"), "missing key");
}

json synapseJson(const controller::SynapseGene& g)
{
    return {{"plastic", g.plastic},
            {"weight", g.weight},
            {"sign", static_cast<int>(g.sign)},
            {"rule", nameOf(g.rule, kRules)},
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
    const Object o(r, j, path,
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
        r.fail(child(path, "layers"), "expected " + std::to_string(layout.layers.size()) + " layers (the layout's), got " +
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
        for (const auto& [from, to] : layout.connectionPairs) allowed = allowed || (from == c.fromLayer && to == c.toLayer);
        if (!allowed) {
            r.fail(item(child(path, "connectionLayers"), i),
                   "the layout allows no connection layer from layer " + std::to_string(c.fromLayer) + " to layer " +
                       std::to_string(c.toLayer));
        }
    }
}

json trialJson(const TrialResult& t)
{
    return {{"fitness", nullableJson(t.fitness)},       {"meanDistance", nullableJson(t.meanDistance)},
            {"rightTouches", t.rightTouches},           {"wrongTouches", t.wrongTouches},
            {"collisions", t.collisions},               {"target", nameOf(t.target, kLights)}};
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

// ---- checkpoints ---------------------------------------------------------------------------------

json statsJson(const GenerationStats& s)
{
    json meanConnections = json::array();
    for (double m : s.meanConnections) meanConnections.push_back(nullableJson(m));
    return {{"run", s.run},
            {"stage", s.stage},
            {"generation", s.generation},
            {"best", nullableJson(s.best)},
            {"mean", nullableJson(s.mean)},
            {"median", nullableJson(s.median)},
            {"worst", nullableJson(s.worst)},
            {"bestMeanDistance", nullableJson(s.bestMeanDistance)},
            {"bestRightTouches", nullableJson(s.bestRightTouches)},
            {"bestWrongTouches", nullableJson(s.bestWrongTouches)},
            {"bestCollisions", nullableJson(s.bestCollisions)},
            {"nonFinite", s.nonFinite},
            {"meanConnections", meanConnections},
            {"evaluations", s.evaluations},
            {"seconds", nullableJson(s.seconds)}};
}

GenerationStats readStats(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path,
                   {"run", "stage", "generation", "best", "mean", "median", "worst", "bestMeanDistance",
                    "bestRightTouches", "bestWrongTouches", "bestCollisions", "nonFinite", "meanConnections",
                    "evaluations", "seconds"});
    GenerationStats s;
    read(o, "run", s.run);
    read(o, "stage", s.stage);
    read(o, "generation", s.generation);
    readNullable(o, "best", s.best);
    readNullable(o, "mean", s.mean);
    readNullable(o, "median", s.median);
    readNullable(o, "worst", s.worst);
    readNullable(o, "bestMeanDistance", s.bestMeanDistance);
    readNullable(o, "bestRightTouches", s.bestRightTouches);
    readNullable(o, "bestWrongTouches", s.bestWrongTouches);
    readNullable(o, "bestCollisions", s.bestCollisions);
    read(o, "nonFinite", s.nonFinite, 0);
    if (const json* m = o.find("meanConnections")) {
        const json& list = asList(r, *m, o.path("meanConnections"), kMaxListEntries);
        for (std::size_t i = 0; i < list.size(); ++i) {
            s.meanConnections.push_back(asNullableDouble(r, list[i], item(o.path("meanConnections"), i)));
        }
    }
    read(o, "evaluations", s.evaluations);
    readNullable(o, "seconds", s.seconds);
    return s;
}

json retestResultJson(const RetestResult& t)
{
    return {{"name", t.name},
            {"mean", nullableJson(t.mean)},
            {"worstOf5Mean", nullableJson(t.worstOf5Mean)},
            {"meanDistance", nullableJson(t.meanDistance)},
            {"meanRightTouches", nullableJson(t.meanRightTouches)},
            {"meanWrongTouches", nullableJson(t.meanWrongTouches)},
            {"trials", t.trials}};
}

RetestResult readRetestResult(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path,
                   {"name", "mean", "worstOf5Mean", "meanDistance", "meanRightTouches", "meanWrongTouches", "trials"});
    RetestResult t;
    read(o, "name", t.name);
    readNullable(o, "mean", t.mean);
    readNullable(o, "worstOf5Mean", t.worstOf5Mean);
    readNullable(o, "meanDistance", t.meanDistance);
    readNullable(o, "meanRightTouches", t.meanRightTouches);
    readNullable(o, "meanWrongTouches", t.meanWrongTouches);
    read(o, "trials", t.trials, 0);
    return t;
}

json stageResultJson(const StageResult& s)
{
    json retests = json::array();
    for (const auto& t : s.retests) retests.push_back(retestResultJson(t));
    return {{"stage", s.stage},
            {"best", genomeJson(s.best)},
            {"bestFitness", nullableJson(s.bestFitness)},
            {"finalMean", nullableJson(s.finalMean)},
            {"bestTrials", trialsJson(s.bestTrials)},
            {"bestTrialSeeds", s.bestTrialSeeds},
            {"generations", s.generations},
            {"retests", retests}};
}

/// The genome must fit the stage's layout (shapes); connection pairs are the run's business.
void checkFitsStage(const Reader& r, const controller::ControllerGenome& genome, const ExperimentConfig& experiment,
                    int stage, const std::string& path)
{
    if (stage < 0 || stage >= static_cast<int>(experiment.stages.size())) return;
    const controller::ControllerLayout layout = stageLayout(experiment, stage);
    checkGenomeFitsLayout(r, genome, layout, path, true);
    // What the run will do with it: the controller must build (connection layers at most one per pair,
    // end-points in range), or the failure would come later, from a worker, without the file's name.
    try {
        controller::Controller::build(layout, genome, experiment.plasticity);
    } catch (const common::Error& e) {
        r.fail(path, e.what());
    }
}

/// The run loop continues from a state as it stands, so everything it will index must be there: one
/// finished result per earlier stage, in order; within a stage, a population of ga.population genomes
/// (or none before the stage's first generation, unless the stage carries the previous one on), and the
/// latest generation's result once a generation has run.
void checkResumable(const Reader& r, const RunState& s, const ExperimentConfig& experiment)
{
    const int stages = static_cast<int>(experiment.stages.size());
    if (s.finished.size() != static_cast<std::size_t>(s.stage)) {
        r.fail("state.finished", "expected " + std::to_string(s.stage) + " entries (one per stage before state.stage " +
                                     std::to_string(s.stage) + "), got " + std::to_string(s.finished.size()));
    }
    for (std::size_t i = 0; i < s.finished.size(); ++i) {
        if (s.finished[i].stage != static_cast<int>(i)) {
            r.fail(item("state.finished", i) + ".stage",
                   "expected " + std::to_string(i) + ", got " + std::to_string(s.finished[i].stage));
        }
    }
    if (s.stage == stages) {
        if (s.generation != 0 || s.current || !s.population.empty()) {
            r.fail("state", "a finished run (stage " + std::to_string(stages) +
                                ") has generation 0, no current result and no population");
        }
        return;
    }
    const StageConfig& stage = experiment.stages[static_cast<std::size_t>(s.stage)];
    if (s.generation >= stage.generations) {
        r.fail("state.generation", "expected 0.." + std::to_string(stage.generations - 1) + " (stage " +
                                       std::to_string(s.stage) + " has " + std::to_string(stage.generations) +
                                       " generations), got " + std::to_string(s.generation));
    }
    const std::size_t population = static_cast<std::size_t>(experiment.ga.population);
    const bool carried = stage.inherit == Inherit::Population;
    if (s.population.size() != population && !(s.population.empty() && s.generation == 0 && !carried)) {
        r.fail("state.population", "expected " + std::to_string(population) + " genomes (ga.population)" +
                                       (s.generation == 0 && !carried ? " or none" : "") + ", got " +
                                       std::to_string(s.population.size()));
    }
    if (s.current.has_value() != (s.generation > 0)) {
        r.fail("state.current", s.generation > 0 ? "missing after generation " + std::to_string(s.generation - 1)
                                                 : "expected null before the stage's first generation");
    }
    if (s.current && s.current->stage != s.stage) {
        r.fail("state.current.stage", "expected " + std::to_string(s.stage) + " (state.stage), got " +
                                          std::to_string(s.current->stage));
    }
    if (stage.stopRule && s.stopStreak > s.generation) {
        r.fail("state.stopStreak", "expected at most " + std::to_string(s.generation) + " (the generations run), got " +
                                       std::to_string(s.stopStreak));
    }
}

StageResult readStageResult(const Reader& r, const json& j, const std::string& path, const ExperimentConfig& experiment)
{
    const Object o(r, j, path,
                   {"stage", "best", "bestFitness", "finalMean", "bestTrials", "bestTrialSeeds", "generations",
                    "retests"});
    StageResult s;
    s.stage = asInt(r, o.require("stage"), o.path("stage"), 0, static_cast<int>(experiment.stages.size()) - 1);
    s.best = readGenome(r, o.require("best"), o.path("best"));
    checkFitsStage(r, s.best, experiment, s.stage, o.path("best"));
    readNullable(o, "bestFitness", s.bestFitness);
    readNullable(o, "finalMean", s.finalMean);
    if (const json* t = o.find("bestTrials")) s.bestTrials = readTrials(r, *t, o.path("bestTrials"));
    if (const json* t = o.find("bestTrialSeeds")) s.bestTrialSeeds = asUint64List(r, *t, o.path("bestTrialSeeds"));
    read(o, "generations", s.generations, 0);
    if (const json* t = o.find("retests")) {
        const json& list = asList(r, *t, o.path("retests"), kMaxListEntries);
        for (std::size_t i = 0; i < list.size(); ++i) {
            s.retests.push_back(readRetestResult(r, list[i], item(o.path("retests"), i)));
        }
    }
    return s;
}

json stateJson(const RunState& state)
{
    json population = json::array();
    for (const auto& g : state.population) population.push_back(genomeJson(g));
    json finished = json::array();
    for (const auto& s : state.finished) finished.push_back(stageResultJson(s));
    json history = json::array();
    for (const auto& h : state.history) history.push_back(statsJson(h));
    return {{"run", state.run},
            {"seed", state.seed},
            {"stage", state.stage},
            {"generation", state.generation},
            {"stopStreak", state.stopStreak},
            {"evaluations", state.evaluations},
            {"population", population},
            {"current", state.current ? stageResultJson(*state.current) : json(nullptr)},
            {"finished", finished},
            {"history", history}};
}

RunState readState(const Reader& r, const json& j, const ExperimentConfig& experiment)
{
    const std::string path = "state";
    const Object o(r, j, path,
                   {"run", "seed", "stage", "generation", "stopStreak", "evaluations", "population", "current",
                    "finished", "history"});
    RunState s;
    s.run = asInt(r, o.require("run"), o.path("run"), 0, experiment.runs - 1);
    s.seed = asUint64(r, o.require("seed"), o.path("seed"));
    s.stage = asInt(r, o.require("stage"), o.path("stage"), 0, static_cast<int>(experiment.stages.size()));
    s.generation = asInt(r, o.require("generation"), o.path("generation"), 0);
    read(o, "stopStreak", s.stopStreak, 0);
    read(o, "evaluations", s.evaluations);
    const json& population = asList(r, o.require("population"), o.path("population"), kMaxPopulation);
    s.population.reserve(population.size());
    for (std::size_t i = 0; i < population.size(); ++i) {
        const std::string p = item(o.path("population"), i);
        s.population.push_back(readGenome(r, population[i], p));
        checkFitsStage(r, s.population.back(), experiment, s.stage, p);
    }
    if (const json* c = o.find("current"); c != nullptr && !c->is_null()) {
        s.current = readStageResult(r, *c, o.path("current"), experiment);
    }
    const json& finished = asList(r, o.require("finished"), o.path("finished"), kMaxStages);
    for (std::size_t i = 0; i < finished.size(); ++i) {
        s.finished.push_back(readStageResult(r, finished[i], item(o.path("finished"), i), experiment));
    }
    const json& history = asList(r, o.require("history"), o.path("history"), std::numeric_limits<std::size_t>::max());
    s.history.reserve(history.size());
    for (std::size_t i = 0; i < history.size(); ++i) s.history.push_back(readStats(r, history[i], item(o.path("history"), i)));
    checkResumable(r, s, experiment);
    return s;
}

std::string hex64(std::uint64_t value)
{
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
    return text;
}

/// Refuses text nested deeper than kMaxJsonDepth, scanning brackets outside strings without parsing. The
/// parser itself is iterative, but copying, comparing and dumping a document recurse once per level, so
/// "[[[[...]]]]" of a few hundred kilobytes would otherwise overflow the stack after the parse.
void checkNesting(const std::string& text, const std::string& source)
{
    int depth = 0;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\') ++i;
            else if (c == '"') inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth) {
                throw common::Error(source + ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                                    " levels of lists and objects at byte " + std::to_string(i + 1) +
                                    " (no file of this project is)");
            }
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
}

/// Parses a whole file's text; a syntax error names the byte, as a truncated or corrupted file would show.
json parseFileText(const std::string& text, const std::string& source)
{
    checkNesting(text, source);
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        throw common::Error(source + ": not valid JSON (truncated or corrupted?) at byte " + std::to_string(e.byte) +
                            ": " + parseErrorText(e));
    } catch (const json::exception& e) {
        throw common::Error(source + ": not valid JSON: " + parseErrorText(e));
    }
}

// ---- readable output -----------------------------------------------------------------------------

/// A container holding only scalars (or empty containers) fits on one line.
bool isLeafContainer(const json& j)
{
    for (const auto& value : j) {
        if (value.is_structured() && !value.empty()) return false;
    }
    return true;
}

void writeReadable(const json& j, int indent, std::string& out)
{
    constexpr std::size_t kLineWidth = 110;
    const auto scalar = [](const json& v) { return v.dump(-1, ' ', false, json::error_handler_t::replace); };
    if (!j.is_structured() || j.empty()) {
        out += scalar(j);
        return;
    }
    const bool object = j.is_object();
    if (isLeafContainer(j)) {
        std::string line = object ? "{" : "[";
        bool first = true;
        for (auto it = j.begin(); it != j.end(); ++it) {
            line += first ? "" : ", ";
            first = false;
            if (object) line += scalar(json(it.key())) + ": ";
            line += scalar(*it);
        }
        line += object ? "}" : "]";
        if (line.size() + static_cast<std::size_t>(indent) <= kLineWidth) {
            out += line;
            return;
        }
    }
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    out += object ? "{\n" : "[\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
        out += first ? "" : ",\n";
        first = false;
        out += pad;
        if (object) out += scalar(json(it.key())) + ": ";
        writeReadable(*it, indent + 2, out);
    }
    out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + (object ? "}" : "]");
}

} // namespace

// ---- public: experiments -------------------------------------------------------------------------

json toJson(const ExperimentConfig& experiment)
{
    json stages = json::array();
    for (const auto& s : experiment.stages) stages.push_back(stageJson(s));
    return {{"name", experiment.name},
            {"id", experiment.id},
            {"paperSection", experiment.paperSection},
            {"description", experiment.description},
            {"seed", experiment.seed},
            {"runs", experiment.runs},
            {"ga", gaJson(experiment.ga)},
            {"world", worldJson(experiment.world)},
            {"plasticity", plasticityJson(experiment.plasticity)},
            {"layoutOptions", layoutOptionsJson(experiment.layoutOptions)},
            {"stages", stages}};
}

ExperimentConfig experimentFromJson(const json& document, const std::string& source)
{
    const Reader reader(source);
    ExperimentConfig experiment = readExperiment(reader, document);
    try {
        experiment.validate();
    } catch (const common::Error& e) {
        common::rethrowWithContext(source, e);
    }
    return experiment;
}

ExperimentConfig parseExperiment(const std::string& text, const std::string& source)
{
    checkNesting(text, source);
    json document;
    try {
        document = json::parse(text);
    } catch (const json::exception& e) {
        throw common::Error(source + ": not valid JSON: " + parseErrorText(e));
    }
    return experimentFromJson(document, source);
}

void applySetting(json& document, const std::string& assignment)
{
    const std::size_t equals = assignment.find('=');
    if (equals == std::string::npos || equals == 0) {
        throw common::Error("--set " + assignment + ": expected KEY=VALUE, e.g. ga.mutationRate=0.02");
    }
    const std::string keyPath = assignment.substr(0, equals);
    const std::string text = assignment.substr(equals + 1);
    const std::string where = "--set " + keyPath;
    if (!document.is_object()) throw common::Error(where + ": the document is not a JSON object");

    // The path must exist in the fully defaulted document, but the value goes into the user's own document
    // (creating objects on the way), so defaults that depend on other keys (a task's steps) stay defaults.
    json full;
    try {
        full = toJson(readExperiment(Reader("the document"), document));
    } catch (const common::Error& e) {
        throw common::Error(where + ": cannot apply to an invalid document: " + e.what());
    }

    std::vector<std::string> segments;
    for (std::size_t start = 0;;) {
        const std::size_t dot = keyPath.find('.', start);
        segments.push_back(keyPath.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
        if (dot == std::string::npos) break;
        start = dot + 1;
    }

    // First pass: the path must exist in the defaulted document. Nothing is changed before it is known to.
    const json* reference = &full;
    std::string walked;
    for (const std::string& segment : segments) {
        const std::string here = walked.empty() ? "the top level" : walked;
        if (segment.empty()) throw common::Error(where + ": empty key segment");
        if (reference->is_object()) {
            if (!reference->contains(segment)) {
                std::string keys;
                for (auto it = reference->begin(); it != reference->end(); ++it) {
                    keys += (keys.empty() ? "" : ", ") + it.key();
                }
                throw common::Error(where + ": no such key (" + here + " has keys " + keys + ")");
            }
            reference = &(*reference)[segment];
        } else if (reference->is_array()) {
            const bool numeric = segment.find_first_not_of("0123456789") == std::string::npos && segment.size() < 10;
            const std::size_t index = numeric ? std::stoul(segment) : 0;
            if (!numeric || index >= reference->size()) {
                throw common::Error(where + ": no such key (" + here + " has " + std::to_string(reference->size()) +
                                    " entries)");
            }
            reference = &(*reference)[index];
        } else {
            throw common::Error(where + ": no such key (" + here + " is " + describe(*reference) + ")");
        }
        walked = walked.empty() ? segment : walked + "." + segment;
    }

    checkNesting(text, where);
    json value = json::parse(text, nullptr, false);
    // A string setting stays a string even if it looks like a number or a literal ("name=2").
    if (value.is_discarded() || (reference->is_string() && !value.is_string())) value = text;

    // Second pass: walk the user's document, creating the objects it left to the defaults. Lists only
    // ever come from the user's document (the defaults' lists are empty), so an index always exists.
    json* target = &document;
    for (const std::string& segment : segments) {
        if (target->is_array()) {
            target = &(*target)[std::stoul(segment)];
        } else {
            if (!target->is_object()) *target = json::object();
            target = &(*target)[segment];
        }
    }
    *target = std::move(value);
}

// ---- public: controllers and layers --------------------------------------------------------------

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
            {"fitness", nullableJson(file.fitness)},
            {"trialSeeds", file.trialSeeds},
            {"trials", trialsJson(file.trials)}};
}

ControllerFile controllerFromJson(const json& document, const std::string& source)
{
    const Reader r(source);
    const Object o(r, document, "",
                   {"format", "version", "layout", "layoutName", "genome", "frozen", "plasticity", "experiment", "stage",
                    "task", "fitness", "trialSeeds", "trials"});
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
        r.fail("trials", "expected " + std::to_string(file.trialSeeds.size()) + " entries (one per trial seed), got " +
                             std::to_string(file.trials.size()));
    }
    return file;
}

ControllerFile parseController(const std::string& text, const std::string& source)
{
    return controllerFromJson(parseFileText(text, source), source);
}

ControllerFile loadController(const std::string& path) { return parseController(readFile(path), path); }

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
    const Reader r(source);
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
    return layerFromJson(parseFileText(text, source), source);
}

LayerFile loadLayer(const std::string& path) { return parseLayer(readFile(path), path); }

void saveLayer(const std::string& path, const LayerFile& file) { writeFileAtomic(path, dumpReadable(toJson(file))); }

// ---- public: checkpoints -------------------------------------------------------------------------

json checkpointToJson(const RunState& state, const ExperimentConfig& experiment)
{
    json stateDocument = stateJson(state);
    const std::string checksum = hex64(fnv1a64(stateDocument.dump()));
    return {{"format", kCheckpointFormat},
            {"version", kCheckpointFormatVersion},
            {"experimentHash", hex64(fnv1a64(toJson(experiment).dump()))},
            {"checksum", checksum},
            {"state", std::move(stateDocument)}};
}

RunState checkpointFromJson(const json& document, const ExperimentConfig& experiment, const std::string& source)
{
    const Reader r(source);
    const Object o(r, document, "", {"format", "version", "experimentHash", "checksum", "state"});
    checkFormat(o, kCheckpointFormat, kCheckpointFormatVersion);
    const json& state = o.require("state");
    // The dump is canonical (sorted keys, shortest round-trip numbers), so re-dumping what was read gives
    // back the bytes that were hashed, unless something changed.
    if (asString(r, o.require("checksum"), "checksum") != hex64(fnv1a64(state.dump()))) {
        throw common::Error(source + ": checksum mismatch: the checkpoint is corrupted; it was not used");
    }
    if (asString(r, o.require("experimentHash"), "experimentHash") != hex64(fnv1a64(toJson(experiment).dump()))) {
        throw common::Error(source + ": written for a different experiment configuration");
    }
    return readState(r, state, experiment);
}

void saveCheckpoint(const std::string& path, const RunState& state, const ExperimentConfig& experiment)
{
    writeFileAtomic(path, checkpointToJson(state, experiment).dump() + "\n");
}

RunState parseCheckpoint(const std::string& text, const ExperimentConfig& experiment, const std::string& source)
{
    return checkpointFromJson(parseFileText(text, source), experiment, source);
}

RunState loadCheckpoint(const std::string& path, const ExperimentConfig& experiment)
{
    return parseCheckpoint(readFile(path), experiment, path);
}

json parseJsonText(const std::string& text, const std::string& source) { return parseFileText(text, source); }

// ---- public: helpers -----------------------------------------------------------------------------

std::uint64_t fnv1a64(const std::string& bytes)
{
    std::uint64_t hash = 0xcbf29ce484222325ULL;
    for (const char c : bytes) {
        hash ^= static_cast<unsigned char>(c);
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

std::string dumpReadable(const json& document)
{
    std::string out;
    writeReadable(document, 0, out);
    out += "\n";
    return out;
}

// ---- evaluation batches ------------------------------------------------------------------------

nlohmann::json batchSettingsToJson(const EvaluationBatch& batch)
{
    json lesioned = json::array();
    for (bool l : batch.lesioned) lesioned.push_back(l);
    return {{"format", kBatchFormat},
            {"layout", layoutJson(*batch.layout)},
            {"plasticity", plasticityJson(batch.plasticity)},
            {"world", worldJson(batch.context.world)},
            {"task", taskJson(batch.context.task)},
            {"aggregation", nameOf(batch.aggregation, kAggregations)},
            {"lesioned", lesioned}};
}

BatchSettings batchSettingsFromJson(const nlohmann::json& document, const std::string& source)
{
    const Reader r(source);
    const Object o(r, document, "", {"format", "layout", "plasticity", "world", "task", "aggregation", "lesioned"});
    if (asString(r, o.require("format"), "format") != kBatchFormat)
        r.fail("format", std::string("expected \"") + kBatchFormat + "\"");
    BatchSettings settings;
    settings.layout = readLayout(r, o.require("layout"), "layout");
    settings.plasticity = readPlasticity(r, o.require("plasticity"), "plasticity");
    settings.context.world = readWorld(r, o.require("world"), "world");
    settings.context.task = readTask(r, o.require("task"), "task");
    settings.aggregation = asEnum(r, o.require("aggregation"), "aggregation", kAggregations);
    const json& lesioned = asList(r, o.require("lesioned"), "lesioned", kMaxListEntries);
    for (std::size_t i = 0; i < lesioned.size(); ++i) settings.lesioned.push_back(asBool(r, lesioned[i], item("lesioned", i)));
    return settings;
}

} // namespace storage
