// tests/storage/output_folder_test.cpp: the output folder contract (storage/output_folder.h): preparing and
// locking (storage/folder_lock.h), --force, stale temporaries and the paths inside a folder.
#include "storage/output_folder.h"

#include <chrono>
#include <filesystem>
#include <iterator>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "storage/atomic_file.h"

namespace storage {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name)
{
    const fs::path dir = fs::temp_directory_path() / ("le-output-folder-test-" + std::to_string(getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir.parent_path());
    return dir;
}

void touch(const fs::path& path)
{
    fs::create_directories(path.parent_path());
    writeFileAtomic(path.string(), "x");
}

TEST(OutputFolderPaths, RunFolderAndItsFiles)
{
    EXPECT_EQ(runFolderPath("out", 0), "out/run-000");
    EXPECT_EQ(runFolderPath("out", 12), "out/run-012");
    EXPECT_EQ(runFolderPath("out", 1234), "out/run-1234");
    EXPECT_EQ(checkpointPath("out/run-003"), "out/run-003/checkpoint.json");
    EXPECT_EQ(generationsCsvPath("out/run-003"), "out/run-003/generations.csv");
    EXPECT_EQ(stageBestPath("out/run-003", 2), "out/run-003/stage-2-best.json");
}

TEST(OutputFolderPaths, DefaultFolderAndTimestampAreUtc)
{
    // 2026-12-13 04:15:09 UTC.
    const auto time = std::chrono::system_clock::time_point(std::chrono::seconds(1797135309));
    EXPECT_EQ(utcTimestamp(time), "2026-12-13T04:15:09Z");
    EXPECT_EQ(defaultOutputFolder("layered", time), "results/layered-20261213-041509");
}

TEST(PrepareOutputFolder, CreatesAMissingFolderAndAcceptsAnEmptyOne)
{
    const fs::path dir = scratch("new") / "nested";
    {
        const FolderLock lock = prepareOutputFolder(dir.string(), false);
        EXPECT_TRUE(lock.held());
    }
    EXPECT_TRUE(fs::is_directory(dir));
    // Only the lock file, its pid cleared on release: the write probe is gone.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    EXPECT_EQ(fs::file_size(dir / ".lock"), 0u);
    const FolderLock again = prepareOutputFolder(dir.string(), false);  // a folder holding only a lock file is empty
}

TEST(PrepareOutputFolder, AFolderAnotherHolderLocksIsRefusedAndLeftAlone)
{
    const fs::path dir = scratch("held");
    fs::create_directories(dir);
    const FolderLock held(dir.string(), "--resume " + dir.string());
    EXPECT_EQ(readFile((dir / ".lock").string()), std::to_string(getpid()) + "\n");
    touch(dir / "manifest.json");
    for (const bool force : {false, true}) {
        try {
            const FolderLock second = prepareOutputFolder(dir.string(), force);
            FAIL() << "expected common::Error";
        } catch (const common::Error& e) {
            // flock locks belong to the open file, so a second open in one process conflicts like another process.
            EXPECT_EQ(std::string(e.what()),
                      "--out " + dir.string() + ": in use by another evolve job (pid " + std::to_string(getpid()) +
                          ")");
        }
        EXPECT_TRUE(fs::exists(dir / "manifest.json")) << "force " << force;
    }
}

TEST(PrepareOutputFolder, RefusesANonEmptyFolderWithoutForce)
{
    const fs::path dir = scratch("full");
    touch(dir / "notes.txt");
    try {
        const FolderLock lock = prepareOutputFolder(dir.string(), false);
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "--out " + dir.string() +
                      ": folder exists and is not empty; use --resume DIR to continue it or "
                      "--force to overwrite");
    }
    EXPECT_TRUE(fs::exists(dir / "notes.txt"));
    EXPECT_FALSE(fs::exists(dir / ".lock"));  // refused before anything was written
}

TEST(PrepareOutputFolder, ForceRemovesOnlyTheContractsFiles)
{
    const fs::path dir = scratch("force");
    for (const char* ours : {"manifest.json", "summary.json", "summary.csv", "run-000/checkpoint.json",
                             "run-017/best.json", "figures/fitness.gp", "summary.csv.tmp.123"})
        touch(dir / ours);
    for (const char* theirs : {"notes.txt", "runs/keep.json", "my-run-000.txt", "summary.txt", "data/x.tmp.5"})
        touch(dir / theirs);
    const FolderLock lock = prepareOutputFolder(dir.string(), true);
    for (const char* ours :
         {"manifest.json", "summary.json", "summary.csv", "run-000", "run-017", "figures", "summary.csv.tmp.123"})
        EXPECT_FALSE(fs::exists(dir / ours)) << ours;
    for (const char* theirs : {"notes.txt", "runs/keep.json", "my-run-000.txt", "summary.txt", "data/x.tmp.5"})
        EXPECT_TRUE(fs::exists(dir / theirs)) << theirs;
}

TEST(PrepareOutputFolder, AFileIsNotAFolder)
{
    const fs::path file = scratch("file");
    touch(file);
    try {
        const FolderLock lock = prepareOutputFolder(file.string(), true);
        FAIL() << "expected common::Error";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()), "--out " + file.string() + ": exists and is not a folder");
    }
}

TEST(RemoveStaleTemporaries, OnlyTemporariesInTheFolderRunsAndFigures)
{
    const fs::path dir = scratch("stale");
    for (const char* stale :
         {"manifest.json.tmp.42", "run-001/checkpoint.json.tmp.7", "figures/fitness-stage-0.dat.tmp.99"})
        touch(dir / stale);
    for (const char* kept : {"manifest.json", "run-001/checkpoint.json", "x.tmp.", "x.tmp.12a", ".tmp.5",
                             "other/a.tmp.3", "run-001/deeper/b.tmp.4"})
        touch(dir / kept);
    fs::create_directories(dir / "dir.tmp.8");  // a folder with a temporary's name is not a file a writer left
    EXPECT_EQ(removeStaleTemporaries(dir.string()), 3);
    for (const char* stale :
         {"manifest.json.tmp.42", "run-001/checkpoint.json.tmp.7", "figures/fitness-stage-0.dat.tmp.99"})
        EXPECT_FALSE(fs::exists(dir / stale)) << stale;
    for (const char* kept : {"manifest.json", "run-001/checkpoint.json", "x.tmp.", "x.tmp.12a", ".tmp.5",
                             "other/a.tmp.3", "run-001/deeper/b.tmp.4", "dir.tmp.8"})
        EXPECT_TRUE(fs::exists(dir / kept)) << kept;
    EXPECT_EQ(removeStaleTemporaries(dir.string()), 0);
}

}  // namespace
}  // namespace storage
