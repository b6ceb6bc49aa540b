// storage/src/atomic_file.cpp: whole-file reads and atomic writes (temporary name, fsync, rename).
#include "storage/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/error.h"
#include "storage/folders.h"

namespace storage {

namespace {

/// "cannot write PATH: reason" for the errno value `error`.
[[noreturn]] void failWrite(const std::string& path, int error)
{
    throw common::Error("cannot write " + path + ": " + std::strerror(error));
}

/// The folder holding `path` ("." for a bare file name), to fsync after the rename.
std::string folderOf(const std::string& path)
{
    const std::size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

/// Where a write to `path` lands: `path` itself or, through its chain of symbolic links, the path the last link
/// names, so the link is kept and its target replaced. Throws (ELOOP) after 40 links, as the kernel would.
std::string followLinks(const std::string& path)
{
    std::string current = path;
    for (int hops = 0; hops < 40; ++hops) {
        struct stat info {};
        if (::lstat(current.c_str(), &info) != 0 || !S_ISLNK(info.st_mode)) return current;
        std::string target(4096, '\0');
        const ssize_t length = ::readlink(current.c_str(), target.data(), target.size());
        if (length < 0) failWrite(path, errno);
        target.resize(static_cast<std::size_t>(length));
        current = !target.empty() && target.front() == '/' ? target : folderOf(current) + "/" + target;
    }
    failWrite(path, ELOOP);
}

/// Writes `content` into the existing non-regular file `target` (a FIFO, a terminal, a device) as it is:
/// such a file cannot be replaced by a rename without destroying it, and it holds no old content to keep.
void writeThrough(const std::string& path, const std::string& target, const std::string& content)
{
    const int fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) failWrite(path, errno);
    std::size_t done = 0;
    while (done < content.size()) {
        const ssize_t wrote = ::write(fd, content.data() + done, content.size() - done);
        if (wrote < 0 && errno == EINTR) continue;
        if (wrote <= 0) {
            const int error = wrote < 0 ? errno : EIO;
            ::close(fd);
            failWrite(path, error);
        }
        done += static_cast<std::size_t>(wrote);
    }
    if (::close(fd) != 0) failWrite(path, errno);
}

/// Creates the temporary `temporary` for writing, never through what is already at that name: a stale one of
/// a killed writer with this pid, or a link planted there, is unlinked (the name, never what it points at) first.
int createTemporary(const std::string& path, const std::string& temporary)
{
    for (int attempt = 0; attempt < 2; ++attempt) {
        const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY, 0666);
        if (fd >= 0) return fd;
        if (errno != EEXIST || attempt > 0) break;
        if (::unlink(temporary.c_str()) != 0 && errno != ENOENT) break;
    }
    failWrite(path, errno);
}

const char* kindOf(mode_t mode)
{
    if (S_ISLNK(mode)) return "a symbolic link";
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISSOCK(mode)) return "a socket";
    if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
    return "not a plain file";
}

std::string problemOf(const std::string& path, mode_t mode)
{
    return path + " is " + kindOf(mode) + ", not a regular file: remove it";
}

}  // namespace

std::string notRegularFileProblem(const std::string& path)
{
    struct stat info {};
    if (::lstat(path.c_str(), &info) != 0 || S_ISREG(info.st_mode)) return "";
    return problemOf(path, info.st_mode);
}

int openJobFile(const std::string& path, int flags, const char* verb, unsigned mode)
{
    const int fd =
        ::open(path.c_str(), flags | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY | O_NONBLOCK, static_cast<mode_t>(mode));
    if (fd < 0) {
        const int error = errno;
        // ELOOP (a link), EISDIR (a folder), ENXIO (a FIFO without a reader): said by what is there.
        const std::string problem = notRegularFileProblem(path);
        if (!problem.empty()) throw common::Error(problem);
        throw common::Error(std::string("cannot ") + verb + " " + path + ": " + std::strerror(error));
    }
    struct stat info {};
    if (::fstat(fd, &info) != 0) {
        const int error = errno;
        ::close(fd);
        throw common::Error(std::string("cannot ") + verb + " " + path + ": " + std::strerror(error));
    }
    if (!S_ISREG(info.st_mode)) {
        ::close(fd);
        throw common::Error(problemOf(path, info.st_mode));
    }
    // O_NONBLOCK only kept the open from waiting on a FIFO; a regular file's reads and writes ignore it.
    (void)::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    return fd;
}

void writeFileAtomic(const std::string& path, const std::string& content, PathOrigin origin)
{
    // In a job's folder the name itself is replaced, whatever is there: a link is never followed out of the folder.
    // A path the user named keeps a symbolic link (its target is replaced), and a FIFO or a device is written
    // through, never replaced.
    const std::string target = origin == PathOrigin::UserNamed ? followLinks(path) : path;
    struct stat info {};
    if (origin == PathOrigin::UserNamed && ::stat(target.c_str(), &info) == 0 && !S_ISREG(info.st_mode) &&
        !S_ISDIR(info.st_mode)) {
        writeThrough(path, target, content);
        return;
    }
    const std::string temporary = target + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
    const int fd = createTemporary(path, temporary);
    std::FILE* file = ::fdopen(fd, "wb");
    if (file == nullptr) {
        const int error = errno;
        ::close(fd);
        ::unlink(temporary.c_str());
        failWrite(path, error);
    }

    // Any failure from here on removes the temporary, so the old file (if any) is all that remains.
    int error = 0;
    const auto failed = [&error] { error = errno != 0 ? errno : EIO; };
    errno = 0;
    if (!content.empty() && std::fwrite(content.data(), 1, content.size(), file) != content.size()) failed();
    if (error == 0 && std::fflush(file) != 0) failed();
    if (error == 0 && ::fsync(::fileno(file)) != 0) failed();
    if (std::fclose(file) != 0 && error == 0) failed();
    if (error == 0 && std::rename(temporary.c_str(), target.c_str()) != 0) failed();
    if (error != 0) {
        std::remove(temporary.c_str());
        failWrite(path, error);
    }

    // The new file is in place; syncing the folder makes the rename itself survive a crash.
    const std::error_code folderError = syncFolder(folderOf(target));
    if (folderError) {
        throw common::Error("cannot write " + path + ": " + folderError.message() +
                            " (the file was written, but its folder could not be synced)");
    }
}

std::string readFile(const std::string& path, std::size_t maxBytes, PathOrigin origin)
{
    int fd = -1;
    if (origin == PathOrigin::JobFolder) {
        fd = openJobFile(path, O_RDONLY, "read");
    } else {
        fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
        if (fd < 0) throw common::Error("cannot read " + path + ": " + std::strerror(errno));
    }
    std::string content;
    char buffer[65536];
    int error = 0;
    for (;;) {
        const ssize_t got = ::read(fd, buffer, sizeof buffer);
        if (got < 0 && errno == EINTR) continue;
        // A folder opens fine for reading on Linux; the read then fails with EISDIR.
        if (got < 0) {
            error = errno;
            break;
        }
        if (got == 0) break;
        if (static_cast<std::size_t>(got) > maxBytes - content.size()) {
            ::close(fd);
            throw common::Error("cannot read " + path + ": larger than " + std::to_string(maxBytes) +
                                " bytes (no file of this project is)");
        }
        content.append(buffer, static_cast<std::size_t>(got));
    }
    ::close(fd);
    if (error != 0) throw common::Error("cannot read " + path + ": " + std::strerror(error));
    return content;
}

}  // namespace storage
