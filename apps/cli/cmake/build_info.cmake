# apps/cli/cmake/build_info.cmake: run on every build (`cmake -P`, by the target cli_build_info): writes OUTPUT,
# the header with the program version and the git commit of SOURCE_DIR, and only when its text changed, so
# nothing is recompiled needlessly. The commit: `git rev-parse HEAD`, "-dirty" appended when tracked files
# differ from it (`git status --porcelain --untracked-files=no`), "unknown" without git or a checkout.
# Arguments: -DOUTPUT=FILE -DSOURCE_DIR=DIR -DPROGRAM_VERSION=X.Y.Z [-DGIT=/usr/bin/git]
set(commit "unknown")
if(GIT)
  set(ENV{GIT_OPTIONAL_LOCKS} 0)  # read only: a build never takes the index lock from the user's git
  execute_process(COMMAND ${GIT} rev-parse HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE head RESULT_VARIABLE head_result OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(head_result EQUAL 0 AND NOT head STREQUAL "")
    set(commit "${head}")
    execute_process(COMMAND ${GIT} status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
                    OUTPUT_VARIABLE changes RESULT_VARIABLE status_result ERROR_QUIET)
    if(NOT status_result EQUAL 0 OR NOT changes STREQUAL "")
      string(APPEND commit "-dirty")
    endif()
  endif()
endif()

set(text "// build_info.h (generated on every build by apps/cli/cmake/build_info.cmake; do not edit).
#pragma once

namespace build_info {

/// PROJECT_VERSION of the top-level CMakeLists.txt.
inline constexpr const char* kProgramVersion = \"${PROGRAM_VERSION}\";
/// `git rev-parse HEAD` at build time (\"-dirty\": with uncommitted changes), or \"unknown\".
inline constexpr const char* kGitCommit = \"${commit}\";

} // namespace build_info
")
set(old "")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
