# cli: what the apps' command lines share: Boost.Program_options without prefix guessing, strict seeds, and
# --version (the project version and the git commit of the build).

# The commit is read on every build, not at configure time: a target that always runs rewrites the header
# only when its text changed, so a new commit (or an edit that makes the tree dirty) recompiles one file and
# relinks the apps, and an unchanged tree rebuilds nothing.
find_package(Git QUIET)
set(LE_BUILD_INFO_H ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.h)
add_custom_target(cli_build_info
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${LE_BUILD_INFO_H} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DPROGRAM_VERSION=${PROJECT_VERSION} -DGIT=${GIT_EXECUTABLE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${LE_BUILD_INFO_H}
  COMMENT "Reading the git commit of the build"
  VERBATIM
)

add_library(cli STATIC src/command_line.cpp src/stop_signals.cpp src/version.cpp)
add_library(cli::cli ALIAS cli)
target_include_directories(cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(cli PUBLIC Boost::program_options PRIVATE common::common)
add_dependencies(cli cli_build_info)
le_set_warnings(cli)
