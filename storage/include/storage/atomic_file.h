// storage/atomic_file.h: files are written to a temporary name, flushed to disk, then renamed.
#pragma once

#include <cstddef>
#include <string>

namespace storage {

/// Writes `content` to `path` atomically: `path.tmp.<pid>` is written, fsync'ed and renamed over `path`,
/// then the folder is fsync'ed. A reader sees the old file or the new one, never a truncated one. On any
/// failure (unwritable folder, full disk) throws common::Error naming the path and the OS reason, removes
/// the temporary and leaves the old file in place. An existing file that is not a regular file is never replaced:
/// a symbolic link is followed (its target is written atomically, the link stays), and a FIFO, terminal or
/// device (`/dev/null`, `/dev/full`) is written through as it is, its write errors thrown the same way.
void writeFileAtomic(const std::string& path, const std::string& content);

/// The largest file readFile reads by default (1 GiB): far above any file of the project, and a bound on
/// what `--config /dev/zero` or a mistaken path to a disk image can make a tool allocate.
inline constexpr std::size_t kMaxReadBytes = std::size_t{1} << 30;

/// Reads a whole file; throws common::Error "cannot read PATH: reason", or "PATH: larger than N bytes"
/// once more than `maxBytes` have been read (so endless devices and huge files end with a message).
std::string readFile(const std::string& path, std::size_t maxBytes = kMaxReadBytes);

} // namespace storage
