// storage/src/folder_lock.cpp: the exclusive lock of an output folder (see folder_lock.h).
#include "storage/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

#include "common/error.h"
#include "storage/atomic_file.h"

namespace storage {

namespace {

// The pid the holder wrote into the lock file ("" if none can be read). The holder writes it right after
// taking the lock, so an empty file is read again for a moment before giving up.
std::string holderPid(int fd)
{
    for (int attempt = 0; attempt < 100; ++attempt) {
        char buffer[32] = {};
        const ssize_t n = pread(fd, buffer, sizeof buffer - 1, 0);
        std::string text = n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : std::string();
        while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
        if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos) return text;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return "";
}

}  // namespace

std::string lockFilePath(const std::string& dir) { return (std::filesystem::path(dir) / kLockFileName).string(); }

FolderLock::FolderLock(const std::string& dir, const std::string& what)
{
    const std::string path = lockFilePath(dir);
    // Opened without following a link, and refused unless a regular file, before anything is truncated: a
    // `.lock` planted as a link to a file elsewhere would otherwise be emptied.
    int fd = -1;
    try {
        fd = openJobFile(path, O_RDWR | O_CREAT, "open the lock file", 0644);
    } catch (const common::Error& e) {
        throw common::Error(what + ": " + e.what());
    }
    int status;
    do {
        status = flock(fd, LOCK_EX | LOCK_NB);
    } while (status != 0 && errno == EINTR);
    if (status != 0) {
        const int error = errno;
        const std::string pid = error == EWOULDBLOCK ? holderPid(fd) : "";
        close(fd);
        if (error != EWOULDBLOCK) throw common::Error(what + ": cannot lock " + path + ": " + std::strerror(error));
        throw common::Error(what + ": in use by another evolve job (" + (pid.empty() ? "pid unknown" : "pid " + pid) +
                            ")");
    }
    const std::string pid = std::to_string(getpid()) + "\n";
    if (ftruncate(fd, 0) != 0 || pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
        const int error = errno;
        close(fd);
        throw common::Error(what + ": cannot write " + path + ": " + std::strerror(error));
    }
    m_fd = fd;
}

FolderLock::FolderLock(FolderLock&& other) noexcept : m_fd(other.m_fd) { other.m_fd = -1; }

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept
{
    if (this != &other) {
        release();
        m_fd = other.m_fd;
        other.m_fd = -1;
    }
    return *this;
}

FolderLock::~FolderLock() { release(); }

void FolderLock::release() noexcept
{
    if (m_fd < 0) return;
    // The pid is cleared while the lock is still held; closing the file releases the lock.
    [[maybe_unused]] const int cleared = ftruncate(m_fd, 0);
    close(m_fd);
    m_fd = -1;
}

}  // namespace storage
