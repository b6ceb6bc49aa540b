// tests/storage/user_file_test.cpp: user files refused by size before they are read (storage/user_file.h).
#include "storage/user_file.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/resource.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "file_test_support.h"
#include "storage/controller_file.h"
#include "storage/world_file.h"

namespace {

namespace fs = std::filesystem;
using storage_test::errorOf;

/// Peak resident memory of this process so far, in KiB.
long peakKiB()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss;
}

/// A sparse file of `bytes` bytes starting with `head`: no disk used, but a reader sees every byte.
std::string sparseFile(const std::string& name, const std::string& head, std::uintmax_t bytes)
{
    const fs::path path = fs::temp_directory_path() / (name + "." + std::to_string(::getpid()));
    std::ofstream(path) << head;
    fs::resize_file(path, bytes);
    return path.string();
}

TEST(UserFile, AnOversizedLayerFileIsRefusedBeforeItIsReadQuicklyAndInLittleMemory)
{
    // Before, a 91 MB layer file was read and parsed whole (716 MB of memory) before it was refused.
    const std::uintmax_t bytes = 100u << 20;
    const std::string path =
        sparseFile("huge-layer.json", "{\"format\": \"layered-evolution-layer\", \"pad\": \"", bytes);
    const long before = peakKiB();
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(errorOf([&] { storage::loadLayer(path); }),
              path + ": 104857600 bytes, more than the 16777216 a layer file may have");
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
    EXPECT_LT(peakKiB() - before, 16 * 1024) << "KiB more at the peak";
    fs::remove(path);
}

TEST(UserFile, EveryLoaderGoesThroughItsKindsLimit)
{
    const std::string path = sparseFile("huge.json", "{", (16u << 20) + 1);
    const std::string over = path + ": 16777217 bytes, more than the 16777216 a ";
    EXPECT_EQ(errorOf([&] { storage::loadController(path); }), over + "controller file may have");
    EXPECT_EQ(errorOf([&] { storage::loadWorld(path); }), over + "world file may have");
    // A checkpoint may be larger (its population): 16 MiB + 1 is read, and refused only as what it is.
    EXPECT_EQ(errorOf([&] { storage::readUserFile(path, storage::FileKind::Checkpoint); }), "");
    fs::resize_file(path, (256u << 20) + 1);
    EXPECT_EQ(errorOf([&] { storage::readUserFile(path, storage::FileKind::Checkpoint); }),
              path + ": 268435457 bytes, more than the 268435456 a checkpoint file may have");
    fs::remove(path);
}

TEST(UserFile, AFileAtTheLimitIsReadAndADeviceStopsThere)
{
    const std::string path = sparseFile("limit.json", "{", 16u << 20);
    EXPECT_EQ(storage::readUserFile(path, storage::FileKind::Experiment).size(), 16u << 20);
    fs::remove(path);
    // An endless device has no size to check: it is read up to the kind's limit, then refused.
    const std::string message = errorOf([] { storage::readUserFile("/dev/zero", storage::FileKind::World); });
    EXPECT_NE(message.find("/dev/zero: larger than 16777216 bytes"), std::string::npos) << message;
}

}  // namespace
