// study/src/study_plan_conditions.cpp: a study plan of conditions, read strictly, crossed with its grid into jobs,
// and the study folder's study.json.
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "common/error.h"
#include "storage/json_text.h"
#include "storage/presets.h"
#include "storage/user_file.h"
#include "strictjson/reader.h"
#include "study/study_conditions.h"
#include "study/study_plan.h"

namespace study {

namespace {

using nlohmann::json;
using strictjson::child;
using strictjson::item;

constexpr std::size_t kMaxConditions = 10000;
constexpr std::size_t kMaxJobs = 100000;

bool isPreset(const std::string& name)
{
    for (const storage::Preset& p : storage::presets())
        if (p.name == name) return true;
    return false;
}

// A --set text: KEY=VALUE with a non-empty key of path parts (the value is checked when evolve resolves it).
void checkSetting(const strictjson::Reader& reader, const std::string& path, const std::string& setting)
{
    const std::size_t eq = setting.find('=');
    if (eq == std::string::npos || eq == 0 || setting.find_first_of("\n\t") != std::string::npos)
        reader.fail(path, "expected KEY.PATH=VALUE (the text --set takes), got \"" + setting + "\"");
}

// A folder under the study folder: plain names joined by '/', none "." or "..", no leading '/'.
bool plainRelativeFolder(const std::string& folder)
{
    if (folder.empty() || folder.front() == '/' || folder.back() == '/') return false;
    std::size_t start = 0;
    while (start <= folder.size()) {
        const std::size_t slash = std::min(folder.find('/', start), folder.size());
        const std::string part = folder.substr(start, slash - start);
        if (part.empty() || part == "." || part == ".." || part.front() == '.') return false;
        if (start == 0 && (part == "study.json" || part == "logs")) return false;  // the study's own
        for (const char c : part)
            if (static_cast<unsigned char>(c) < 0x20) return false;
        start = slash + 1;
    }
    return true;
}

std::string shortKey(const std::string& key)
{
    const std::size_t dot = key.rfind('.');
    return dot == std::string::npos ? key : key.substr(dot + 1);
}

// The value as a label shows it: a JSON string without its quotes.
std::string labelValue(const std::string& value)
{
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') return value.substr(1, value.size() - 2);
    return value;
}

void checkLabels(const strictjson::Reader& reader, const Study& study)
{
    std::set<std::string> labels, folders;
    for (std::size_t i = 0; i < study.jobs.size(); ++i) {
        const StudyJob& job = study.jobs[i];
        if (!labels.insert(job.label).second) reader.fail("conditions", "two jobs labelled \"" + job.label + "\"");
        if (!folders.insert(job.folder).second)
            reader.fail("conditions",
                        "two jobs in the folder \"" + job.folder +
                            "\" (labels differ only in characters "
                            "a folder name cannot hold): give each condition a distinct label");
    }
    // One folder inside another would put a job inside another job's folder.
    for (const std::string& a : folders)
        for (const std::string& b : folders)
            if (a != b && b.compare(0, a.size() + 1, a + "/") == 0)
                reader.fail("conditions", "the folder \"" + b + "\" is inside the folder \"" + a + "\"");
}

}  // namespace

std::string fileSafe(const std::string& label)
{
    std::string out;
    bool gap = false;
    for (const char c : label) {
        const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
            c == '-' || c == '_';
        if (keep) {
            if (gap && !out.empty()) out += '_';
            out += c;
            gap = false;
        } else {
            gap = true;
        }
    }
    if (out.empty() || out.front() == '.' || out == "logs") out = "job-" + out;
    return out;
}

void expandJobs(Study& study)
{
    study.jobs.clear();
    std::size_t combinations = 1;
    for (const auto& [key, values] : study.grid) combinations *= std::max<std::size_t>(values.size(), 1);
    if (combinations * study.conditions.size() > kMaxJobs)
        throw common::Error("study '" + study.name + "': more than " + std::to_string(kMaxJobs) + " jobs");
    std::map<std::string, std::string> firstJobOf;  // condition label -> its first job's label (what forks take)
    for (const StudyCondition& c : study.conditions) {
        for (std::size_t n = 0; n < combinations; ++n) {
            StudyJob job;
            job.condition = c.label;
            job.label = c.label;
            job.experiment = c.experiment;
            job.experimentIsFile = c.experimentIsFile;
            job.sets = c.sets;
            // The last grid key varies fastest (keys sorted: the JSON reader keeps no other order), as nested loops would.
            std::size_t rest = n;
            std::vector<std::size_t> index(study.grid.size());
            for (std::size_t k = study.grid.size(); k-- > 0;) {
                index[k] = rest % study.grid[k].second.size();
                rest /= study.grid[k].second.size();
            }
            for (std::size_t k = 0; k < study.grid.size(); ++k) {
                const auto& [key, values] = study.grid[k];
                const std::string& value = values[index[k]];
                job.grid.emplace_back(key, value);
                job.sets.push_back(key + "=" + value);
                job.label += " " + shortKey(key) + "=" + labelValue(value);
            }
            job.folder = c.folder.empty() ? fileSafe(job.label)
                : study.grid.empty()      ? c.folder
                                          : c.folder + "/" + fileSafe(job.label.substr(c.label.size() + 1));
            if (!c.forkFrom.empty()) job.forkFrom = firstJobOf.at(c.forkFrom);
            if (!study.world.empty()) job.flags.insert(job.flags.end(), {"--world", study.world});
            job.flags.insert(job.flags.end(), {c.experimentIsFile ? "--config" : "--experiment", c.experiment});
            if (const std::optional<int> runs = c.runs ? c.runs : study.runs)
                job.flags.insert(job.flags.end(), {"--runs", std::to_string(*runs)});
            if (study.seed) job.flags.insert(job.flags.end(), {"--seed", std::to_string(*study.seed)});
            for (const std::string& s : job.sets) job.flags.insert(job.flags.end(), {"--set", s});
            job.flags.insert(job.flags.end(), study.extraFlags.begin(), study.extraFlags.end());
            if (n == 0) firstJobOf[c.label] = job.label;
            study.jobs.push_back(std::move(job));
        }
    }
}

Study parseStudy(const std::string& text, const std::string& source, const std::string& planFolder)
{
    const json root = storage::parseJsonText(text, source);
    const strictjson::Reader reader(source);
    // The reproduction's plans (assets/studies/*.json) have no "format": their own shape, converted.
    if (root.is_object() && !root.contains("format") && root.contains("main"))
        return studyFromReproductionPlan(text, source, {});
    const strictjson::Object top(
        reader, root, "",
        {"format", "version", "name", "description", "world", "runs", "seed", "control", "conditions", "grid"});
    if (strictjson::asString(reader, top.require("format"), "format") != kStudyFormat)
        reader.fail("format", std::string("expected \"") + kStudyFormat + "\"");
    strictjson::asInt(reader, top.require("version"), "version", 1, 1);
    Study study;
    study.name = strictjson::asString(reader, top.require("name"), "name");
    if (study.name.empty()) reader.fail("name", "expected a non-empty name");
    strictjson::read(top, "description", study.description);
    strictjson::read(top, "world", study.world);
    if (top.find("world") != nullptr && study.world.empty())
        reader.fail("world", "expected a world profile name or file (leave the key out for each experiment's own)");
    if (const json* runs = top.find("runs")) study.runs = strictjson::asInt(reader, *runs, "runs", 1, 100000);
    if (const json* seed = top.find("seed")) study.seed = strictjson::asUint64(reader, *seed, "seed");
    strictjson::read(top, "control", study.control);

    const json& list = strictjson::asList(reader, top.require("conditions"), "conditions", kMaxConditions);
    if (list.empty()) reader.fail("conditions", "expected at least one condition");
    std::set<std::string> labels;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = item("conditions", i);
        const strictjson::Object o(reader, list[i], path, {"label", "experiment", "set", "folder", "forkFrom", "runs"});
        StudyCondition c;
        c.label = strictjson::asString(reader, o.require("label"), o.path("label"));
        if (c.label.empty() || c.label.find_first_of("\n\t") != std::string::npos)
            reader.fail(o.path("label"), "expected a non-empty label on one line");
        if (!labels.insert(c.label).second) reader.fail(o.path("label"), "\"" + c.label + "\" twice");
        const std::string experiment = strictjson::asString(reader, o.require("experiment"), o.path("experiment"));
        const bool looksLikeFile = experiment.find('/') != std::string::npos ||
            (experiment.size() > 5 && experiment.substr(experiment.size() - 5) == ".json");
        if (looksLikeFile) {
            c.experimentIsFile = true;
            const std::filesystem::path file(experiment);
            // Absolute, so the study's jobs do not depend on where `study run` is started.
            c.experiment = file.is_absolute()
                ? experiment
                : std::filesystem::absolute(std::filesystem::path(planFolder) / file).lexically_normal().string();
        } else if (isPreset(experiment)) {
            c.experiment = experiment;
        } else {
            reader.fail(o.path("experiment"),
                        "expected a preset name (evolve --list) or an experiment file (a path "
                        "with a '/' or ending in .json), got \"" +
                            experiment + "\"");
        }
        if (const json* sets = o.find("set")) {
            c.sets = strictjson::asStringList(reader, *sets, o.path("set"));
            for (std::size_t k = 0; k < c.sets.size(); ++k) checkSetting(reader, item(o.path("set"), k), c.sets[k]);
        }
        if (const json* folder = o.find("folder")) {
            c.folder = strictjson::asString(reader, *folder, o.path("folder"));
            if (!plainRelativeFolder(c.folder))
                reader.fail(o.path("folder"), "expected a relative folder of plain names (no '.', '..', leading '.')");
        }
        if (const json* fork = o.find("forkFrom")) {
            c.forkFrom = strictjson::asString(reader, *fork, o.path("forkFrom"));
            if (!labels.count(c.forkFrom) || c.forkFrom == c.label)
                reader.fail(o.path("forkFrom"), "expected an earlier condition's label, got \"" + c.forkFrom + "\"");
        }
        if (const json* runs = o.find("runs")) c.runs = strictjson::asInt(reader, *runs, o.path("runs"), 1, 100000);
        study.conditions.push_back(std::move(c));
    }
    if (!study.control.empty() && !labels.count(study.control))
        reader.fail("control", "expected one of the conditions' labels, got \"" + study.control + "\"");

