// storage/output_folder.h: the output folder of an evolve job (a contract scripts rely on): manifest and
// run folders with their controller files (the summary across runs is summary_file.h).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evolution/experiment.h"
#include "evolution/run.h"
#include "storage/base_layers.h"
#include "storage/controller_file.h"
#include "storage/folder_lock.h"
#include "storage/manifest.h"

namespace storage {

/// "2026-12-13T04:15:00Z".
std::string utcTimestamp(std::chrono::system_clock::time_point time);
/// "results/<name>-20261213-041500": a new folder per job, named by experiment and UTC time.
std::string defaultOutputFolder(const std::string& experimentName, std::chrono::system_clock::time_point time);

/// Makes `dir` ready for a new job and locks it for the job (FolderLock, before anything is written into
/// it): a folder another job holds is refused ("--out DIR: in use by another evolve job (pid N)"). A folder
/// that exists and is not empty is refused ("--out DIR: folder exists and is not empty; use --resume DIR to
/// continue it or --force to overwrite") unless `force`, which removes the contract's files (manifest.json,
/// summary.json, summary.csv, report.html, the run-<digits>/ and figures/ folders, and the temporaries of these
/// files) and nothing else. What a job killed before its manifest leaves (its lock file, write probe, and a
/// manifest's temporary) does not count and is removed. Creates the folder and checks it is writable; errors
/// name the flag and the OS reason. The caller keeps the lock for the job.
[[nodiscard]] FolderLock prepareOutputFolder(const std::string& dir, bool force);

/// Throws common::Error if `dir` (a folder) holds no manifest.json, saying whether the job that made it was
/// killed before writing one (the folder holds only its lock, probe or temporaries: "start it again with --out
/// DIR") or it is no job's folder at all.
void checkResumable(const std::string& dir);

/// Removes the temporaries a killed writer leaves (`<file>.tmp.<pid>`, see writeFileAtomic) of the files a job
/// writes, from `dir`, its run-<digits>/ and figures/ folders; nothing else is touched (a user's data.tmp.1
/// stays). The finished files never depend on them: each was
/// either renamed into place or never was. Returns how many were removed; errors name the file.
int removeStaleTemporaries(const std::string& dir);

/// DIR/run-000, DIR/run-001, ...
std::string runFolderPath(const std::string& dir, int run);
/// The files of a run folder.
std::string checkpointPath(const std::string& runDir);
std::string generationsCsvPath(const std::string& runDir);
std::string stageBestPath(const std::string& runDir, int stage);  ///< stage-<k>-best.json

/// The self-describing file of a finished stage's best genome: layout, genome, frozen layers, plasticity,
/// the recorded experiment JSON, the stage's task, its fitness, trial seeds and trial results.
ControllerFile stageControllerFile(const evolution::ExperimentConfig& experiment, const evolution::StageResult& result);

/// Writes stage-<k>-best.json at the end of each stage and, at the end of the last, best.json and one
/// layer-<name>.json (LayerFile) per layer of the final controller. All atomically.
class RunFolderReporter : public evolution::Reporter {
public:
    /// `experiment` is the recorded configuration; it must outlive the reporter.
    RunFolderReporter(const evolution::ExperimentConfig& experiment, std::string runDir);
    void onStageEnd(const evolution::RunState& state, const evolution::StageResult& result) override;

private:
    const evolution::ExperimentConfig& m_experiment;
    std::string m_runDir;
};

}  // namespace storage
