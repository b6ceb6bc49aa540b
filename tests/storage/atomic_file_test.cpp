// tests/storage/atomic_file_test.cpp: atomic writes leave the old file or the new one, never a temporary.
#include "storage/atomic_file.h"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include "common/error.h"

namespace {

namespace fs = std::filesystem;

/// A fresh folder under the system's temporary folder, removed at the end of the test.
class TempFolder {
public:
    TempFolder()
    {
        std::string pattern = (fs::temp_directory_path() / "le-atomic-XXXXXX").string();
        if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
        m_path = pattern;
    }
    ~TempFolder()
    {
        std::error_code ignored;
        fs::permissions(m_path, fs::perms::owner_all, fs::perm_options::add, ignored);
        fs::remove_all(m_path, ignored);
    }
    TempFolder(const TempFolder&) = delete;
    TempFolder& operator=(const TempFolder&) = delete;

    std::string file(const std::string& name) const { return (m_path / name).string(); }
    const fs::path& path() const { return m_path; }

    /// Every entry's name, to show that no temporary was left behind.
    std::vector<std::string> entries() const
    {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(m_path)) names.push_back(entry.path().filename().string());
        return names;
    }

private:
    fs::path m_path;
};

std::string errorOf(const std::string& path, const std::string& content)
{
    try {
        storage::writeFileAtomic(path, content);
    } catch (const common::Error& e) {
        return e.what();
    }
    return "";
}

TEST(WriteFileAtomic, WritesThenReplacesWithoutLeavingTemporaries)
{
    const TempFolder folder;
    const std::string path = folder.file("state.json");
    storage::writeFileAtomic(path, "first");
    EXPECT_EQ(storage::readFile(path), "first");
    storage::writeFileAtomic(path, "second, longer");
    EXPECT_EQ(storage::readFile(path), "second, longer");
    storage::writeFileAtomic(path, "");
    EXPECT_EQ(storage::readFile(path), "");
    EXPECT_EQ(folder.entries(), std::vector<std::string>{"state.json"});
}

TEST(WriteFileAtomic, MissingFolderThrowsNamingThePath)
{
    const TempFolder folder;
    const std::string path = folder.file("missing/state.json");
    EXPECT_EQ(errorOf(path, "x"), "cannot write " + path + ": No such file or directory");
    EXPECT_TRUE(folder.entries().empty());
}

TEST(WriteFileAtomic, FailedRenameRemovesTheTemporaryAndKeepsTheOld)
{
    // The target is a non-empty folder: the temporary is written, then rename() fails.
    const TempFolder folder;
    const std::string path = folder.file("taken");
    fs::create_directory(path);
    storage::writeFileAtomic(folder.file("taken/inside"), "old");
    const std::string error = errorOf(path, "new");
    EXPECT_EQ(error.rfind("cannot write " + path + ": ", 0), 0u) << error;
    EXPECT_EQ(folder.entries(), std::vector<std::string>{"taken"});
    EXPECT_EQ(storage::readFile(folder.file("taken/inside")), "old");
}

TEST(WriteFileAtomic, FailedWriteKeepsTheOldFile)
{
    // A file-size limit makes the write itself fail (EFBIG), even for root.
    const TempFolder folder;
    const std::string path = folder.file("state.json");
    storage::writeFileAtomic(path, "old content");

    rlimit saved{};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    const auto previousHandler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved;
    small.rlim_cur = 64;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    const std::string error = errorOf(path, std::string(100000, 'x'));
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, previousHandler);

    EXPECT_EQ(error, "cannot write " + path + ": File too large");
    EXPECT_EQ(storage::readFile(path), "old content");
    EXPECT_EQ(folder.entries(), std::vector<std::string>{"state.json"});
}

