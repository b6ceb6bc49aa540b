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

} // namespace

void writeFileAtomic(const std::string& path, const std::string& content)
{
    // A symbolic link stays a link (its target is replaced); a FIFO or a device is written through, never replaced.
    const std::string target = followLinks(path);
    struct stat info {};
    if (::stat(target.c_str(), &info) == 0 && !S_ISREG(info.st_mode) && !S_ISDIR(info.st_mode)) {
        writeThrough(path, target, content);
        return;
    }
    const std::string temporary = target + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
    std::FILE* file = std::fopen(temporary.c_str(), "wb");
    if (file == nullptr) failWrite(path, errno);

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

std::string readFile(const std::string& path, std::size_t maxBytes)
{
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) throw common::Error("cannot read " + path + ": " + std::strerror(errno));
    std::string content;
    char buffer[65536];
    for (;;) {
        const std::size_t got = std::fread(buffer, 1, sizeof buffer, file);
        if (got > maxBytes - content.size()) {
            std::fclose(file);
            throw common::Error("cannot read " + path + ": larger than " + std::to_string(maxBytes) +
                                " bytes (no file of this project is)");
        }
        content.append(buffer, got);
        if (got < sizeof buffer) break;
    }
    // A folder opens fine for reading on Linux; the read then fails with EISDIR.
    const int error = std::ferror(file) != 0 ? errno : 0;
    std::fclose(file);
    if (error != 0) throw common::Error("cannot read " + path + ": " + std::strerror(error));
    return content;
}

} // namespace storage
