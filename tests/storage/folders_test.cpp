// tests/storage/folders_test.cpp: folders created with their parents fsynced (storage/folders.h).
#include "storage/folders.h"

#include <cerrno>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

fs::path freshFolder(const std::string& name)
{
    const fs::path path = fs::temp_directory_path() / (name + "." + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directory(path);
    return path;
}

TEST(CreateFolders, MakesEveryMissingFolderAndAcceptsOnesThatExist)
{
    const fs::path root = freshFolder("folders");
    std::error_code error;
    EXPECT_TRUE(storage::createFolders((root / "job/run-000/").string(), error)) << error.message();
    EXPECT_FALSE(error);
    EXPECT_TRUE(fs::is_directory(root / "job/run-000"));
    EXPECT_TRUE(storage::createFolders((root / "job/run-000").string(), error)) << error.message();
    EXPECT_TRUE(storage::createFolders((root / "job/figures").string(), error)) << error.message();
    EXPECT_TRUE(fs::is_directory(root / "job/figures"));
    fs::remove_all(root);
}

TEST(CreateFolders, AFileInTheWayOrAnUnwritableParentIsAnError)
{
    const fs::path root = freshFolder("folders-bad");
    std::ofstream(root / "file") << "x";
    std::error_code error;
    EXPECT_FALSE(storage::createFolders((root / "file/run-000").string(), error));
    EXPECT_EQ(error.value(), ENOTDIR);
    EXPECT_FALSE(storage::createFolders((root / "file").string(), error));
    EXPECT_EQ(error.value(), ENOTDIR);
    if (::geteuid() != 0) {  // root writes anywhere
        fs::create_directory(root / "locked");
        fs::permissions(root / "locked", fs::perms::owner_read | fs::perms::owner_exec);
        EXPECT_FALSE(storage::createFolders((root / "locked/job").string(), error));
        EXPECT_EQ(error.value(), EACCES);
        fs::permissions(root / "locked", fs::perms::owner_all);
    }
    fs::remove_all(root);
}

TEST(SyncFolder, SyncsAFolderAndNamesWhatIsMissing)
{
    const fs::path root = freshFolder("sync");
    EXPECT_FALSE(storage::syncFolder(root.string()));
    EXPECT_EQ(storage::syncFolder((root / "missing").string()).value(), ENOENT);
    std::ofstream(root / "file") << "x";
    EXPECT_EQ(storage::syncFolder((root / "file").string()).value(), ENOTDIR);
    fs::remove_all(root);
}

}  // namespace