    if (const json* grid = top.find("grid")) {
        if (!grid->is_object())
            reader.fail("grid", "expected an object of key: [values], got " + strictjson::describe(*grid));
        for (auto it = grid->begin(); it != grid->end(); ++it) {
            const std::string path = child("grid", it.key());
            checkSetting(reader, path, it.key() + "=x");
            std::vector<std::string> values = strictjson::asStringList(reader, it.value(), path);
            if (values.empty()) reader.fail(path, "expected at least one value (the text --set takes after '=')");
            std::set<std::string> seen;
            for (std::size_t k = 0; k < values.size(); ++k) {
                if (!seen.insert(values[k]).second) reader.fail(item(path, k), "\"" + values[k] + "\" twice");
                checkSetting(reader, item(path, k), it.key() + "=" + values[k]);
            }
            study.grid.emplace_back(it.key(), std::move(values));
        }
        if (study.grid.empty()) reader.fail("grid", "expected at least one key (leave \"grid\" out for none)");
        for (const StudyCondition& c : study.conditions)
            if (!c.forkFrom.empty()) reader.fail("grid", "a grid cannot cross a condition that forks another");
    }
    expandJobs(study);
    checkLabels(reader, study);
    return study;
}

Study loadStudy(const std::string& path)
{
    const std::string folder = std::filesystem::path(path).parent_path().string();
    return parseStudy(storage::readUserFile(path, storage::FileKind::StudyPlan), path, folder.empty() ? "." : folder);
}

