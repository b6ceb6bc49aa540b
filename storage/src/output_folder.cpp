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
#include "evolution/stage_plan.h"
#include "storage/atomic_file.h"
#include "storage/experiment_file.h"
#include "storage/folders.h"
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

}  // namespace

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

namespace {

// The probe prepareOutputFolder writes (and removes) to see that the folder is writable.
constexpr const char* kWriteProbe = ".evolve-write-test";

bool digitsFrom(const std::string& name, std::size_t from)
{
    return from < name.size() && name.find_first_not_of("0123456789", from) == std::string::npos;
}

bool startsWith(const std::string& name, const std::string& prefix) { return name.rfind(prefix, 0) == 0; }

bool endsWith(const std::string& name, const std::string& suffix)
{
    return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// run-000, run-001, ... (runFolderPath's names: at least three digits).
bool isRunFolderName(const std::string& name)
{
    return startsWith(name, "run-") && name.size() >= 7 && digitsFrom(name, 4);
}

// The files a job writes at the top of its folder (besides run-<r>/ and figures/).
bool isTopFile(const std::string& name)
{
    return name == "manifest.json" || name == "summary.json" || name == "summary.csv" || name == "report.html" ||
        name == kWriteProbe;
}

// The files of a run folder (RunFolderReporter, CsvReporter, CheckpointReporter).
bool isRunFile(const std::string& name)
{
    if (name == "generations.csv" || name == "retests-by-generation.csv" || name == "checkpoint.json" ||
        name == "best.json")
        return true;
    if (startsWith(name, "stage-") && endsWith(name, "-best.json")) {
        const std::string k = name.substr(6, name.size() - 6 - 10);
        return digitsFrom(k, 0);
    }
    return startsWith(name, "layer-") && endsWith(name, ".json");
}

// The files of figures/ (study/fitness_plot.h).
bool isFigureFile(const std::string& name)
{
    if (name == "fitness.png" || name == "fitness.svg" || name == "fitness.gp") return true;
    return startsWith(name, "fitness-stage-") && endsWith(name, ".dat") &&
        digitsFrom(name.substr(14, name.size() - 18), 0);
}

// "<file>.tmp.<digits>" (writeFileAtomic's temporary) whose <file> `isOurs`.
template <typename Predicate>
bool isTemporaryOf(const std::string& name, Predicate isOurs)
{
    const std::size_t tmp = name.rfind(".tmp.");
    return tmp != std::string::npos && tmp > 0 && digitsFrom(name, tmp + 5) && isOurs(name.substr(0, tmp));
}

// What a job's start leaves before its manifest is in place: the lock, the write probe and temporaries of the
// top-level files (a manifest being written). A folder holding only these never became a job.
bool isStartLeftover(const std::string& name)
{
    return name == kLockFileName || name == kWriteProbe || isTemporaryOf(name, isTopFile);
}

}  // namespace

FolderLock prepareOutputFolder(const std::string& dir, bool force)
{
    std::error_code ec;
    const fs::path path(dir);
    const std::string what = "--out " + dir;
    const std::string notEmpty =
        what + ": folder exists and is not empty; use --resume DIR to continue it or --force to overwrite";
    // A folder holding only what a killed job's first milliseconds left (lock, probe, a manifest's temporary) is
    // as good as empty: that job never started.
    const auto emptyButLeftovers = [&] {
        for (const fs::directory_entry& entry : fs::directory_iterator(path, ec))
            if (!isStartLeftover(entry.path().filename().string())) return false;
        return true;
    };
    if (fs::exists(path, ec)) {
        if (!fs::is_directory(path, ec)) throw common::Error(what + ": exists and is not a folder");
        // Refused before anything is written, unless a job's lock file says it may be one running there now.
        if (!force && !fs::exists(path / kLockFileName, ec) && !emptyButLeftovers()) throw common::Error(notEmpty);
    }
    createFolders(path.string(), ec);
    if (ec) throw common::Error(what + ": cannot create the folder: " + ec.message());
    // The lock comes before anything is written or removed, so two jobs never share the folder; emptiness
    // is judged again under it.
    FolderLock lock(dir, what);
    const bool empty = emptyButLeftovers();
    if (!empty && !force) throw common::Error(notEmpty);
    // Only what a job writes is removed (its files, run-<r>/ folders and temporaries), so a mistaken --force
    // never empties an unrelated folder, and a user's notes, run-notes/ or data.tmp.1 stay.
    removeStaleTemporaries(dir);
    for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
        const std::string name = entry.path().filename().string();
        const bool ours = (isTopFile(name) && !entry.is_directory(ec)) ||
            ((name == "figures" || isRunFolderName(name)) && entry.is_directory(ec) && !entry.is_symlink(ec));
        // A link in one of the job's names is removed itself (never what it points at), so no run writes through it.
        const bool linkInOurName = (name == "figures" || isRunFolderName(name)) && entry.is_symlink(ec);
        if (ours)
            fs::remove_all(entry.path(), ec);
        else if (linkInOurName)
            fs::remove(entry.path(), ec);
        if (ec) throw common::Error(what + ": cannot remove " + entry.path().string() + ": " + ec.message());
    }
    try {
        const std::string probe = (path / kWriteProbe).string();
        writeFileAtomic(probe, "");
        fs::remove(probe, ec);
    } catch (const common::Error& e) {
        throw common::Error(what + ": folder is not writable (" + e.what() + ")");
    }
    return lock;
}

void checkResumable(const std::string& dir)
{
    std::error_code ec;
    if (fs::exists(fs::path(dir) / "manifest.json", ec)) return;
    bool leftoversOnly = true;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec))
        if (!isStartLeftover(entry.path().filename().string())) leftoversOnly = false;
    if (ec) throw common::Error("--resume " + dir + ": cannot list the folder: " + ec.message());
    if (leftoversOnly)
        throw common::Error("--resume " + dir +
                            ": nothing to continue: the job that made this folder was stopped before "
                            "it wrote its manifest.json; start it again with --out " +
                            dir);
    throw common::Error("--resume " + dir + ": no manifest.json: not the output folder of an evolve job");
}

int removeStaleTemporaries(const std::string& dir)
{
    // Each folder with what its temporaries may be of: only a temporary of a file the job writes is removed.
    std::vector<std::pair<fs::path, bool (*)(const std::string&)>> folders{{fs::path(dir), isTopFile}};
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (!entry.is_directory(ec) || entry.is_symlink(ec)) continue;
        if (isRunFolderName(name)) folders.emplace_back(entry.path(), isRunFile);
        if (name == "figures") folders.emplace_back(entry.path(), isFigureFile);
    }
    if (ec) throw common::Error("cannot list " + dir + ": " + ec.message());
    int removed = 0;
    for (const auto& [folder, isOurs] : folders) {
        for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
            if (!isTemporaryOf(entry.path().filename().string(), isOurs) || !entry.is_regular_file(ec)) continue;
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
    file.layout = planStage(experiment, result.stage).layout;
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
{}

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
        layer.provenance = {{"experiment", m_experiment.name},
                            {"run", state.run},
                            {"runSeed", state.seed},
                            {"stage", result.stage},
                            {"stageName", stageOf(m_experiment, result.stage).name},
                            {"fitness", finiteOrNull(result.bestFitness)}};
        saveLayer((fs::path(m_runDir) / ("layer-" + layer.spec.name + ".json")).string(), layer);
    }
}

}  // namespace storage
