// evolution/atomic_file.h: files are written to a temporary name, flushed to disk, then renamed.
#pragma once

#include <string>

namespace evolution {

/// Writes `content` to `path` atomically: `path.tmp.<pid>` is written, fsync'ed and renamed over `path`,
/// then the folder is fsync'ed. A reader sees the old file or the new one, never a truncated one. On any
/// failure (unwritable folder, full disk) throws common::Error naming the path and the OS reason, removes
/// the temporary and leaves the old file in place.
void writeFileAtomic(const std::string& path, const std::string& content);

/// Reads a whole file; throws common::Error "cannot read PATH: reason".
std::string readFile(const std::string& path);

} // namespace evolution
