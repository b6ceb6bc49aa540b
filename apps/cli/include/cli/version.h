// cli/version.h: the program version and the git commit of the build (read at build time, not configure).
#pragma once

#include <string>

namespace cli {

/// PROJECT_VERSION of the top-level CMakeLists.txt, e.g. "0.1.0".
const char* programVersion();

/// The commit the binaries were built from, read on every build: `git rev-parse HEAD` of the source tree,
/// with "-dirty" appended when tracked files had uncommitted changes, or "unknown" outside a git checkout.
const char* gitCommit();

/// The help line of every app's `--version`.
inline constexpr const char* kVersionHelp = "print the version and the git commit this build was made from";

/// What `--version` prints: "<program> <programVersion()> (commit <gitCommit()>)\n".
std::string versionText(const std::string& program);

}  // namespace cli
