// storage/src/checkpoint_file.cpp: a run's state, checksummed, and the checks that it can be resumed.
#include "storage/checkpoint_file.h"

#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "controller/layered_controller.h"
#include "evolution/stage_plan.h"
#include "json_reader.h"
#include "storage/atomic_file.h"
#include "storage/experiment_file.h"
#include "storage/json_text.h"
#include "storage/user_file.h"

namespace storage {

using namespace evolution;
using namespace detail;

namespace {

constexpr const char* kCheckpointFormat = "layered-evolution-checkpoint";

/// A row of a version-1 checkpoint's "history" (still read, so those checkpoints resume).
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
            {"mean", finiteOrNull(t.mean)},
            {"worstOf5Mean", finiteOrNull(t.worstOf5Mean)},
            {"meanDistance", finiteOrNull(t.meanDistance)},
            {"meanRightTouches", finiteOrNull(t.meanRightTouches)},
            {"meanWrongTouches", finiteOrNull(t.meanWrongTouches)},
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
            {"bestFitness", finiteOrNull(s.bestFitness)},
            {"finalMean", finiteOrNull(s.finalMean)},
            {"bestTrials", trialsJson(s.bestTrials)},
            {"bestTrialSeeds", s.bestTrialSeeds},
            {"generations", s.generations},
            {"retests", retests}};
}

/// The stage layouts a checkpoint's genomes are checked against, built once (planStages) and indexed by stage.
using StageLayouts = std::vector<controller::ControllerLayout>;

/// The genome must fit the stage's layout (shapes); connection pairs are the run's business.
void checkFitsStage(const Reader& r, const controller::ControllerGenome& genome, const ExperimentConfig& experiment,
                    const StageLayouts& layouts, int stage, const std::string& path)
{
    if (stage < 0 || stage >= static_cast<int>(layouts.size())) return;
    const controller::ControllerLayout& layout = layouts[static_cast<std::size_t>(stage)];
    checkGenomeFitsLayout(r, genome, layout, path, true);
    // What the run will do with it: the controller must build (connection layers at most one per pair,
    // end-points in range), or the failure would come later, from a worker, without the file's name.
    try {
        controller::Controller::build(layout, genome, experiment.plasticity);
    } catch (const common::Error& e) {
        r.fail(path, e.what());
    }
}

/// generations.csv is cut back to this count on resume, so it must be the run's, not a number out of thin air.
void checkCompletedGenerations(const Reader& r, const RunState& s)
{
    std::int64_t rows = s.generation;
    for (const StageResult& result : s.finished) rows += result.generations;
    if (s.completedGenerations != rows) {
        r.fail("state.completedGenerations",
               "expected " + std::to_string(rows) + " (the finished stages' generations plus state.generation), got " +
                   std::to_string(s.completedGenerations));
    }
}

/// The run loop continues from a state as it stands, so everything it will index must be there: one
/// finished result per earlier stage, in order; within a stage, a population of ga.population genomes
/// (or none before the stage's first generation, unless the stage carries the previous one on), and the
/// latest generation's result once a generation has run; and the count of generations done must add up.
void checkResumable(const Reader& r, const RunState& s, const ExperimentConfig& experiment)
{
    const int stages = static_cast<int>(experiment.stages.size());
    if (s.finished.size() != static_cast<std::size_t>(s.stage)) {
        r.fail("state.finished",
               "expected " + std::to_string(s.stage) + " entries (one per stage before state.stage " +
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
            r.fail("state",
                   "a finished run (stage " + std::to_string(stages) +
                       ") has generation 0, no current result and no population");
        }
        checkCompletedGenerations(r, s);
        return;
    }
    const StageConfig& stage = experiment.stages[static_cast<std::size_t>(s.stage)];
    if (s.generation >= stage.generations) {
        r.fail("state.generation",
               "expected 0.." + std::to_string(stage.generations - 1) + " (stage " + std::to_string(s.stage) + " has " +
                   std::to_string(stage.generations) + " generations), got " + std::to_string(s.generation));
    }
    const std::size_t population = static_cast<std::size_t>(experiment.ga.population);
    const bool carried = stage.inherit == Inherit::Population;
    if (s.population.size() != population && !(s.population.empty() && s.generation == 0 && !carried)) {
        r.fail("state.population",
               "expected " + std::to_string(population) + " genomes (ga.population)" +
                   (s.generation == 0 && !carried ? " or none" : "") + ", got " + std::to_string(s.population.size()));
    }
    if (s.current.has_value() != (s.generation > 0)) {
        r.fail("state.current",
               s.generation > 0 ? "missing after generation " + std::to_string(s.generation - 1)
                                : "expected null before the stage's first generation");
    }
    if (s.current && s.current->stage != s.stage) {
        r.fail("state.current.stage",
               "expected " + std::to_string(s.stage) + " (state.stage), got " + std::to_string(s.current->stage));
    }
    if (stage.stopRule && s.stopStreak > s.generation) {
        r.fail("state.stopStreak",
               "expected at most " + std::to_string(s.generation) + " (the generations run), got " +
                   std::to_string(s.stopStreak));
    }
    checkCompletedGenerations(r, s);
}

