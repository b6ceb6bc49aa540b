# Tests mirror the sources: tests/<lib>/<file>_test.cpp. Label "fast" tests run again under the asan preset.
include(GoogleTest)

# le_add_test_suite(name LABEL label SOURCES ... LIBS ...): one gtest executable, tests discovered by ctest.
function(le_add_test_suite name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/: helpers shared by tests
  le_set_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(strictjson)
add_subdirectory(controller)
add_subdirectory(evolution)
add_subdirectory(storage)
add_subdirectory(study)
if(LE_WITH_MPI)
  add_subdirectory(cluster)
endif()
add_subdirectory(apps)
add_subdirectory(replay)
add_subdirectory(report)

# The dependency direction (apps -> study -> storage -> evolution -> {controller, sim} -> common), checked on
# the sources: each library includes only the libraries below it and links exactly those it includes. The
# second test runs the check on a small bad tree, so the check itself is seen to fail.
add_test(NAME Layering.LibrariesIncludeAndLinkOnlyDownwards COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh)
set_tests_properties(Layering.LibrariesIncludeAndLinkOnlyDownwards PROPERTIES LABELS fast PASS_REGULAR_EXPRESSION "layering: ok")
add_test(NAME Layering.AnUpwardIncludeIsFound
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh ${PROJECT_SOURCE_DIR}/tests/data/layering-bad)
set_tests_properties(Layering.AnUpwardIncludeIsFound PROPERTIES LABELS fast WILL_FAIL TRUE)

# Every relative link of README.md and docs/**/*.md names a file that exists, and its #anchor a heading there; the
# second test runs the check on a small tree with two broken links, so the check itself is seen to find them.
add_test(NAME Links.EveryRelativeLinkOfTheDocsResolves COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-links.sh)
set_tests_properties(Links.EveryRelativeLinkOfTheDocsResolves PROPERTIES LABELS fast PASS_REGULAR_EXPRESSION "links: ok")
add_test(NAME Links.ABrokenLinkIsFound
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-links.sh ${PROJECT_SOURCE_DIR}/tests/data/links-bad)
set_tests_properties(Links.ABrokenLinkIsFound PROPERTIES LABELS fast PASS_REGULAR_EXPRESSION "links: 2 broken links in 2 pages")
