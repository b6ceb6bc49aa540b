// apps/cli/src/version.cpp: the version and commit of the build (see cli/version.h), from the header that
// cmake/build_info.cmake rewrites on a build only when the commit or the version changed.
#include "cli/version.h"

#include "build_info.h"

namespace cli {

const char* programVersion() { return build_info::kProgramVersion; }

const char* gitCommit() { return build_info::kGitCommit; }

std::string versionText(const std::string& program)
{
    return program + " " + programVersion() + " (commit " + gitCommit() + ")\n";
}

}  // namespace cli