StageResult readStageResult(const Reader& r, const json& j, const std::string& path, const ExperimentConfig& experiment,
                            const StageLayouts& layouts)
{
    const Object o(
        r, j, path,
        {"stage", "best", "bestFitness", "finalMean", "bestTrials", "bestTrialSeeds", "generations", "retests"});
    StageResult s;
    s.stage = asInt(r, o.require("stage"), o.path("stage"), 0, static_cast<int>(experiment.stages.size()) - 1);
    s.best = readGenome(r, o.require("best"), o.path("best"));
    checkFitsStage(r, s.best, experiment, layouts, s.stage, o.path("best"));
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
    return {{"run", state.run},
            {"seed", state.seed},
            {"stage", state.stage},
            {"generation", state.generation},
            {"stopStreak", state.stopStreak},
            {"evaluations", state.evaluations},
            {"population", population},
            {"current", state.current ? stageResultJson(*state.current) : json(nullptr)},
            {"finished", finished},
            {"completedGenerations", state.completedGenerations}};
}

/// `version` 2 records completedGenerations; version 1 held every generation's statistics ("history"), read
/// strictly and counted (generations.csv holds the same rows).
RunState readState(const Reader& r, const json& j, const ExperimentConfig& experiment, int version)
{
    const std::string path = "state";
    const Object o(r, j, path,
                   {"run", "seed", "stage", "generation", "stopStreak", "evaluations", "population", "current",
                    "finished", version == 1 ? "history" : "completedGenerations"});
    StageLayouts layouts;
    for (StagePlan& plan : planStages(experiment)) layouts.push_back(std::move(plan.layout));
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
        checkFitsStage(r, s.population.back(), experiment, layouts, s.stage, p);
    }
    if (const json* c = o.find("current"); c != nullptr && !c->is_null()) {
        s.current = readStageResult(r, *c, o.path("current"), experiment, layouts);
    }
    const json& finished = asList(r, o.require("finished"), o.path("finished"), kMaxStages);
    for (std::size_t i = 0; i < finished.size(); ++i) {
        s.finished.push_back(readStageResult(r, finished[i], item(o.path("finished"), i), experiment, layouts));
    }
    if (version == 1) {
        const json& history =
            asList(r, o.require("history"), o.path("history"), std::numeric_limits<std::size_t>::max());
        for (std::size_t i = 0; i < history.size(); ++i) (void)readStats(r, history[i], item(o.path("history"), i));
        s.completedGenerations = static_cast<std::int64_t>(history.size());
    } else {
        s.completedGenerations = asInt64(r, o.require("completedGenerations"), o.path("completedGenerations"), 0,
                                         std::numeric_limits<std::int64_t>::max());
    }
    checkResumable(r, s, experiment);
    return s;
}

std::string hex64(std::uint64_t value)
{
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
    return text;
}

}  // namespace

namespace {

/// What every world section held before the obstacle count became the task's alone (kObstacleCountKey).
constexpr int kRecordedObstacleCount = 10;

/// The experiment's canonical dump hashed without "worldProfile": the label changes no value (the dump
/// holds the whole world), and checkpoints written before profiles existed stay resumable. And with
/// "world.obstacleCount": 10 put back: the world section no longer holds the count (it is each stage's
/// task.obstacles), but every file written before held 10 there, so their checkpoints stay resumable. A null
/// "initialGateBias" and a "raw" layoutOptions.conditionalReading are left out for the same reason.
std::string experimentHash(const ExperimentConfig& experiment)
{
    json document = toJson(experiment);
    document.erase("worldProfile");
    document["world"][kObstacleCountKey] = kRecordedObstacleCount;
    // Stages without an initial gate bias hash as before the key existed.
    for (json& stage : document["stages"])
        if (stage["initialGateBias"].is_null()) stage.erase("initialGateBias");
    // The raw conditional reading too (layoutOptions.conditionalReading, SPEC A5): every job before the key meant it.
    if (document["layoutOptions"]["conditionalReading"] == "raw") document["layoutOptions"].erase("conditionalReading");
    return hex64(fnv1a64(document.dump()));
}

}  // namespace

json checkpointToJson(const RunState& state, const ExperimentConfig& experiment)
{
    json stateDocument = stateJson(state);
    const std::string checksum = hex64(fnv1a64(stateDocument.dump()));
    return {{"format", kCheckpointFormat},
            {"version", kCheckpointFormatVersion},
            {"experimentHash", experimentHash(experiment)},
            {"checksum", checksum},
            {"state", std::move(stateDocument)}};
}

RunState checkpointFromJson(const json& document, const ExperimentConfig& experiment, const std::string& source)
{
    const Reader r = fileReader(source, Writer::User, kCheckpointKind);
    const Object o(r, document, "", {"format", "version", "experimentHash", "checksum", "state"});
    const int version = checkFormat(o, kCheckpointFormat, kOldestCheckpointFormatVersion, kCheckpointFormatVersion);
    const json& state = o.require("state");
    // The dump is canonical (sorted keys, shortest round-trip numbers), so re-dumping what was read gives
    // back the bytes that were hashed, unless something changed.
    if (asString(r, o.require("checksum"), "checksum") != hex64(fnv1a64(state.dump()))) {
        throw common::Error(source + ": checksum mismatch: the checkpoint is corrupted; it was not used");
    }
    if (asString(r, o.require("experimentHash"), "experimentHash") != experimentHash(experiment)) {
        throw common::Error(source + ": written for a different experiment configuration");
    }
    return readState(r, state, experiment, version);
}

void saveCheckpoint(const std::string& path, const RunState& state, const ExperimentConfig& experiment)
{
    writeFileAtomic(path, checkpointToJson(state, experiment).dump() + "\n");
}

RunState parseCheckpoint(const std::string& text, const ExperimentConfig& experiment, const std::string& source)
{
    return checkpointFromJson(parseJsonText(text, source), experiment, source);
}

RunState loadCheckpoint(const std::string& path, const ExperimentConfig& experiment)
{
    return parseCheckpoint(readUserFile(path, FileKind::Checkpoint), experiment, path);
}

}  // namespace storage
