// storage/src/output_folder.cpp: manifest, run folders and controller files of a job.
#include "storage/output_folder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/error.h"
#include "storage/atomic_file.h"

namespace storage {

using namespace evolution;

namespace fs = std::filesystem;

namespace {

std::string twoDigits(int value)
{
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "%02d", value);
    return buffer;
}

std::tm utcParts(std::chrono::system_clock::time_point time)
{
    const std::time_t t = std::chrono::system_clock::to_time_t(time);
    std::tm parts{};
    gmtime_r(&t, &parts);
    return parts;
}

/// The JSON types a manifest value of C++ type T may have: integers only for integers, since get<int>()
/// of a float would cast without a range check (undefined for 1e300).
template <typename T>
bool fits(const nlohmann::json& value)
{
    if constexpr (std::is_same_v<T, int>) {
        return value.is_number_integer() && value.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
               value.get<std::int64_t>() <= std::numeric_limits<int>::max() &&
               !(value.is_number_unsigned() && value.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max()));
    } else if constexpr (std::is_same_v<T, std::vector<std::uint64_t>>) {
        if (!value.is_array()) return false;
        for (const nlohmann::json& entry : value)
            if (!entry.is_number_unsigned() && !(entry.is_number_integer() && entry.get<std::int64_t>() >= 0)) return false;
        return true;
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
        if (!value.is_array()) return false;
        for (const nlohmann::json& entry : value)
            if (!entry.is_string()) return false;
        return true;
    } else {
        static_assert(std::is_same_v<T, std::string>);
        return value.is_string();
    }
}

template <typename T>
T required(const nlohmann::json& json, const char* key, const std::string& source)
{
    if (!json.contains(key)) throw common::Error(source + ": " + key + ": missing");
    if (!fits<T>(json.at(key))) throw common::Error(source + ": " + key + ": wrong type (" + json.at(key).type_name() + ")");
    return json.at(key).get<T>();
}

const StageConfig& stageOf(const ExperimentConfig& experiment, int stage)
{
    return experiment.stages[static_cast<std::size_t>(stage)];
}

nlohmann::json number(double value)
{
    // JSON has no NaN; a missing value reads as null.
    return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

} // namespace

nlohmann::json toJson(const Manifest& manifest)
{
    nlohmann::json json;
    json["format"] = "evolve-manifest";
    json["formatVersion"] = kManifestFormatVersion;
    json["programVersion"] = manifest.version;
    json["gitCommit"] = manifest.gitCommit;
    json["startTime"] = manifest.startTime;
    json["endTime"] = manifest.endTime.empty() ? nlohmann::json(nullptr) : nlohmann::json(manifest.endTime);
    json["threads"] = manifest.threads;
    json["ranks"] = manifest.ranks;
    json["commandLine"] = manifest.commandLine;
    json["resumes"] = manifest.resumes;
    json["runSeeds"] = manifest.runSeeds;
    json["baseLayers"] = toJson(manifest.baseLayers);
    json["experiment"] = manifest.experiment;
    return json;
}

Manifest manifestFromJson(const nlohmann::json& json, const std::string& source)
{
    if (!json.is_object()) throw common::Error(source + ": expected a JSON object");
    if (!json.contains("format") || json.at("format") != "evolve-manifest")
        throw common::Error(source + ": format: expected \"evolve-manifest\"");
    if (required<int>(json, "formatVersion", source) != kManifestFormatVersion)
        throw common::Error(source + ": formatVersion: expected " + std::to_string(kManifestFormatVersion));
    Manifest manifest;
    if (!json.contains("experiment") || !json["experiment"].is_object())
        throw common::Error(source + ": experiment: expected an object");
    manifest.experiment = json.at("experiment");
    manifest.baseLayers = baseLayersFromJson(json.contains("baseLayers") ? json.at("baseLayers") : nlohmann::json(), source);
    manifest.runSeeds = required<std::vector<std::uint64_t>>(json, "runSeeds", source);
    manifest.version = required<std::string>(json, "programVersion", source);
    manifest.gitCommit = required<std::string>(json, "gitCommit", source);
    manifest.startTime = required<std::string>(json, "startTime", source);
    if (json.contains("endTime") && json.at("endTime").is_string()) manifest.endTime = json.at("endTime").get<std::string>();
    manifest.threads = required<int>(json, "threads", source);
    manifest.ranks = json.contains("ranks") ? required<int>(json, "ranks", source) : 1;
    manifest.commandLine = required<std::vector<std::string>>(json, "commandLine", source);
    if (json.contains("resumes") && !json.at("resumes").is_array())
        throw common::Error(source + ": resumes: expected a list, got " + json.at("resumes").type_name());
    manifest.resumes = json.value("resumes", nlohmann::json::array());
    return manifest;
}

void saveManifest(const std::string& dir, const Manifest& manifest)
{
    writeFileAtomic((fs::path(dir) / "manifest.json").string(), toJson(manifest).dump(2) + "\n");
}

Manifest loadManifest(const std::string& dir)
{
    const std::string path = (fs::path(dir) / "manifest.json").string();
    return manifestFromJson(parseJsonText(readFile(path), path), path);
}

std::string utcTimestamp(std::chrono::system_clock::time_point time)
{
    const std::tm p = utcParts(time);
    return std::to_string(p.tm_year + 1900) + "-" + twoDigits(p.tm_mon + 1) + "-" + twoDigits(p.tm_mday) + "T" +
           twoDigits(p.tm_hour) + ":" + twoDigits(p.tm_min) + ":" + twoDigits(p.tm_sec) + "Z";
}

