// storage/src/batch_settings.cpp: an evaluation batch's settings, written and parsed strictly.
#include "storage/batch_settings.h"

#include <string>

#include "json_reader.h"

namespace storage {

using namespace evolution;
using namespace detail;

namespace {

constexpr const char* kBatchFormat = "layered-evolution-batch";

}  // namespace

nlohmann::json batchSettingsToJson(const EvaluationBatch& batch)
{
    json lesioned = json::array();
    for (bool l : batch.lesioned) lesioned.push_back(l);
    json settings = {{"format", kBatchFormat},
                     {"layout", layoutJson(*batch.layout)},
                     {"plasticity", plasticityJson(batch.plasticity)},
                     {"world", worldJson(batch.context.world)},
                     {"task", taskJson(batch.context.task)},
                     {"aggregation", toString(batch.aggregation)},
                     {"lesioned", lesioned}};
    // Only when the run loop counts a new layer's driving steps (its census), so other batches read as before.
    if (batch.context.countedDrivers != 0) settings["countedDrivers"] = batch.context.countedDrivers;
    return settings;
}

BatchSettings batchSettingsFromJson(const nlohmann::json& document, const std::string& source)
{
    const Reader r = fileReader(source, Writer::Tool, kBatchKind);
    const Object o(r, document, "",
                   {"format", "layout", "plasticity", "world", "task", "aggregation", "lesioned", "countedDrivers"});
    if (asString(r, o.require("format"), "format") != kBatchFormat)
        r.fail("format", std::string("expected \"") + kBatchFormat + "\"");
    BatchSettings settings;
    settings.layout = readLayout(r, o.require("layout"), "layout");
    settings.plasticity = readPlasticity(r, o.require("plasticity"), "plasticity");
    settings.context.world = readWorld(r, o.require("world"), "world");
    settings.context.task = readTask(r, o.require("task"), "task");
    settings.aggregation = asEnum(r, o.require("aggregation"), "aggregation", kAggregations);
    read(o, "countedDrivers", settings.context.countedDrivers);
    const json& lesioned = asList(r, o.require("lesioned"), "lesioned", kMaxListEntries);
    for (std::size_t i = 0; i < lesioned.size(); ++i)
        settings.lesioned.push_back(asBool(r, lesioned[i], item("lesioned", i)));
    return settings;
}

}  // namespace storage
