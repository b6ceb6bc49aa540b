// storage/src/folders.cpp: durable folder creation (mkdir, then fsync of the parent).
#include "storage/folders.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/error.h"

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

void createJobSubfolder(const std::string& path)
{
    namespace fs = std::filesystem;
    if (::mkdir(path.c_str(), 0777) == 0) {
        const std::error_code error =
            syncFolder(fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().string());
        if (error) throw common::Error("cannot create " + path + ": " + error.message());
        return;
    }
    const int error = errno;
    struct stat info {};
    // Checked without following: a link named run-000 must not take the run's files out of the job's folder.
    if (error != EEXIST || ::lstat(path.c_str(), &info) != 0)
        throw common::Error("cannot create " + path + ": " + std::strerror(error));
    if (S_ISLNK(info.st_mode)) throw common::Error(path + " is a symbolic link, not a folder: remove it");
    if (!S_ISDIR(info.st_mode)) throw common::Error(path + " is a file, not a folder: remove it");
}

}  // namespace storage
