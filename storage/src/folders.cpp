// storage/src/folders.cpp: durable folder creation (mkdir, then fsync of the parent).
#include "storage/folders.h"

#include <cerrno>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace storage {

std::error_code syncFolder(const std::string& folder)
{
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return {errno, std::generic_category()};
    std::error_code error;
    if (::fsync(fd) != 0 && errno != EINVAL) error = {errno, std::generic_category()};
    ::close(fd);
    return error;
}

bool createFolders(const std::string& path, std::error_code& error)
{
    namespace fs = std::filesystem;
    error.clear();
    fs::path prefix;
    for (const fs::path& part : fs::path(path)) {
        if (part.empty()) continue;  // the empty element a trailing '/' leaves
        const fs::path parent = prefix.empty() ? fs::path(".") : prefix;
        prefix /= part;
        struct stat info {};
        if (::stat(prefix.c_str(), &info) == 0) {
            if (!S_ISDIR(info.st_mode)) {
                error = {ENOTDIR, std::generic_category()};
                return false;
            }
            continue;
        }
        if (::mkdir(prefix.c_str(), 0777) != 0 && errno != EEXIST) {
            error = {errno, std::generic_category()};
            return false;
        }
        // The new entry lives in the parent: without this, a crash can lose the folder and all in it.
        error = syncFolder(parent.string());
        if (error) return false;
    }
    return true;
}

} // namespace storage