std::string defaultOutputFolder(const std::string& experimentName, std::chrono::system_clock::time_point time)
{
    const std::tm p = utcParts(time);
    return "results/" + experimentName + "-" + std::to_string(p.tm_year + 1900) + twoDigits(p.tm_mon + 1) +
           twoDigits(p.tm_mday) + "-" + twoDigits(p.tm_hour) + twoDigits(p.tm_min) + twoDigits(p.tm_sec);
}

void prepareOutputFolder(const std::string& dir, bool force)
{
    std::error_code ec;
    const fs::path path(dir);
    if (fs::exists(path, ec)) {
        if (!fs::is_directory(path, ec)) throw common::Error("--out " + dir + ": exists and is not a folder");
        if (!fs::is_empty(path, ec)) {
            if (!force)
                throw common::Error("--out " + dir +
                                    ": folder exists and is not empty; use --resume DIR to continue it or --force to overwrite");
            // Only what a job writes is removed, so a mistaken --force never empties an unrelated folder.
            removeStaleTemporaries(dir);
            for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
                const std::string name = entry.path().filename().string();
                const bool ours = name == "manifest.json" || name == "summary.json" || name == "summary.csv" ||
                                  name == "figures" || name.rfind("run-", 0) == 0;
                if (ours) fs::remove_all(entry.path(), ec);
                if (ec) throw common::Error("--out " + dir + ": cannot remove " + entry.path().string() + ": " + ec.message());
            }
        }
    }
    const bool created = fs::create_directories(path, ec);
    if (ec) throw common::Error("--out " + dir + ": cannot create the folder: " + ec.message());
    try {
        const std::string probe = (path / ".evolve-write-test").string();
        writeFileAtomic(probe, "");
        fs::remove(probe, ec);
    } catch (const common::Error& e) {
        if (created) fs::remove(path, ec);
        throw common::Error("--out " + dir + ": folder is not writable (" + e.what() + ")");
    }
}

int removeStaleTemporaries(const std::string& dir)
{
    const auto isTemporary = [](const std::string& name) {
        const std::size_t tmp = name.rfind(".tmp.");
        if (tmp == std::string::npos || tmp == 0 || tmp + 5 == name.size()) return false;
        return name.find_first_not_of("0123456789", tmp + 5) == std::string::npos;
    };
    std::vector<fs::path> folders{fs::path(dir)};
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if ((name.rfind("run-", 0) == 0 || name == "figures") && entry.is_directory(ec)) folders.push_back(entry.path());
    }
    if (ec) throw common::Error("cannot list " + dir + ": " + ec.message());
    int removed = 0;
    for (const fs::path& folder : folders) {
        for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
            if (!isTemporary(entry.path().filename().string()) || !entry.is_regular_file(ec)) continue;
            if (!fs::remove(entry.path(), ec) || ec)
                throw common::Error("cannot remove the stale temporary " + entry.path().string() + ": " + ec.message());
            ++removed;
        }
        if (ec) throw common::Error("cannot list " + folder.string() + ": " + ec.message());
    }
    return removed;
}

std::string runFolderPath(const std::string& dir, int run)
{
    char name[32];
    std::snprintf(name, sizeof name, "run-%03d", run);
    return (fs::path(dir) / name).string();
}

std::string checkpointPath(const std::string& runDir) { return (fs::path(runDir) / "checkpoint.json").string(); }
std::string generationsCsvPath(const std::string& runDir) { return (fs::path(runDir) / "generations.csv").string(); }
std::string stageBestPath(const std::string& runDir, int stage)
{
    return (fs::path(runDir) / ("stage-" + std::to_string(stage) + "-best.json")).string();
}

ControllerFile stageControllerFile(const ExperimentConfig& experiment, const StageResult& result)
{
    const StageConfig& stage = stageOf(experiment, result.stage);
    ControllerFile file;
    file.layout = stageLayout(experiment, result.stage);
    file.layoutName = stage.controller;
    file.genome = result.best;
    file.frozen = stage.frozen;
    file.plasticity = experiment.plasticity;
    file.experiment = toJson(experiment);
    file.stage = result.stage;
    file.task = stage.task;
    file.fitness = result.bestFitness;
    file.trialSeeds = result.bestTrialSeeds;
    file.trials = result.bestTrials;
    return file;
}

RunFolderReporter::RunFolderReporter(const ExperimentConfig& experiment, std::string runDir)
    : m_experiment(experiment), m_runDir(std::move(runDir))
{
}

void RunFolderReporter::onStageEnd(const RunState& state, const StageResult& result)
{
    const ControllerFile file = stageControllerFile(m_experiment, result);
    saveController(stageBestPath(m_runDir, result.stage), file);
    if (result.stage + 1 != static_cast<int>(m_experiment.stages.size())) return;
    saveController((fs::path(m_runDir) / "best.json").string(), file);
    for (std::size_t k = 0; k < file.layout.layers.size(); ++k) {
        LayerFile layer;
        layer.spec = file.layout.layers[k];
        layer.genome = file.genome.layers[k];
        layer.provenance = {{"experiment", m_experiment.name}, {"run", state.run},     {"runSeed", state.seed},
                            {"stage", result.stage},           {"stageName", stageOf(m_experiment, result.stage).name},
                            {"fitness", number(result.bestFitness)}};
        saveLayer((fs::path(m_runDir) / ("layer-" + layer.spec.name + ".json")).string(), layer);
    }
}

} // namespace storage
