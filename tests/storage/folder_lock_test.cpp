// tests/storage/folder_lock_test.cpp: the lock of an output folder (storage/folder_lock.h) never opens its
// `.lock` through a symbolic link, nor anything but a regular file, and says so by name before truncating.
#include "storage/folder_lock.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "storage/append_file.h"
#include "storage/atomic_file.h"
#include "storage/folders.h"

namespace {

namespace fs = std::filesystem;

fs::path freshFolder(const std::string& name)
{
    const fs::path path = fs::temp_directory_path() / ("le-lock-" + name + "." + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path / "job");
    std::ofstream(path / "precious.txt") << "precious";
    return path;
}

std::string lockError(const fs::path& dir)
{
    try {
        const storage::FolderLock lock(dir.string(), "--out " + dir.string());
    } catch (const common::Error& e) {
        return e.what();
    }
    return "locked";
}

std::string slurp(const fs::path& path) { return storage::readFile(path.string()); }

TEST(FolderLock, ALockLinkedOutsideIsRefusedByNameAndItsTargetKept)
{
    const fs::path root = freshFolder("link");
    fs::create_symlink("../precious.txt", root / "job/.lock");
    EXPECT_EQ(lockError(root / "job"),
              "--out " + (root / "job").string() + ": " + (root / "job/.lock").string() +
                  " is a symbolic link, not a regular file: remove it");
    EXPECT_EQ(slurp(root / "precious.txt"), "precious");
    // A dangling link is not created through either.
    fs::remove(root / "job/.lock");
    fs::create_symlink("../made-by-the-lock", root / "job/.lock");
    EXPECT_NE(lockError(root / "job").find("is a symbolic link, not a regular file: remove it"), std::string::npos);
    EXPECT_FALSE(fs::exists(root / "made-by-the-lock"));
    fs::remove_all(root);
}

TEST(FolderLock, ALockThatIsAFifoOrAFolderIsRefusedByName)
{
    const fs::path root = freshFolder("kinds");
    ASSERT_EQ(::mkfifo((root / "job/.lock").c_str(), 0600), 0);
    EXPECT_NE(lockError(root / "job").find(".lock is a FIFO, not a regular file: remove it"), std::string::npos);
    fs::remove(root / "job/.lock");
    fs::create_directory(root / "job/.lock");
    EXPECT_NE(lockError(root / "job").find(".lock is a folder, not a regular file: remove it"), std::string::npos);
    fs::remove_all(root);
}

TEST(FolderLock, ARegularLockFileIsTakenAndItsPidWritten)
{
    const fs::path root = freshFolder("regular");
    {
        const storage::FolderLock lock((root / "job").string(), "--out job");
        EXPECT_TRUE(lock.held());
        EXPECT_EQ(slurp(root / "job/.lock"), std::to_string(::getpid()) + "\n");
    }
    EXPECT_EQ(slurp(root / "job/.lock"), "");
    fs::remove_all(root);
}

// generations.csv is appended to in place: a link there (a received folder's) is refused, not appended through.
TEST(AppendFile, ALinkOrFifoIsRefusedByName)
{
    const fs::path root = freshFolder("append");
    fs::create_symlink("../precious.txt", root / "job/generations.csv");
    try {
        storage::AppendFile file((root / "job/generations.csv").string(), 0);
        ADD_FAILURE() << "opened";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  (root / "job/generations.csv").string() + " is a symbolic link, not a regular file: remove it");
    }
    EXPECT_EQ(slurp(root / "precious.txt"), "precious");  // not cut to 0 bytes
    ASSERT_EQ(::mkfifo((root / "job/fifo.csv").c_str(), 0600), 0);
    EXPECT_THROW(storage::AppendFile((root / "job/fifo.csv").string(), 0), common::Error);  // and it did not block
    fs::remove_all(root);
}

// run-<r>/ and figures/ are created in the job's folder; one that is a link would take the job's files outside.
TEST(CreateJobSubfolder, MakesTheFolderAndRefusesALinkOrAFileInItsPlace)
{
    const fs::path root = freshFolder("subfolder");
    storage::createJobSubfolder((root / "job/run-000").string());
    EXPECT_TRUE(fs::is_directory(fs::symlink_status(root / "job/run-000")));
    storage::createJobSubfolder((root / "job/run-000").string());  // already there: fine
    fs::create_directory(root / "elsewhere");
    fs::create_symlink("../elsewhere", root / "job/run-001");
    try {
        storage::createJobSubfolder((root / "job/run-001").string());
        ADD_FAILURE() << "accepted a link";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  (root / "job/run-001").string() + " is a symbolic link, not a folder: remove it");
    }
    std::ofstream(root / "job/figures") << "a file";
    EXPECT_THROW(storage::createJobSubfolder((root / "job/figures").string()), common::Error);
    EXPECT_TRUE(fs::is_empty(root / "elsewhere"));
    fs::remove_all(root);
}

}  // namespace
