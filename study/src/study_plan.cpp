// study/src/study_plan.cpp: the study configuration, parsed strictly.
#include "study/study_plan.h"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <initializer_list>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "strictjson/reader.h"

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/json_text.h"
#include "storage/user_file.h"

namespace study {

namespace {

using nlohmann::json;

/// One object of the plan through the project's strict reader (strictjson): its keys are checked on construction,
/// and every value's message names the key path and what was expected.
class PlanObject {
public:
    PlanObject(const strictjson::Reader& reader, const json& j, const std::string& path,
               std::initializer_list<const char*> keys)
        : m_object(reader, j, path, keys)
    {}

    const json& at(const char* key) const { return m_object.require(key); }
    bool has(const char* key) const { return m_object.find(key) != nullptr; }
    std::string string(const char* key) const
    {
        return strictjson::asString(m_object.reader(), at(key), m_object.path(key));
    }
    std::int64_t integer(const char* key, std::int64_t min, std::int64_t max = INT64_MAX) const
    {
        return strictjson::asInt64(m_object.reader(), at(key), m_object.path(key), min, max);
    }
    std::vector<std::string> strings(const char* key) const
    {
        return strictjson::asStringList(m_object.reader(), at(key), m_object.path(key));
    }
    const json& list(const char* key) const
    {
        return strictjson::asList(m_object.reader(), at(key), m_object.path(key), kMaxEntries);
    }
    [[noreturn]] void fail(const char* key, const std::string& what) const
    {
        m_object.reader().fail(m_object.path(key), what);
    }

private:
    static constexpr std::size_t kMaxEntries = 10000;
    strictjson::Object m_object;
};

using strictjson::item;

}  // namespace

std::vector<SensitivityVariant> StudyPlan::variantsInTableOrder() const
{
    std::vector<SensitivityVariant> out;
    for (const std::string& label : tableOrder)
        for (const SensitivityVariant& v : variants)
            if (v.label == label) out.push_back(v);
    return out;
}

const std::string& StudyPlan::comparisonClaim(const std::string& id) const
{
    for (const ComparisonClaim& c : comparisonClaims)
        if (c.id == id) return c.paper;
    throw common::Error("study plan '" + name + "': claims.comparisons: no claim for '" + id + "'");
}

const std::vector<std::string>& StudyPlan::presetsOf(const SensitivityVariant& variant) const
{
    return variant.presets.empty() ? sensitivityPresets : variant.presets;
}

StudyPlan parseStudyPlan(const std::string& text, const std::string& source)
{
    const json root = storage::parseJsonText(text, source);
    const strictjson::Reader reader(source);
    const PlanObject top(reader, root, "",
                         {"name", "description", "world", "main", "sensitivity", "traces", "claims", "referenceSeed"});
    StudyPlan plan;
    plan.name = top.string("name");
    plan.description = top.string("description");
    plan.world = top.string("world");
    if (plan.world.empty()) top.fail("world", "expected a world profile name or file");

    const json& mainList = top.list("main");
    std::set<std::string> folders;
    for (std::size_t i = 0; i < mainList.size(); ++i) {
        const PlanObject r(reader, mainList[i], item("main", i), {"folder", "experiment", "forkFrom"});
        MainJob job;
        job.folder = r.string("folder");
        job.experiment = r.string("experiment");
        if (r.has("forkFrom")) {
            job.forkFrom = r.string("forkFrom");
            if (!folders.count(job.forkFrom))
                r.fail("forkFrom", "'" + job.forkFrom + "' is not an earlier main folder");
        }
        if (job.folder.empty() || job.folder.find('/') != std::string::npos)
            r.fail("folder", "expected a folder name without '/'");
        if (!folders.insert(job.folder).second) r.fail("folder", "'" + job.folder + "' twice");
        plan.main.push_back(job);
    }

    const PlanObject sens(reader, top.at("sensitivity"), "sensitivity",
                          {"presets", "tinyVariants", "variants", "tableOrder"});
    plan.sensitivityPresets = sens.strings("presets");
    const json& variantList = sens.list("variants");
    std::set<std::string> labels;
    for (std::size_t i = 0; i < variantList.size(); ++i) {
        const PlanObject r(reader, variantList[i], item("sensitivity.variants", i),
                           {"label", "flags", "description", "presets"});
        SensitivityVariant v;
        v.label = r.string("label");
        v.flags = r.strings("flags");
        v.description = r.string("description");
        if (r.has("presets")) {
            v.presets = r.strings("presets");
            if (v.presets.empty()) r.fail("presets", "expected at least one preset (leave the key out for all)");
            for (const std::string& preset : v.presets)
                if (std::find(plan.sensitivityPresets.begin(), plan.sensitivityPresets.end(), preset) ==
                    plan.sensitivityPresets.end())
                    r.fail("presets", "'" + preset + "' is not one of sensitivity.presets");
        }
        if (v.label.empty() || v.label.find('/') != std::string::npos)
            r.fail("label", "expected a folder name without '/'");
        if (!labels.insert(v.label).second) r.fail("label", "'" + v.label + "' twice");
        // The shell gets the flags as tab-separated words.
        for (const std::string& flag : v.flags)
            if (flag.empty() || flag.find_first_of("\t\n") != std::string::npos)
                r.fail("flags", "expected non-empty words without tabs or newlines");
        plan.variants.push_back(v);
    }
    plan.tableOrder = sens.strings("tableOrder");
    std::vector<std::string> sortedOrder = plan.tableOrder;
    std::sort(sortedOrder.begin(), sortedOrder.end());
    if (sortedOrder != std::vector<std::string>(labels.begin(), labels.end()))
        sens.fail("tableOrder", "expected every variant's label once");
    plan.tinyVariants = static_cast<int>(sens.integer("tinyVariants", 0, INT_MAX));
    if (plan.tinyVariants > static_cast<int>(plan.variants.size()))
        sens.fail("tinyVariants", "expected at most " + std::to_string(plan.variants.size()) + " (the variants)");

    const PlanObject traces(reader, top.at("traces"), "traces", {"seed", "trials"});
    plan.traceSeed = static_cast<std::uint64_t>(traces.integer("seed", 0));
    plan.traceTrials = static_cast<int>(traces.integer("trials", 1, 10000));

    const PlanObject claims(reader, top.at("claims"), "claims", {"experiments", "comparisons"});
    const json& experimentList = claims.list("experiments");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < experimentList.size(); ++i) {
        const PlanObject r(reader, experimentList[i], item("claims.experiments", i),
                           {"id", "preset", "stage", "task", "retest", "paper"});
        ExperimentClaim c;
        c.id = r.string("id");
        c.preset = r.string("preset");
        c.stage = static_cast<int>(r.integer("stage", 0, 1000));
        c.task = r.string("task");
        if (c.task != "photo-free" && c.task != "photo-obstacles" && c.task != "learning" &&
            c.task != "learning-biased")
            r.fail("task",
                   "expected \"photo-free\", \"photo-obstacles\", \"learning\" or \"learning-biased\", got \"" +
                       c.task + "\"");
        c.retest = r.string("retest");
        c.paper = r.string("paper");
        if (c.id.empty() || !ids.insert(c.id).second) r.fail("id", "expected a new, non-empty id, got '" + c.id + "'");
        if (c.preset.empty()) r.fail("preset", "expected a preset name");
        if (c.retest.empty()) r.fail("retest", "expected a re-test name");
        plan.experimentClaims.push_back(c);
    }
    const json& comparisonList = claims.list("comparisons");
    ids.clear();
    for (std::size_t i = 0; i < comparisonList.size(); ++i) {
        const PlanObject r(reader, comparisonList[i], item("claims.comparisons", i), {"id", "paper"});
        ComparisonClaim c;
        c.id = r.string("id");
        c.paper = r.string("paper");
        if (c.id.empty() || !ids.insert(c.id).second) r.fail("id", "expected a new, non-empty id, got '" + c.id + "'");
        plan.comparisonClaims.push_back(c);
    }

