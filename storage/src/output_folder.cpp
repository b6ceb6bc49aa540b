// storage/src/output_folder.cpp: the output folder of a job: its path, run folders and controller files.
#include "storage/output_folder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <system_error>
#include <utility>
#include <vector>

#include "common/error.h"
#include "storage/atomic_file.h"
#include "storage/experiment_file.h"
#include "storage/json_text.h"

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

const StageConfig& stageOf(const ExperimentConfig& experiment, int stage)
{
    return experiment.stages[static_cast<std::size_t>(stage)];
}

} // namespace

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

FolderLock prepareOutputFolder(const std::string& dir, bool force)
{
    std::error_code ec;
    const fs::path path(dir);
    const std::string what = "--out " + dir;
    const std::string notEmpty = what + ": folder exists and is not empty; use --resume DIR to continue it or --force to overwrite";
    const auto emptyButTheLock = [&] {
        for (const fs::directory_entry& entry : fs::directory_iterator(path, ec))
            if (entry.path().filename() != kLockFileName) return false;
        return true;
    };
    if (fs::exists(path, ec)) {
        if (!fs::is_directory(path, ec)) throw common::Error(what + ": exists and is not a folder");
        // Refused before anything is written, unless a job's lock file says it may be one running there now.
        if (!force && !fs::exists(path / kLockFileName, ec) && !emptyButTheLock()) throw common::Error(notEmpty);
    }
    fs::create_directories(path, ec);
    if (ec) throw common::Error(what + ": cannot create the folder: " + ec.message());
    // The lock comes before anything is written or removed, so two jobs never share the folder; emptiness
    // is judged again under it.
    FolderLock lock(dir, what);
    if (!emptyButTheLock()) {
        if (!force) throw common::Error(notEmpty);
        // Only what a job writes is removed, so a mistaken --force never empties an unrelated folder.
        removeStaleTemporaries(dir);
        for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
            const std::string name = entry.path().filename().string();
            const bool ours = name == "manifest.json" || name == "summary.json" || name == "summary.csv" ||
                              name == "figures" || name.rfind("run-", 0) == 0;
            if (ours) fs::remove_all(entry.path(), ec);
            if (ec) throw common::Error(what + ": cannot remove " + entry.path().string() + ": " + ec.message());
        }
    }
    try {
        const std::string probe = (path / ".evolve-write-test").string();
        writeFileAtomic(probe, "");
        fs::remove(probe, ec);
    } catch (const common::Error& e) {
        throw common::Error(what + ": folder is not writable (" + e.what() + ")");
    }
    return lock;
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
                            {"fitness", finiteOrNull(result.bestFitness)}};
        saveLayer((fs::path(m_runDir) / ("layer-" + layer.spec.name + ".json")).string(), layer);
    }
}

} // namespace storage
