// report/inputs.cpp: bare folders or a study folder's study.json, checked before anything is read or written.
#include "report/inputs.h"

#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "storage/json_text.h"
#include "storage/user_file.h"

namespace report {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string inQuotes(const std::string& text) { return "\"" + text + "\""; }

/// A job's folder stays inside the study folder: relative, no "..".
bool insideStudy(const std::string& folder)
{
    const fs::path p(folder);
    if (folder.empty() || p.is_absolute()) return false;
    for (const fs::path& part : p)
        if (part == "..") return false;
    return true;
}

}  // namespace

bool isStudyFolder(const std::string& dir)
{
    std::error_code ec;
    return fs::is_regular_file(fs::path(dir) / "study.json", ec);
}

ReportInputs loadStudyInputs(const std::string& studyDir)
{
    const std::string file = (fs::path(studyDir) / "study.json").string();
    const json plan = storage::parseJsonText(storage::readUserFile(file, storage::FileKind::StudyPlan), file);
    const auto fail = [&](const std::string& path, const std::string& what) {
        throw common::Error(file + ": " + path + (path.empty() ? "" : ": ") + what);
    };
    if (!plan.is_object()) fail("", "expected an object (a study folder's study.json)");
    ReportInputs inputs;
    inputs.studyDir = studyDir;
    if (plan.contains("name")) {
        if (!plan.at("name").is_string()) fail("name", "expected a string");
        inputs.study = plan.at("name").get<std::string>();
    }
    if (inputs.study.empty()) inputs.study = fs::path(studyDir).lexically_normal().filename().string();
    if (inputs.study.empty()) inputs.study = "study";
    if (!plan.contains("jobs") || !plan.at("jobs").is_array() || plan.at("jobs").empty())
        fail("jobs", "expected a non-empty list of {\"label\", \"folder\"}");
    std::set<std::string> labels, folders;
    const json& jobs = plan.at("jobs");
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        const std::string at = "jobs[" + std::to_string(i) + "]";
        const json& job = jobs[i];
        if (!job.is_object()) fail(at, "expected an object with \"label\" and \"folder\"");
        for (const char* key : {"label", "folder"})
            if (!job.contains(key) || !job.at(key).is_string() || job.at(key).get<std::string>().empty())
                fail(at + "." + key, "expected a non-empty string");
        const std::string label = job.at("label").get<std::string>();
        const std::string folder = job.at("folder").get<std::string>();
        if (!labels.insert(label).second) fail(at + ".label", inQuotes(label) + " given twice; expected unique labels");
        if (!insideStudy(folder))
            fail(at + ".folder", inQuotes(folder) + ": expected a relative path inside the study folder");
        if (!folders.insert(fs::path(folder).lexically_normal().string()).second)
            fail(at + ".folder", inQuotes(folder) + " given twice; expected a folder per job");
        inputs.labels.push_back(label);
        inputs.dirs.push_back((fs::path(studyDir) / folder).string());
    }
    if (plan.contains("control") && !plan.at("control").is_null()) {
        if (!plan.at("control").is_string()) fail("control", "expected a string, one of the jobs' labels");
        inputs.control = plan.at("control").get<std::string>();
        if (!labels.count(inputs.control))
            fail("control", inQuotes(inputs.control) + ": expected one of the jobs' labels");
    }
    return inputs;
}

ReportInputs resolveInputs(const std::vector<std::string>& args, const std::vector<std::string>& labels,
                           const std::string& control)
{
    if (args.empty()) throw common::Error("expected at least one evolve output folder or a study folder");
    for (const std::string& dir : args)
        if (!fs::is_directory(dir)) throw common::Error(dir + ": not a folder (expected an evolve output folder)");
    ReportInputs inputs;
    if (args.size() == 1 && isStudyFolder(args[0])) {
        if (!labels.empty())
            throw common::Error("--label: " + args[0] + " is a study folder, whose labels come from its study.json");
        inputs = loadStudyInputs(args[0]);
        if (!control.empty()) inputs.control = control;
    } else {
        for (const std::string& dir : args)
            if (isStudyFolder(dir))
                throw common::Error(dir + ": a study folder (study.json); give it alone (report " + dir + ")");
        inputs.dirs = args;
        inputs.labels = labels;
        inputs.control = control;
        if (!labels.empty() && labels.size() != args.size())
            throw common::Error("--label given " + std::to_string(labels.size()) + " times for " +
                                std::to_string(args.size()) + " folders: expected one per folder, in their order");
    }
    // One folder twice would be rank-tested against itself: refused, links and ./ included.
    std::vector<fs::path> real;
    for (const std::string& dir : inputs.dirs) {
        std::error_code ec;
        const fs::path canonical = fs::canonical(dir, ec);
        if (ec) throw common::Error(dir + ": not a folder (expected an evolve output folder)");
        for (std::size_t j = 0; j < real.size(); ++j)
            if (real[j] == canonical)
                throw common::Error(inputs.dirs[j] + " and " + dir + " are the same folder (" + canonical.string() +
                                    "): expected each folder once");
        real.push_back(canonical);
    }
    return inputs;
}

}  // namespace report
