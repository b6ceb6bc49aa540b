// storage/folder_lock.h: one job per output folder: an exclusive lock on DIR/.lock for the job's whole life.
#pragma once

#include <string>

namespace storage {

/// The lock file of an output folder (its content: the holder's pid while a job holds it).
inline constexpr const char* kLockFileName = ".lock";

/// An exclusive flock(2) on DIR/.lock, held for as long as the object lives (moved, not copied). The lock
/// belongs to the open file, so it dies with the process: the lock file of a killed job never blocks the
/// next one. The file is never removed (a second job could then lock a new file while a third still held
/// the old one); on release its pid is cleared. Opened close-on-exec, so a child (gnuplot) never inherits it.
class FolderLock {
public:
    /// Holds nothing.
    FolderLock() = default;
    /// Locks the existing folder `dir`, creating its lock file if needed, and writes this process's pid into
    /// it. `what` names the folder in messages (e.g. "--out results/x"). Throws common::Error
    /// "<what>: in use by another evolve job (pid N)" if another process holds the lock, or naming the OS
    /// reason if the lock file cannot be opened; a `.lock` that is not a regular file (a symbolic link, a FIFO, a
    /// folder) is refused by name before anything is written: "<what>: DIR/.lock is a symbolic link, not a
    /// regular file: remove it".
    FolderLock(const std::string& dir, const std::string& what);
    FolderLock(FolderLock&& other) noexcept;
    FolderLock& operator=(FolderLock&& other) noexcept;
    FolderLock(const FolderLock&) = delete;
    FolderLock& operator=(const FolderLock&) = delete;
    ~FolderLock();

    /// Whether this object holds a lock.
    bool held() const { return m_fd >= 0; }

private:
    void release() noexcept;

    int m_fd = -1;
};

/// DIR/.lock.
std::string lockFilePath(const std::string& dir);

}  // namespace storage
