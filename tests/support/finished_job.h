// tests/support/finished_job.h: a tiny layered job run to its end and written as evolve leaves it (runs, manifest
// with its end time, summary), for the tests of tools that read finished jobs (analyze stages, analyze task
// --from-job).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "storage/experiment_file.h"
#include "storage/job.h"
#include "storage/manifest.h"
#include "storage/output_folder.h"
#include "storage/summary_file.h"
#include "support/tiny_layered.h"

namespace testing_support {

// DIR = TMP/<prefix>-<pid>/<name>, emptied first; 2 runs of the 3-stage tiny layered experiment `experimentName`
// with this seed.
inline std::filesystem::path finishedTinyLayeredJob(const std::string& prefix, const std::string& name,
                                                    const std::string& experimentName, std::uint64_t seed)
{
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / (prefix + "-" + std::to_string(getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    const evolution::ExperimentConfig experiment = tinyLayered(experimentName,
                                                               {.seed = seed,
                                                                .runs = 2,
                                                                .population = 6,
                                                                .trials = 2,
                                                                .generations = 2,
                                                                .steps = 40,
                                                                .learningSteps = 60,
                                                                .retestTrials = 5});
    std::vector<evolution::RunState> states = storage::loadOrStartRuns(experiment, {}, dir.string());
    EXPECT_TRUE(storage::runJob(experiment, dir.string(), states, storage::JobOptions{}));
    storage::Manifest manifest;
    manifest.experiment = storage::toJson(experiment);
    for (const evolution::RunState& state : states) manifest.runSeeds.push_back(state.seed);
    manifest.version = "test";
    manifest.gitCommit = "test";
    manifest.startTime = "2026-12-18T00:00:00Z";
    manifest.endTime = "2026-12-18T00:00:01Z";
    storage::saveManifest(dir.string(), manifest);
    storage::writeSummary(dir.string(), experiment, states);
    return dir;
}

}  // namespace testing_support