TEST(WriteFileAtomic, UnwritableFolderThrowsAndKeepsTheOldFile)
{
    if (::geteuid() == 0) GTEST_SKIP() << "root ignores folder permissions (FailedWriteKeepsTheOldFile covers it)";
    const TempFolder folder;
    const std::string path = folder.file("state.json");
    storage::writeFileAtomic(path, "old");
    fs::permissions(folder.path(), fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_EQ(errorOf(path, "new"), "cannot write " + path + ": Permission denied");
    fs::permissions(folder.path(), fs::perms::owner_all);
    EXPECT_EQ(storage::readFile(path), "old");
    EXPECT_EQ(folder.entries(), std::vector<std::string>{"state.json"});
}

TEST(WriteFileAtomic, AFileWhereTheFolderShouldBeThrowsNamingThePath)
{
    // Works for root too, unlike permissions: the path's folder is a regular file (ENOTDIR).
    const TempFolder folder;
    storage::writeFileAtomic(folder.file("run-000"), "a file, not a folder");
    const std::string path = folder.file("run-000/checkpoint.json");
    EXPECT_EQ(errorOf(path, "new"), "cannot write " + path + ": Not a directory");
    EXPECT_EQ(storage::readFile(folder.file("run-000")), "a file, not a folder");
    EXPECT_EQ(folder.entries(), std::vector<std::string>{"run-000"});
}

// A path the user named (replay --trace FILE): a link is followed, as the shell's `>` would.
TEST(WriteFileAtomic, AUserNamedSymbolicLinkIsKeptAndItsTargetReplaced)
{
    const TempFolder folder;
    fs::create_directory(folder.file("elsewhere"));
    storage::writeFileAtomic(folder.file("elsewhere/trace.csv"), "old");
    fs::create_symlink("elsewhere/trace.csv", folder.file("trace.csv"));  // relative, as `ln -s` makes them
    fs::create_symlink(folder.file("trace.csv"), folder.file("link-to-link.csv"));
    storage::writeFileAtomic(folder.file("link-to-link.csv"), "new", storage::PathOrigin::UserNamed);
    EXPECT_TRUE(fs::is_symlink(folder.file("trace.csv")));
    EXPECT_TRUE(fs::is_symlink(folder.file("link-to-link.csv")));
    EXPECT_EQ(storage::readFile(folder.file("elsewhere/trace.csv")), "new");
    // A dangling link is kept too: the file it names is created.
    fs::create_symlink("elsewhere/new.csv", folder.file("dangling.csv"));
    storage::writeFileAtomic(folder.file("dangling.csv"), "made", storage::PathOrigin::UserNamed);
    EXPECT_TRUE(fs::is_symlink(folder.file("dangling.csv")));
    EXPECT_EQ(storage::readFile(folder.file("elsewhere/new.csv")), "made");
    EXPECT_EQ(folder.entries().size(), 4u);  // elsewhere and three links: no temporary
}

TEST(WriteFileAtomic, AUserNamedFifoIsWrittenThroughNotReplaced)
{
    const TempFolder folder;
    const std::string fifo = folder.file("trace.fifo");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    // The reader opens without blocking and gives up after 10 s: a writer that replaced the FIFO never reaches it.
    std::string received;
    std::thread reader([&] {
        const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
        if (fd < 0) return;
        char buffer[65536];
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (std::chrono::steady_clock::now() < deadline) {
            const ssize_t got = ::read(fd, buffer, sizeof buffer);
            if (got > 0) {
                received.append(buffer, static_cast<std::size_t>(got));
            } else if (got == 0 && !received.empty()) {
                break;  // the writer is done
            } else {
                std::this_thread::sleep_for(std::chrono::milliseconds(1));  // no writer yet, or no data yet
            }
        }
        ::close(fd);
    });
    storage::writeFileAtomic(fifo, std::string(200000, 'x'),
                             storage::PathOrigin::UserNamed);  // more than a pipe holds: the reader drains it
    reader.join();
    EXPECT_EQ(received, std::string(200000, 'x'));
    struct stat info {};
    ASSERT_EQ(::lstat(fifo.c_str(), &info), 0);
    EXPECT_TRUE(S_ISFIFO(info.st_mode));
    EXPECT_EQ(folder.entries(), std::vector<std::string>{"trace.fifo"});
}

TEST(WriteFileAtomic, AUserNamedDeviceIsWrittenThroughNotReplacedAndItsErrorsReported)
{
    // Copies of /dev/null (1, 3) and /dev/full (1, 7) in the test's folder: before, as root, the rename replaced
    // the device itself. Making device nodes needs root (CAP_MKNOD).
    const TempFolder folder;
    const std::string null = folder.file("null"), full = folder.file("full");
    if (::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0 ||
        ::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0)
        GTEST_SKIP() << "cannot make device nodes here (not root)";
    storage::writeFileAtomic(null, "into the void", storage::PathOrigin::UserNamed);
    try {
        storage::writeFileAtomic(full, "x", storage::PathOrigin::UserNamed);
        ADD_FAILURE() << "no error";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()), "cannot write " + full + ": No space left on device");
    }
    for (const std::string& device : {null, full}) {
        struct stat info {};
        ASSERT_EQ(::lstat(device.c_str(), &info), 0);
        EXPECT_TRUE(S_ISCHR(info.st_mode)) << device;
    }
    EXPECT_EQ(folder.entries().size(), 2u);
}

