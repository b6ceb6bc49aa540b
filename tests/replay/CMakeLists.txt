# tests/replay: the replay app end to end (run as a process).
find_library(LE_TEST_GIF_LIBRARY gif REQUIRED)
le_add_test_suite(replay_tests LABEL fast
  SOURCES replay_test.cpp
  LIBS storage::storage ${LE_TEST_GIF_LIBRARY})
add_dependencies(replay_tests replay)
target_compile_definitions(replay_tests PRIVATE REPLAY_BINARY="$<TARGET_FILE:replay>" ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
# The end-to-end evolve -> replay test runs only when the evolve app is part of the build.
if(TARGET evolve)
  add_dependencies(replay_tests evolve)
  target_compile_definitions(replay_tests PRIVATE EVOLVE_BINARY="$<TARGET_FILE:evolve>")
endif()
