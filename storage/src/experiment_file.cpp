// storage/src/experiment_file.cpp: experiments written with every default and parsed strictly; --set.
#include "storage/experiment_file.h"

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "controller/layout_definition.h"
#include "evolution/stage_plan.h"
#include "json_reader.h"
#include "storage/atomic_file.h"
#include "storage/json_text.h"
#include "storage/user_file.h"
#include "storage/world_profile.h"

namespace storage {

using namespace evolution;
using namespace detail;

namespace {

json gaJson(const GaConfig& ga)
{
    return {{"population", ga.population},
            {"elites", ga.elites},
            {"trials", ga.trials},
            {"aggregation", toString(ga.aggregation)},
            {"mutationRate", ga.mutationRate},
            {"weightSigma", ga.weightSigma},
            {"connectionAddFactor", ga.connectionAddFactor}};
}

GaConfig readGa(const Reader& r, const json& j, const std::string& path)
{
    const Object o(
        r, j, path,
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
    json stage = {{"name", s.name},
                  {"controller", s.controller},
                  {"task", taskJson(s.task)},
                  {"generations", s.generations},
                  {"inherit", toString(s.inherit)},
                  {"frozen", s.frozen},
                  {"connectionLayers", s.connectionLayers},
                  {"stopRule", stopRule},
                  {"initialGateBias", s.initialGateBias ? json(*s.initialGateBias) : json(nullptr)},
                  {"retests", retests}};
    // Inline, so a manifest reads back without the file; absent (not null) for an embedded layout, so the experiments
    // and checkpoint hashes of jobs from before layout files are unchanged.
    if (s.layout) stage["layout"] = json::parse(controller::layoutDefinitionText(*s.layout));
    return stage;
}

/// A stage's own layout: a file's path (made relative to the experiment file's folder by resolveLayoutFiles) or the
/// layout inline, where "format" and "version" may be left out. Errors name the experiment and the key path.
controller::LayoutDefinition readStageLayout(const Reader& r, const json& j, const std::string& path)
{
    if (j.is_string()) {
        const std::filesystem::path file = j.get<std::string>();  // relative to the experiment file: resolveLayoutFiles
        try {
            const std::string text = readUserFile(file.string(), FileKind::Layout);
            return controller::parseLayoutDefinition(text, file.string());
        } catch (const common::Error& e) {
            r.fail(path, e.what());
        }
    }
    if (!j.is_object()) r.fail(path, "expected a layout file's path or a layout object, got " + describe(j));
    // Read by the same strict reader as the rest of the file, its key paths continuing this one's.
    return controller::parseLayoutDefinition(j.dump(), r.source(), /*inlined=*/true, path);
}

StageConfig readStage(const Reader& r, const json& j, const std::string& path)
{
    const Object o(r, j, path,
                   {"name", "controller", "layout", "task", "generations", "inherit", "frozen", "connectionLayers",
                    "stopRule", "initialGateBias", "retests"});
    StageConfig s;
    read(o, "name", s.name);
    if (const json* layout = o.find("layout"); layout != nullptr && !layout->is_null()) {
        s.layout = readStageLayout(r, *layout, o.path("layout"));
        s.controller = s.layout->name;
        std::string named = s.controller;
        read(o, "controller", named);
        if (named != s.controller)
            r.fail(o.path("controller"),
                   "\"" + named + "\" names another layout than \"layout\" (\"" + s.controller +
                       "\"); give one of them");
    } else {
        read(o, "controller", s.controller);
        if (!isStageController(s.controller)) {
            std::string names;
            for (const std::string& name : controller::embeddedLayoutNames())
                names += (names.empty() ? "\"" : ", \"") + name + "\"";
            r.fail(o.path("controller"),
                   "expected one of " + names + " (assets/layouts/), or a \"layout\" of the stage's own, got \"" +
                       s.controller + "\"");
        }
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
    if (const json* bias = o.find("initialGateBias"); bias != nullptr && !bias->is_null()) {
        double b = 0.0;
        read(o, "initialGateBias", b);
        s.initialGateBias = b;
    }
    if (const json* retests = o.find("retests")) {
        const json& list = asList(r, *retests, o.path("retests"), kMaxListEntries);
        for (std::size_t i = 0; i < list.size(); ++i)
            s.retests.push_back(readRetest(r, list[i], item(o.path("retests"), i)));
    }
    return s;
}

/// The parse without ExperimentConfig::validate(): what applySetting expands a document with.
ExperimentConfig readExperiment(const Reader& r, const json& j)
{
    const Object o(r, j, "",
                   {"name", "id", "paperSection", "description", "seed", "runs", "ga", "worldProfile", "world",
                    "plasticity", "layoutOptions", "stages", "retestAt"});
    ExperimentConfig e;
    read(o, "name", e.name);
    read(o, "id", e.id);
    read(o, "paperSection", e.paperSection);
    read(o, "description", e.description);
    read(o, "seed", e.seed);
    read(o, "runs", e.runs, 1, static_cast<int>(kMaxRuns));
    if (const json* ga = o.find("ga")) e.ga = readGa(r, *ga, "ga");
    // The world: the named profile's values, overridden by the keys of "world" (storage/world_profile.h).
    read(o, "worldProfile", e.worldProfile);
    const json* world = o.find("world");
    sim::WorldConfig base;
    if (isWorldProfile(e.worldProfile)) {
        base = worldProfile(e.worldProfile);
    } else if (e.worldProfile.rfind(kFileProfilePrefix, 0) == 0) {
        // A world read from a file (--world FILE) is recorded with every key, so it reads back without the file.
        const json every = worldJson(base);
        for (auto it = every.begin(); it != every.end(); ++it) {
            const std::string& key = it.key();
            if (world == nullptr || !world->is_object() || !world->contains(key))
                r.fail(child("world", key),
                       "missing key: a world from a file (worldProfile \"" + e.worldProfile + "\") lists every key");
        }
    } else {
        std::string names;
        for (const WorldProfile& p : worldProfiles()) names += (names.empty() ? "" : ", ") + p.name;
        r.fail("worldProfile",
               "expected an embedded world profile (" + names + ") or \"file:PATH\", got \"" + e.worldProfile + "\"");
    }
    e.world = world ? readWorld(r, *world, "world", base) : base;
    if (const json* p = o.find("plasticity")) e.plasticity = readPlasticity(r, *p, "plasticity");
    // SPEC A5 v3: a user's file without the key reads L3's output as binary. Every file this tool writes holds the key
    // (toJson), so a recorded one without it was written before the key existed, under the raw reading (v2).
    e.layoutOptions.conditionalReading =
        r.writer() == Writer::Tool ? controller::ConditionalReading::Raw : controller::ConditionalReading::Binary;
    if (const json* l = o.find("layoutOptions"))
        e.layoutOptions = readLayoutOptions(r, *l, "layoutOptions", e.layoutOptions);
    const json& stages = o.require("stages");
    asList(r, stages, "stages", kMaxStages);
    if (stages.empty()) r.fail("stages", "expected at least one stage, got an empty list");
    for (std::size_t i = 0; i < stages.size(); ++i) e.stages.push_back(readStage(r, stages[i], item("stages", i)));
    if (const json* at = o.find("retestAt")) {
        const json& list = asList(r, *at, "retestAt", kMaxListEntries);
        for (std::size_t i = 0; i < list.size(); ++i) e.retestAt.push_back(asInt(r, list[i], item("retestAt", i)));
    }
    return e;
}

}  // namespace

json toJson(const ExperimentConfig& experiment)
{
    json stages = json::array();
    for (const auto& s : experiment.stages) stages.push_back(stageJson(s));
    json document = {{"name", experiment.name},
                     {"id", experiment.id},
                     {"paperSection", experiment.paperSection},
                     {"description", experiment.description},
                     {"seed", experiment.seed},
                     {"runs", experiment.runs},
                     {"ga", gaJson(experiment.ga)},
                     {"worldProfile", experiment.worldProfile},
                     {"world", worldJson(experiment.world)},
                     {"plasticity", plasticityJson(experiment.plasticity)},
                     {"layoutOptions", layoutOptionsJson(experiment.layoutOptions)},
                     {"stages", stages}};
    // Only when set: a job without it records (and hashes into its checkpoints) what it recorded before the key.
    if (!experiment.retestAt.empty()) document["retestAt"] = experiment.retestAt;
    return document;
}

namespace {

/// What a new job may not start with, though a recorded one may hold it (a job of an older version, whose files must
/// still resume and replay; --base-layers, which freeze the first stage's layers they replace): ga.elites not below
/// the population, an empty stage or re-test name, a stage that freezes every layer of its controller (the layer it
/// evolves among them) and evolves no connection layers. `experiment` is valid (validate()).
void checkNewExperiment(const evolution::ExperimentConfig& experiment)
{
    // Elites are never mutated: with every genome an elite, nothing would evolve.
    if (experiment.ga.elites >= experiment.ga.population)
        throw common::Error("ga.elites = " + std::to_string(experiment.ga.elites) + ": expected 0..population - 1 (" +
                            std::to_string(experiment.ga.population - 1) +
                            "): elites are never mutated, so with every genome an elite nothing evolves");
    for (int s = 0; s < static_cast<int>(experiment.stages.size()); ++s) {
        const evolution::StageConfig& stage = experiment.stages[static_cast<std::size_t>(s)];
        const std::string field = "stages[" + std::to_string(s) + "]";
        // A name labels the stage in every table, figure and error, and a re-test's "retest.NAME.mean".
        if (stage.name.empty())
            throw common::Error(field + ".name: expected a name, got \"\" (it labels the stage's rows and figures)");
        for (std::size_t k = 0; k < stage.retests.size(); ++k)
            if (stage.retests[k].name.empty())
                throw common::Error(field + ".retests[" + std::to_string(k) +
                                    "].name: expected a name, got \"\" (it labels the re-test's columns)");
        // A stage evolves its unfrozen layers (and its connection layers): freezing them all, it would evolve nothing.
        if (stage.connectionLayers) continue;
        const evolution::StagePlan plan = evolution::planStage(experiment, s);
        const controller::ControllerLayout& layout = plan.layout;
        const bool evolves =
            std::find(plan.mutableLayers.begin(), plan.mutableLayers.end(), true) != plan.mutableLayers.end();
        std::string names;
        for (const controller::LayerSpec& spec : layout.layers) names += (names.empty() ? "" : ", ") + spec.name;
        if (!evolves)
            throw common::Error(field + " '" + stage.name + "'.frozen: freezes every layer of " + stage.controller +
                                " (" + names +
                                "), so the stage would evolve nothing; expected at least one layer left to evolve");
    }
}

ExperimentConfig readValidated(const Reader& reader, const json& document)
{
    ExperimentConfig experiment = readExperiment(reader, document);
    try {
        experiment.validate();
    } catch (const common::Error& e) {
        common::rethrowWithContext(reader.source(), e);
    }
    return experiment;
}

}  // namespace

ExperimentConfig experimentFromJson(const json& document, const std::string& source)
{
    ExperimentConfig experiment = readValidated(fileReader(source, Writer::User, kExperimentKind), document);
    // A new job's rules, which a recorded experiment (recordedExperimentFromJson) need not meet.
    try {
        checkNewExperiment(experiment);
    } catch (const common::Error& e) {
        common::rethrowWithContext(source, e);
    }
    return experiment;
}

ExperimentConfig recordedExperimentFromJson(const json& document, const std::string& source)
{
    return readValidated(fileReader(source, Writer::Tool, kExperimentKind), document);
}

void resolveLayoutFiles(json& document, const std::string& experimentFile)
{
    if (!document.is_object() || !document.contains("stages") || !document["stages"].is_array()) return;
    const std::filesystem::path folder = std::filesystem::path(experimentFile).parent_path();
    for (json& stage : document["stages"]) {
        if (!stage.is_object() || !stage.contains("layout") || !stage["layout"].is_string()) continue;
        const std::filesystem::path file = stage["layout"].get<std::string>();
        if (file.is_relative()) stage["layout"] = (folder / file).lexically_normal().string();
    }
}

ExperimentConfig parseExperiment(const std::string& text, const std::string& source)
{
    json document = parseJsonText(text, source);
    std::error_code error;
    if (std::filesystem::is_regular_file(source, error)) resolveLayoutFiles(document, source);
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
    // A key toJson leaves out at its default (so older jobs record what they did) is still one --set can give.
    if (!full.contains("retestAt")) full["retestAt"] = json::array();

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
            if (walked == "world" && segment == kObstacleCountKey)
                throw common::Error(where + ": " + kObstacleCountRefused);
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

    // A value that is JSON is held to the rules of a file (nesting, no key twice); anything else is a string.
    json value = json::accept(text) ? parseJsonText(text, where) : json(text);
    // A string setting stays a string even if it looks like a number or a literal ("name=2").
    if (reference->is_string() && !value.is_string()) value = text;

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

}  // namespace storage
