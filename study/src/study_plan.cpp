// study/src/study_plan.cpp: the study configuration, parsed strictly.
#include "study/study_plan.h"

#include <algorithm>
#include <cstdint>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/json_text.h"
#include "storage/user_file.h"

namespace study {

namespace {

using nlohmann::json;

/// Strict access to one JSON object: every key looked up must be there, and finish() refuses the rest.
class ObjectReader {
public:
    ObjectReader(const json& j, std::string source, std::string path)
        : m_json(j), m_source(std::move(source)), m_path(std::move(path))
    {
        if (!j.is_object()) fail("expected an object");
    }

    const json& at(const std::string& key)
    {
        m_seen.insert(key);
        const auto it = m_json.find(key);
        if (it == m_json.end()) throw common::Error(m_source + ": missing key '" + keyPath(key) + "'");
        return *it;
    }

    bool has(const std::string& key) const { return m_json.contains(key); }

    std::string string(const std::string& key)
    {
        const json& v = at(key);
        if (!v.is_string()) fail(key, "expected a string");
        return v.get<std::string>();
    }

    std::int64_t integer(const std::string& key, std::int64_t min)
    {
        const json& v = at(key);
        if (!v.is_number_integer() && !v.is_number_unsigned()) fail(key, "expected an integer");
        if (v.is_number_unsigned() ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)
                                   : v.get<std::int64_t>() < min)
            fail(key, "expected an integer >= " + std::to_string(min));
        return v.get<std::int64_t>();
    }

    std::vector<std::string> strings(const std::string& key)
    {
        const json& v = at(key);
        if (!v.is_array()) fail(key, "expected a list of strings");
        std::vector<std::string> out;
        for (const json& item : v) {
            if (!item.is_string()) fail(key, "expected a list of strings");
            out.push_back(item.get<std::string>());
        }
        return out;
    }

    /// Refuses keys not looked up, to catch typos.
    void finish() const
    {
        for (const auto& [key, value] : m_json.items())
            if (!m_seen.count(key)) throw common::Error(m_source + ": unknown key '" + keyPath(key) + "'");
    }

    std::string keyPath(const std::string& key) const { return m_path.empty() ? key : m_path + "." + key; }

    [[noreturn]] void fail(const std::string& key, const std::string& what) const
    {
        throw common::Error(m_source + ": " + keyPath(key) + ": " + what);
    }

private:
    [[noreturn]] void fail(const std::string& what) const
    {
        throw common::Error(m_source + ": " + (m_path.empty() ? std::string("top level") : m_path) + ": " + what);
    }

    const json& m_json;
    std::string m_source;
    std::string m_path;
    std::set<std::string> m_seen;
};

std::string item(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

const json& list(ObjectReader& r, const std::string& key)
{
    const json& v = r.at(key);
    if (!v.is_array()) r.fail(key, "expected a list");
    return v;
}

} // namespace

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
    ObjectReader top(root, source, "");
    StudyPlan plan;
    plan.name = top.string("name");
    plan.description = top.string("description");
    plan.world = top.string("world");
    if (plan.world.empty()) top.fail("world", "expected a world profile name or file");

    const json& mainList = list(top, "main");
    std::set<std::string> folders;
    for (std::size_t i = 0; i < mainList.size(); ++i) {
        ObjectReader r(mainList[i], source, item("main", i));
        MainJob job;
        job.folder = r.string("folder");
        job.experiment = r.string("experiment");
        if (r.has("forkFrom")) {
            job.forkFrom = r.string("forkFrom");
            if (!folders.count(job.forkFrom)) r.fail("forkFrom", "'" + job.forkFrom + "' is not an earlier main folder");
        }
        if (job.folder.empty() || job.folder.find('/') != std::string::npos)
            r.fail("folder", "expected a folder name without '/'");
        if (!folders.insert(job.folder).second) r.fail("folder", "'" + job.folder + "' twice");
        r.finish();
        plan.main.push_back(job);
    }

    ObjectReader sens(top.at("sensitivity"), source, "sensitivity");
    plan.sensitivityPresets = sens.strings("presets");
    const json& variantList = list(sens, "variants");
    std::set<std::string> labels;
    for (std::size_t i = 0; i < variantList.size(); ++i) {
        ObjectReader r(variantList[i], source, item("sensitivity.variants", i));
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
        r.finish();
        plan.variants.push_back(v);
    }
    plan.tableOrder = sens.strings("tableOrder");
    std::vector<std::string> sortedOrder = plan.tableOrder;
    std::sort(sortedOrder.begin(), sortedOrder.end());
    if (sortedOrder != std::vector<std::string>(labels.begin(), labels.end()))
        sens.fail("tableOrder", "expected every variant's label once");
    plan.tinyVariants = static_cast<int>(sens.integer("tinyVariants", 0));
    if (plan.tinyVariants > static_cast<int>(plan.variants.size()))
        sens.fail("tinyVariants", "expected at most " + std::to_string(plan.variants.size()) + " (the variants)");
    sens.finish();

    ObjectReader traces(top.at("traces"), source, "traces");
    plan.traceSeed = static_cast<std::uint64_t>(traces.integer("seed", 0));
    plan.traceTrials = static_cast<int>(traces.integer("trials", 1));
    if (plan.traceTrials > 10000) traces.fail("trials", "expected 1..10000");
    traces.finish();

    ObjectReader claims(top.at("claims"), source, "claims");
    const json& experimentList = list(claims, "experiments");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < experimentList.size(); ++i) {
        ObjectReader r(experimentList[i], source, item("claims.experiments", i));
        ExperimentClaim c;
        c.id = r.string("id");
        c.preset = r.string("preset");
        c.stage = static_cast<int>(r.integer("stage", 0));
        if (c.stage > 1000) r.fail("stage", "expected 0..1000");
        c.task = r.string("task");
        if (c.task != "photo-free" && c.task != "photo-obstacles" && c.task != "learning" && c.task != "learning-biased")
            r.fail("task", "expected \"photo-free\", \"photo-obstacles\", \"learning\" or \"learning-biased\", got \"" +
                               c.task + "\"");
        c.retest = r.string("retest");
        c.paper = r.string("paper");
        if (c.id.empty() || !ids.insert(c.id).second) r.fail("id", "expected a new, non-empty id, got '" + c.id + "'");
        if (c.preset.empty()) r.fail("preset", "expected a preset name");
        if (c.retest.empty()) r.fail("retest", "expected a re-test name");
        r.finish();
        plan.experimentClaims.push_back(c);
    }
    const json& comparisonList = list(claims, "comparisons");
    ids.clear();
    for (std::size_t i = 0; i < comparisonList.size(); ++i) {
        ObjectReader r(comparisonList[i], source, item("claims.comparisons", i));
        ComparisonClaim c;
        c.id = r.string("id");
        c.paper = r.string("paper");
        if (c.id.empty() || !ids.insert(c.id).second) r.fail("id", "expected a new, non-empty id, got '" + c.id + "'");
        r.finish();
        plan.comparisonClaims.push_back(c);
    }
    claims.finish();

    plan.referenceSeed = static_cast<std::uint64_t>(top.integer("referenceSeed", 0));
    top.finish();
    return plan;
}

StudyPlan loadStudyPlan(const std::string& path) { return parseStudyPlan(storage::readUserFile(path, storage::FileKind::StudyPlan), path); }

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

} // namespace study
