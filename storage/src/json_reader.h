// storage/src/json_reader.h: storage's side of the one strict reader (strictjson, which the controller's layout
// files use too): the kinds of this project's files, the format and version check, and the pieces several formats
// share (world, task, plasticity, layout options, shapes, genomes, layouts,
// trial results). Errors read "SOURCE: key.path: what was expected, got what".
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "strictjson/reader.h"

#include "controller/genome.h"
#include "controller/layered_controller.h"
#include "controller/paper_layouts.h"
#include "controller/plasticity.h"
#include "evolution/experiment.h"
#include "evolution/ga_config.h"
#include "evolution/task.h"
#include "sim/types.h"
#include "sim/world_config.h"

namespace storage::detail {

using json = nlohmann::json;

// Bounds checked before anything is sized from a file, so an absurd value fails with a message, not
// with an allocation failure or a run that never ends. The configs' own validate() is finer.
inline constexpr long long kMaxRuns = 100000;
inline constexpr std::size_t kMaxStages = 1000;
inline constexpr std::size_t kMaxListEntries = 1000;      // retests per stage, frozen or lesioned names, layers
inline constexpr std::size_t kMaxPopulation = 100000;     // genomes in a checkpoint
inline constexpr std::size_t kMaxSynapses = 64 * 65 * 2;  // more than any shape validateShape accepts can need
inline constexpr std::size_t kMaxConnections = 100000;    // per connection layer

// ---- reading with context ------------------------------------------------------------------------
// The toolkit is strictjson's (the one strict reader, shared with the controller's layout files); storage adds
// the kinds of its files, so a file of another kind is named as such.

using strictjson::asBool;
using strictjson::asDouble;
using strictjson::asInt;
using strictjson::asInt64;
using strictjson::asList;
using strictjson::asNullableDouble;
using strictjson::asString;
using strictjson::asStringList;
using strictjson::asUint64;
using strictjson::child;
using strictjson::describe;
using strictjson::item;
using strictjson::Object;
using strictjson::quotedChoices;
using strictjson::read;
using strictjson::readNullable;
using strictjson::Writer;

using strictjson::Reader;

/// What kind of file of this project a document is, from its "format" or its keys: "a controller file",
/// "a layer file", "a checkpoint", "MPI batch settings", "a job's manifest.json", "an experiment file", "a world
/// profile", "a report's data", "a task check"; empty if it looks like none of them.
std::string documentKind(const json& j);

/// A reader of `source` that expects `kind` (as documentKind names it, "an experiment file"), so a file of another
/// kind is named as such ("this is a controller file; expected an experiment file") rather than by its first
/// unknown key.
Reader fileReader(std::string source, Writer writer, const char* kind);

/// The kind names documentKind gives, for Reader's `kind`.
inline constexpr const char* kExperimentKind = "an experiment file";
inline constexpr const char* kWorldKind = "a world profile";
inline constexpr const char* kControllerKind = "a controller file";
inline constexpr const char* kLayerKind = "a layer file";
inline constexpr const char* kCheckpointKind = "a checkpoint";
inline constexpr const char* kManifestKind = "a job's manifest.json";
inline constexpr const char* kBatchKind = "MPI batch settings";

/// A world key no more: the obstacle count is each stage's task.obstacles, which evolution::runTrial puts into
/// sim::WorldConfig::obstacleCount. Every world section this tool wrote before held it (always 10, always
/// replaced by the task's count), so readWorld skips it in a Writer::Tool file and refuses it in a user's.
inline constexpr const char* kObstacleCountKey = "obstacleCount";
/// What a user is told of world.obstacleCount (after "SOURCE: world.obstacleCount: " or "--set world.obstacleCount: ").
inline constexpr const char* kObstacleCountRefused =
    "not a world key: the obstacle count is each stage's task.obstacles";

std::vector<std::uint64_t> asUint64List(const Reader& r, const json& j, const std::string& path);

/// Checks the "format" and "version" keys of a self-describing file.
void checkFormat(const Object& o, const char* format, int version);
/// The same for a format this build reads in versions `oldest`..`newest`; returns the file's version.
int checkFormat(const Object& o, const char* format, int oldest, int newest);

// ---- enums as strings ----------------------------------------------------------------------------
// A spelling lives in the enum's library (its toString); here only the list of values, in the order the
// error message names them.

inline constexpr std::array kTaskKinds{evolution::TaskKind::Phototaxis, evolution::TaskKind::Learning};
inline constexpr std::array kAggregations{evolution::Aggregation::Min, evolution::Aggregation::Mean};
inline constexpr std::array kInherits{evolution::Inherit::None, evolution::Inherit::Population,
                                      evolution::Inherit::Best};
inline constexpr std::array kCollisionModes{sim::CollisionMode::Stop, sim::CollisionMode::Slide};
inline constexpr std::array kActivities{controller::ActivityConvention::Raw, controller::ActivityConvention::Mapped};
inline constexpr std::array kSynapseKinds{controller::SynapseKind::Fixed, controller::SynapseKind::Plastic,
                                          controller::SynapseKind::Hybrid};
inline constexpr std::array kRules{controller::PlasticRule::Hebb, controller::PlasticRule::Postsynaptic,
                                   controller::PlasticRule::Presynaptic, controller::PlasticRule::Covariance};
inline constexpr std::array kConditionalReadings{controller::ConditionalReading::Binary,
                                                 controller::ConditionalReading::Raw};
inline constexpr std::array kInputKinds{controller::InputSource::Kind::External,
                                        controller::InputSource::Kind::LayerOutput};
inline constexpr std::array kLights{sim::LightId::A, sim::LightId::B};

/// The file spellings of the two enums whose libraries have none ("external"/"layer", "A"/"B"); the others
/// come from their library's toString, found by argument-dependent lookup.
const char* toString(controller::InputSource::Kind kind);
const char* toString(sim::LightId light);

/// The value of `values` whose toString is the string `j`; anything else fails with "expected \"a\" or \"b\"".
template <typename E, std::size_t N>
E asEnum(const Reader& r, const json& j, const std::string& path, const std::array<E, N>& values)
{
    std::array<const char*, N> names{};
    for (std::size_t i = 0; i < N; ++i) names[i] = toString(values[i]);
    if (j.is_string()) {
        const auto& text = j.get_ref<const std::string&>();
        for (std::size_t i = 0; i < N; ++i) {
            if (text == names[i]) return values[i];
        }
    }
    r.fail(path, "expected " + quotedChoices(names.data(), N) + ", got " + describe(j));
}

/// An optional enum field.
template <typename E, std::size_t N>
void readEnum(const Object& o, const char* key, E& out, const std::array<E, N>& values)
{
    if (const json* j = o.find(key)) out = asEnum(o.reader(), *j, o.path(key), values);
}

// ---- text ----------------------------------------------------------------------------------------

// ---- sections several formats share (each writer's output is what its reader reads) ---------------

/// Every world key but the obstacle count (the task's: kObstacleCountKey).
json worldJson(const sim::WorldConfig& world);
/// Missing keys keep `base`'s values (a world profile's; by default the struct's defaults); not validated
/// (the caller validates). "obstacleCount" is refused, or skipped in a file this tool wrote (kObstacleCountKey).
sim::WorldConfig readWorld(const Reader& r, const json& j, const std::string& path, const sim::WorldConfig& base = {});
json plasticityJson(const controller::PlasticityConfig& plasticity);
controller::PlasticityConfig readPlasticity(const Reader& r, const json& j, const std::string& path);
json layoutOptionsJson(const controller::PaperLayoutOptions& options);
/// Missing keys keep `base`'s values (readExperiment's: conditionalReading's default depends on who wrote the file).
controller::PaperLayoutOptions readLayoutOptions(const Reader& r, const json& j, const std::string& path,
                                                 const controller::PaperLayoutOptions& base);
json taskJson(const evolution::TaskConfig& task);
/// A missing "steps" takes the kind's default (200 PHOTO, 400 LEARN), the other keys the struct's.
evolution::TaskConfig readTask(const Reader& r, const json& j, const std::string& path);

json shapeJson(const controller::LayerShape& shape);
/// A shape validateShape accepts.
controller::LayerShape readShape(const Reader& r, const json& j, const std::string& path);
json inputsJson(const std::vector<controller::InputSource>& inputs);
/// One input per shape input.
std::vector<controller::InputSource> readInputs(const Reader& r, const json& j, const std::string& path,
                                                const controller::LayerShape& shape);
/// name, shape and inputs of a layer (a layout's entry, or a layer file's top level).
void readLayerSpecFields(const Object& o, controller::LayerSpec& spec);
json synapseJson(const controller::SynapseGene& gene);
/// Every gene field is required: a gene that silently took a default would change the controller.
controller::SynapseGene readSynapse(const Reader& r, const json& j, const std::string& path);
json layerGenomeJson(const controller::LayerGenome& layer);
/// Synapses of a layer of shape `shape`; the count is checked (failing at `countPath`) before any gene is read.
std::vector<controller::SynapseGene> readSynapses(const Reader& r, const json& j, const std::string& path,
                                                  const controller::LayerShape& shape, const std::string& countPath);
/// controller::validateGenome, failing at `path`.
void validateLayerGenome(const Reader& r, const controller::LayerGenome& layer, const std::string& path);
controller::LayerGenome readLayerGenome(const Reader& r, const json& j, const std::string& path);
json genomeJson(const controller::ControllerGenome& genome);
/// A genome on its own: every layer is valid, and connection end-points lie in the ranges the two layers'
/// shapes give.
controller::ControllerGenome readGenome(const Reader& r, const json& j, const std::string& path);
json layoutJson(const controller::ControllerLayout& layout);
/// A layout that validates.
controller::ControllerLayout readLayout(const Reader& r, const json& j, const std::string& path);
/// The genome has the layout's layers, shape for shape, and (if `checkPairs`) only the layout's connection pairs.
void checkGenomeFitsLayout(const Reader& r, const controller::ControllerGenome& genome,
                           const controller::ControllerLayout& layout, const std::string& path, bool checkPairs);

json trialJson(const evolution::TrialResult& trial);
evolution::TrialResult readTrial(const Reader& r, const json& j, const std::string& path);
json trialsJson(const std::vector<evolution::TrialResult>& trials);
std::vector<evolution::TrialResult> readTrials(const Reader& r, const json& j, const std::string& path);

}  // namespace storage::detail