// A file of a job's folder (the default): a link there, to a file outside, is replaced by the new file and what
// it pointed at is untouched; so is a link to a link, a dangling one, and a FIFO (which would block a writer).
TEST(WriteFileAtomic, InAJobFolderALinkIsReplacedNeverFollowed)
{
    const TempFolder folder;
    fs::create_directories(folder.file("job"));
    storage::writeFileAtomic(folder.file("precious.txt"), "precious");
    fs::create_symlink("../precious.txt", folder.file("job/summary.json"));
    fs::create_symlink("summary.json", folder.file("job/checkpoint.json"));
    fs::create_symlink("../nowhere.txt", folder.file("job/manifest.json"));
    ASSERT_EQ(::mkfifo(folder.file("job/report.html").c_str(), 0600), 0);
    for (const std::string name : {"summary.json", "checkpoint.json", "manifest.json", "report.html"}) {
        storage::writeFileAtomic(folder.file("job/" + name), "the job's " + name);
        struct stat info {};
        ASSERT_EQ(::lstat(folder.file("job/" + name).c_str(), &info), 0);
        EXPECT_TRUE(S_ISREG(info.st_mode)) << name;
        EXPECT_EQ(storage::readFile(folder.file("job/" + name)), "the job's " + name);
    }
    EXPECT_EQ(storage::readFile(folder.file("precious.txt")), "precious");
    EXPECT_FALSE(fs::exists(folder.file("nowhere.txt")));
    EXPECT_EQ(folder.entries().size(), 2u);  // job/ and precious.txt
}

// The temporary (`<file>.tmp.<pid>`) is created O_EXCL | O_NOFOLLOW: a link planted at its name (the writer's
// pid is easy to guess) is removed, never written through, under either origin.
TEST(WriteFileAtomic, ALinkPlantedAtTheTemporarysNameIsNotFollowed)
{
    const TempFolder folder;
    storage::writeFileAtomic(folder.file("precious.txt"), "precious");
    const std::string pid = std::to_string(::getpid());
    for (const storage::PathOrigin origin : {storage::PathOrigin::JobFolder, storage::PathOrigin::UserNamed}) {
        fs::create_symlink("precious.txt", folder.file("checkpoint.json.tmp." + pid));
        storage::writeFileAtomic(folder.file("checkpoint.json"), "new", origin);
        EXPECT_EQ(storage::readFile(folder.file("checkpoint.json")), "new");
        EXPECT_EQ(storage::readFile(folder.file("precious.txt")), "precious");
        EXPECT_FALSE(fs::is_symlink(fs::symlink_status(folder.file("checkpoint.json.tmp." + pid))));
    }
}

// Reading a job's file never follows a link or opens a FIFO (which would block): each refused by name.
TEST(ReadFile, InAJobFolderALinkFifoOrFolderIsRefusedByName)
{
    const TempFolder folder;
    storage::writeFileAtomic(folder.file("precious.txt"), "precious");
    fs::create_symlink("precious.txt", folder.file("link.json"));
    ASSERT_EQ(::mkfifo(folder.file("fifo.json").c_str(), 0600), 0);
    fs::create_directory(folder.file("folder.json"));
    const auto refusal = [&](const std::string& name) {
        try {
            storage::readFile(folder.file(name), storage::kMaxReadBytes, storage::PathOrigin::JobFolder);
        } catch (const common::Error& e) {
            return std::string(e.what());
        }
        return std::string("read");
    };
    EXPECT_EQ(refusal("link.json"), folder.file("link.json") + " is a symbolic link, not a regular file: remove it");
    EXPECT_EQ(refusal("fifo.json"), folder.file("fifo.json") + " is a FIFO, not a regular file: remove it");
    EXPECT_EQ(refusal("folder.json"), folder.file("folder.json") + " is a folder, not a regular file: remove it");
    EXPECT_EQ(refusal("missing.json"), "cannot read " + folder.file("missing.json") + ": No such file or directory");
    EXPECT_EQ(storage::readFile(folder.file("link.json")), "precious");  // a user's path is followed
}

TEST(ReadFile, AnEndlessDeviceStopsAtTheSizeLimitNamingThePath)
{
    try {
        storage::readFile("/dev/zero", 1000000);
        FAIL() << "no error";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "cannot read /dev/zero: larger than 1000000 bytes (no file of this project is)");
    }
}

TEST(ReadFile, AFileOfExactlyTheLimitIsRead)
{
    const TempFolder folder;
    storage::writeFileAtomic(folder.file("limit"), std::string(70000, 'y'));
    EXPECT_EQ(storage::readFile(folder.file("limit"), 70000).size(), 70000u);
    EXPECT_THROW(storage::readFile(folder.file("limit"), 69999), common::Error);
}

TEST(ReadFile, MissingFileNamesIt)
{
    const TempFolder folder;
    const std::string path = folder.file("nothing.json");
    try {
        storage::readFile(path);
        FAIL() << "no error";
    } catch (const common::Error& e) {
        EXPECT_EQ(std::string(e.what()), "cannot read " + path + ": No such file or directory");
    }
}

TEST(ReadFile, FolderIsAnError)
{
    const TempFolder folder;
    EXPECT_THROW(storage::readFile(folder.path().string()), common::Error);
}

TEST(ReadFile, ReadsLargeBinaryContentExactly)
{
    const TempFolder folder;
    std::string content;
    for (int i = 0; i < 200000; ++i) content.push_back(static_cast<char>((i * 7919) % 256));
    storage::writeFileAtomic(folder.file("blob"), content);
    EXPECT_EQ(storage::readFile(folder.file("blob")), content);
}

}  // namespace
