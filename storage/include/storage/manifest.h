// storage/manifest.h: DIR/manifest.json, what a job ran (and what --resume continues): the recorded
// experiment, base layers, run seeds, program version, times, threads, ranks and command lines.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/base_layers.h"

namespace storage {

/// Current manifest format version written; readers accept this only.
inline constexpr int kManifestFormatVersion = 1;

/// manifest.json: everything needed to know (and resume) what a job ran.
struct Manifest {
    nlohmann::json experiment;             ///< toJson(ExperimentConfig): the recorded, fully resolved configuration
    std::vector<BaseLayer> baseLayers;     ///< --base-layers, with their content (so resume needs no other file)
    std::vector<std::uint64_t> runSeeds;   ///< runSeed(experiment.seed, r) per run
    std::string version;                   ///< the program's PROJECT_VERSION
    std::string gitCommit;                 ///< build-time `git rev-parse HEAD` ("-dirty" appended with uncommitted
                                           ///< changes), or "unknown": what `evolve --version` prints
    std::string startTime;                 ///< UTC, ISO 8601 ("2026-12-13T04:15:00Z")
    std::string endTime;                   ///< UTC, ISO 8601; empty until the job has finished
    int threads = 1;                       ///< worker threads of the first start (per rank under MPI)
    int ranks = 1;                         ///< MPI ranks of the first start (1: one process; absent in older manifests)
    std::vector<std::string> commandLine;  ///< argv of the first start
    nlohmann::json resumes = nlohmann::json::array();  ///< one {"time", "threads", "ranks", "commandLine"} per --resume
};

/// The manifest's document ("format": "evolve-manifest", "formatVersion", ...).
nlohmann::json toJson(const Manifest& manifest);
/// Strict, like every file: unknown keys, missing required keys and wrong types are errors naming `source`
/// and the key path. Keys later versions added ("ranks", a resume's "ranks") may be absent.
Manifest manifestFromJson(const nlohmann::json& json, const std::string& source);
/// DIR/manifest.json, written atomically / read (errors name the file).
void saveManifest(const std::string& dir, const Manifest& manifest);
Manifest loadManifest(const std::string& dir);

}  // namespace storage
