// storage/src/atomic_file.cpp: whole-file reads and atomic writes (temporary name, fsync, rename).
#include "storage/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include "common/error.h"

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

/// Makes the rename durable. Some file systems cannot fsync a folder (EINVAL): nothing more can be done there.
int syncFolder(const std::string& folder)
{
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return errno;
    int error = 0;
    if (::fsync(fd) != 0 && errno != EINVAL) error = errno;
    ::close(fd);
    return error;
}

} // namespace

void writeFileAtomic(const std::string& path, const std::string& content)
{
    const std::string temporary = path + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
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
    if (error == 0 && std::rename(temporary.c_str(), path.c_str()) != 0) failed();
    if (error != 0) {
        std::remove(temporary.c_str());
        failWrite(path, error);
    }

    // The new file is in place; syncing the folder makes the rename itself survive a crash.
    const int folderError = syncFolder(folderOf(path));
    if (folderError != 0) {
        throw common::Error("cannot write " + path + ": " + std::strerror(folderError) +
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