Study studyFromReproductionPlan(const std::string& text, const std::string& source, ReproductionSelection selection)
{
    const StudyPlan plan = parseStudyPlan(text, source);
    Study study;
    study.name = plan.name;
    study.description = plan.description;
    study.world = plan.world;
    for (const MainJob& job : plan.main) {
        StudyCondition c;
        c.label = job.folder;
        c.experiment = job.experiment;
        c.folder = "main/" + job.folder;
        c.forkFrom = job.forkFrom;
        study.conditions.push_back(std::move(c));
    }
    if (selection.sensitivity) {
        const std::size_t count = selection.tiny ? static_cast<std::size_t>(plan.tinyVariants) : plan.variants.size();
        for (std::size_t i = 0; i < count; ++i) {
            const SensitivityVariant& v = plan.variants[i];
            for (const std::string& preset : plan.presetsOf(v)) {
                StudyCondition c;
                c.label = preset + "-" + v.label;
                c.experiment = preset;
                c.folder = "sensitivity/" + c.label;
                c.runs = selection.sensitivityRuns;
                // A variant's evolve flags as the --set texts evolve makes of them (--mutation-rate X edits
                // ga.mutationRate, as evolve's own flag does).
                for (std::size_t k = 0; k < v.flags.size(); ++k) {
                    const bool pair = k + 1 < v.flags.size();
                    if (pair && v.flags[k] == "--set") {
                        c.sets.push_back(v.flags[++k]);
                    } else if (pair && v.flags[k] == "--mutation-rate") {
                        c.sets.push_back("ga.mutationRate=" + v.flags[++k]);
                    } else {
                        throw common::Error(source + ": sensitivity.variants[" + std::to_string(i) +
                                            "].flags: expected --set KEY=VALUE or --mutation-rate X, got \"" +
                                            v.flags[k] + "\"");
                    }
                }
                study.conditions.push_back(std::move(c));
            }
        }
    }
    expandJobs(study);
    checkLabels(strictjson::Reader(source), study);
    return study;
}

