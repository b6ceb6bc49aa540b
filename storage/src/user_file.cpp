// storage/src/user_file.cpp: whole-file reads of user files, sized by kind before they are read.
#include "storage/user_file.h"

#include <sys/stat.h>

#include "common/error.h"
#include "storage/atomic_file.h"

namespace storage {

const char* toString(FileKind kind)
{
    switch (kind) {
    case FileKind::Experiment: return "experiment";
    case FileKind::World: return "world";
    case FileKind::Controller: return "controller";
    case FileKind::Layer: return "layer";
    case FileKind::Checkpoint: return "checkpoint";
    case FileKind::Manifest: return "manifest";
    case FileKind::Summary: return "summary";
    case FileKind::StudyPlan: return "study plan";
    case FileKind::Layout: return "layout";
    }
    return "?";
}

std::size_t maxFileBytes(FileKind kind)
{
    constexpr std::size_t kMiB = std::size_t{1} << 20;
    return kind == FileKind::Checkpoint ? 256 * kMiB : 16 * kMiB;
}

std::string readUserFile(const std::string& path, FileKind kind)
{
    const std::size_t limit = maxFileBytes(kind);
    // A checkpoint, manifest or summary is a job folder's own file (a folder that may come from someone else):
    // never read through a link, which could point anywhere on the machine.
    const bool inJobFolder = kind == FileKind::Checkpoint || kind == FileKind::Manifest || kind == FileKind::Summary;
    if (inJobFolder) {
        const std::string problem = notRegularFileProblem(path);
        if (!problem.empty()) throw common::Error(problem);
    }
    struct stat info {};
    // Only a regular file's size is known beforehand; a missing file is readFile's "cannot read" message.
    if (::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) && static_cast<std::size_t>(info.st_size) > limit) {
        throw common::Error(path + ": " + std::to_string(info.st_size) + " bytes, more than the " +
                            std::to_string(limit) + (kind == FileKind::Experiment ? " an " : " a ") + toString(kind) +
                            " file may have");
    }
    return readFile(path, limit, inJobFolder ? PathOrigin::JobFolder : PathOrigin::UserNamed);
}

}  // namespace storage
