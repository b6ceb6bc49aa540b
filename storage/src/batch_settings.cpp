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
    return {{"format", kBatchFormat},
            {"layout", layoutJson(*batch.layout)},
            {"plasticity", plasticityJson(batch.plasticity)},
            {"world", worldJson(batch.context.world)},
            {"task", taskJson(batch.context.task)},
            {"aggregation", toString(batch.aggregation)},
            {"lesioned", lesioned}};
}

BatchSettings batchSettingsFromJson(const nlohmann::json& document, const std::string& source)
{
    const Reader r = fileReader(source, Writer::Tool, kBatchKind);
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
    for (std::size_t i = 0; i < lesioned.size(); ++i)
        settings.lesioned.push_back(asBool(r, lesioned[i], item("lesioned", i)));
    return settings;
}

}  // namespace storage