    plan.referenceSeed = static_cast<std::uint64_t>(top.integer("referenceSeed", 0));
    return plan;
}

StudyPlan loadStudyPlan(const std::string& path)
{
    return parseStudyPlan(storage::readUserFile(path, storage::FileKind::StudyPlan), path);
}

std::string studyPlanLines(const StudyPlan& plan, const std::string& out, bool tiny, bool sensitivity)
{
    std::ostringstream lines;
    lines << "world\t" << plan.world << '\n';
    for (const MainJob& job : plan.main) {
        lines << "main\t" << out << "/main/" << job.folder << '\t' << job.experiment;
        if (!job.forkFrom.empty()) lines << '\t' << out << "/main/" << job.forkFrom;
        lines << '\n';
    }
    if (sensitivity) {
        const std::size_t count = tiny ? static_cast<std::size_t>(plan.tinyVariants) : plan.variants.size();
        for (std::size_t i = 0; i < count; ++i) {
            const SensitivityVariant& v = plan.variants[i];
            for (const std::string& preset : plan.presetsOf(v)) {
                lines << "sensitivity\t" << out << "/sensitivity/" << preset << '-' << v.label << '\t' << preset;
                for (const std::string& flag : v.flags) lines << '\t' << flag;
                lines << '\n';
            }
        }
    }
    lines << "trace\t" << plan.traceSeed << '\t' << plan.traceTrials << '\n';
    return lines.str();
}

}  // namespace study