json studyJson(const Study& study)
{
    json jobs = json::array();
    for (const StudyJob& job : study.jobs) {
        json grid = json::object();
        for (const auto& [key, value] : job.grid) grid[key] = value;
        jobs.push_back({{"label", job.label},
                        {"folder", job.folder},
                        {"condition", job.condition},
                        {"experiment", job.experiment},
                        {"experimentIsFile", job.experimentIsFile},
                        {"sets", job.sets},
                        {"grid", grid},
                        {"flags", job.flags},
                        {"forkFrom", job.forkFrom}});
    }
    return {{"format", kStudyFolderFormat},
            {"version", 1},
            {"name", study.name},
            {"description", study.description},
            {"control", study.control.empty() ? json(nullptr) : json(study.control)},
            {"extraFlags", study.extraFlags},
            {"runFlags", study.runFlags},
            {"jobs", jobs}};
}

Study studyFromJson(const std::string& text, const std::string& source)
{
    const json root = storage::parseJsonText(text, source);
    const strictjson::Reader reader(source, strictjson::Writer::Tool);
    const strictjson::Object top(
        reader, root, "", {"format", "version", "name", "description", "control", "extraFlags", "runFlags", "jobs"});
    if (strictjson::asString(reader, top.require("format"), "format") != kStudyFolderFormat)
        reader.fail("format", std::string("expected \"") + kStudyFolderFormat + "\"");
    strictjson::asInt(reader, top.require("version"), "version", 1, 1);
    Study study;
    study.name = strictjson::asString(reader, top.require("name"), "name");
    study.description = strictjson::asString(reader, top.require("description"), "description");
    if (const json& control = top.require("control"); !control.is_null())
        study.control = strictjson::asString(reader, control, "control");
    study.extraFlags = strictjson::asStringList(reader, top.require("extraFlags"), "extraFlags");
    study.runFlags = strictjson::asStringList(reader, top.require("runFlags"), "runFlags");
    for (const std::string& flag : study.runFlags)
        if (flag != "--no-plot" && flag != "--no-report") reader.fail("runFlags", "expected --no-plot or --no-report");
    const json& jobs = strictjson::asList(reader, top.require("jobs"), "jobs", kMaxJobs);
    if (jobs.empty()) reader.fail("jobs", "expected at least one job");
    std::set<std::string> labels;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        const strictjson::Object o(
            reader, jobs[i], item("jobs", i),
            {"label", "folder", "condition", "experiment", "experimentIsFile", "sets", "grid", "flags", "forkFrom"});
        StudyJob job;
        job.label = strictjson::asString(reader, o.require("label"), o.path("label"));
        job.folder = strictjson::asString(reader, o.require("folder"), o.path("folder"));
        if (!plainRelativeFolder(job.folder))
            reader.fail(o.path("folder"), "expected a relative folder of plain names");
        job.condition = strictjson::asString(reader, o.require("condition"), o.path("condition"));
        job.experiment = strictjson::asString(reader, o.require("experiment"), o.path("experiment"));
        job.experimentIsFile = strictjson::asBool(reader, o.require("experimentIsFile"), o.path("experimentIsFile"));
        job.sets = strictjson::asStringList(reader, o.require("sets"), o.path("sets"));
        const json& grid = o.require("grid");
        if (!grid.is_object()) reader.fail(o.path("grid"), "expected an object");
        for (auto it = grid.begin(); it != grid.end(); ++it)
            job.grid.emplace_back(it.key(), strictjson::asString(reader, it.value(), child(o.path("grid"), it.key())));
        job.flags = strictjson::asStringList(reader, o.require("flags"), o.path("flags"), 100000);
        job.forkFrom = strictjson::asString(reader, o.require("forkFrom"), o.path("forkFrom"));
        if (!job.forkFrom.empty() && !labels.count(job.forkFrom))
            reader.fail(o.path("forkFrom"), "expected an earlier job's label, got \"" + job.forkFrom + "\"");
        labels.insert(job.label);
        study.jobs.push_back(std::move(job));
    }
    checkLabels(reader, study);
    return study;
}

}  // namespace study
