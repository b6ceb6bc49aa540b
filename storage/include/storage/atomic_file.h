// storage/atomic_file.h: files are written to a temporary name, flushed to disk, then renamed.
#pragma once

#include <cstddef>
#include <string>

namespace storage {

/// Where a path comes from, which decides what an existing symbolic link (or other non-regular file) there means.
enum class PathOrigin {
    /// A file of an output folder (manifest, checkpoint, generations.csv, summary, figures, report.html, the
    /// lock): the folder may come from someone else, so a link in it is never followed. A write replaces the
    /// link (or FIFO) itself by the new file; a read or append refuses it by name.
    JobFolder,
    /// A path the user typed (`replay --trace FILE`, `report -o FILE`): followed, as the shell's `>` would, so
    /// a link keeps pointing at its target and `/dev/stdout` or a FIFO is written through.
    UserNamed,
};

/// Writes `content` to `path` atomically: `path.tmp.<pid>` is created (never through a link: O_EXCL |
/// O_NOFOLLOW), written, fsync'ed and renamed over `path`, then the folder is fsync'ed. A reader sees the
/// old file or the new one, never a truncated one. On any failure (unwritable folder, full disk) throws
/// common::Error naming the path and the OS reason, removes the temporary and leaves the old file in place.
/// With PathOrigin::JobFolder whatever is at `path` (a symbolic link, a FIFO) is replaced, never followed. With
/// PathOrigin::UserNamed an existing non-regular file is not replaced: a symbolic link is followed (its target is
/// written atomically, the link stays), and a FIFO, terminal or device (`/dev/null`, `/dev/full`) is written
/// through as it is, its write errors thrown the same way.
void writeFileAtomic(const std::string& path, const std::string& content, PathOrigin origin = PathOrigin::JobFolder);

/// "PATH is a symbolic link, not a regular file: remove it" (or "a folder", "a FIFO", ...) if `path` exists
/// and is not a regular file (not followed), "" otherwise: how a job refuses what it will not open in its folder.
std::string notRegularFileProblem(const std::string& path);

/// Opens the file `path` of an output folder with open(2) `flags` (plus O_NOFOLLOW, O_CLOEXEC, O_NOCTTY, and
/// O_NONBLOCK so a planted FIFO never blocks) and `mode` for a created file, and checks that what was opened is a
/// regular file. Throws common::Error notRegularFileProblem's message for a link, FIFO, folder or device, and
/// "cannot <verb> PATH: reason" for any other failure. Returns the descriptor (the caller closes it).
int openJobFile(const std::string& path, int flags, const char* verb, unsigned mode = 0644);

/// The largest file readFile reads by default (1 GiB): far above any file of the project, and a bound on
/// what `--config /dev/zero` or a mistaken path to a disk image can make a tool allocate.
inline constexpr std::size_t kMaxReadBytes = std::size_t{1} << 30;

/// Reads a whole file; throws common::Error "cannot read PATH: reason", or "PATH: larger than N bytes"
/// once more than `maxBytes` have been read (so endless devices and huge files end with a message). With
/// PathOrigin::JobFolder the file is opened by openJobFile: a link or any non-regular file is refused by name.
std::string readFile(const std::string& path, std::size_t maxBytes = kMaxReadBytes,
                     PathOrigin origin = PathOrigin::UserNamed);

}  // namespace storage
