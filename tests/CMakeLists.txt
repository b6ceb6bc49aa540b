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

add_subdirectory(sim)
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
