# CLI tests: GoogleTest cases that run the built evolve and plot binaries (paths via compile definitions), and
# one job per folder (evolve_lock_test: a second job against a running one, real processes).
le_add_test_suite(apps_tests LABEL fast
  SOURCES evolve_cli_test.cpp evolve_lock_test.cpp
  LIBS nlohmann_json::nlohmann_json
)
add_dependencies(apps_tests evolve plot)
target_compile_definitions(apps_tests PRIVATE
  EVOLVE_BIN="$<TARGET_FILE:evolve>"
  PLOT_BIN="$<TARGET_FILE:plot>"
  TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
)

# The progress reporter evolve prints with (a reporter plug-in of apps/evolve, tested without the binary).
le_add_test_suite(console_progress_tests LABEL fast
  SOURCES console_progress_test.cpp
  LIBS evolve_lib
)

# Crash safety: evolve killed (SIGKILL) at random points and resumed, a full disk (RLIMIT_FSIZE), an
# unwritable run folder, corrupted and truncated checkpoints. Runs the built evolve; about 10-20 s.
le_add_test_suite(apps_crash_tests LABEL fast
  SOURCES evolve_crash_test.cpp
  LIBS storage::storage
)
add_dependencies(apps_crash_tests evolve)
target_compile_definitions(apps_crash_tests PRIVATE
  EVOLVE_BIN="$<TARGET_FILE:evolve>"
  TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
)

# evolve under mpirun: 2- and 3-rank jobs against the one-process run. Label "mpi", not "fast": Open MPI's
# runtime does not run cleanly under AddressSanitizer (LeakSanitizer reports its allocations at exit).
if(LE_WITH_MPI)
  le_add_test_suite(mpi_cli_tests LABEL mpi SOURCES mpi_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
  add_dependencies(mpi_cli_tests evolve)
  target_compile_definitions(mpi_cli_tests PRIVATE
    EVOLVE_BIN="$<TARGET_FILE:evolve>"
    MPIEXEC_BIN="${MPIEXEC_EXECUTABLE}"
    TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
  )
endif()

# The reproduction pipeline (scripts/reproduce.sh) end to end on its tiny configuration: every experiment and
# sensitivity variant with 2 runs of 2 generations, figures, traces and the report, in seconds. So it cannot rot.
add_test(NAME ReproduceTiny.PipelineRunsEndToEnd
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/reproduce.sh --tiny --fresh --bin ${CMAKE_BINARY_DIR}/apps
          --out ${CMAKE_CURRENT_BINARY_DIR}/scratch/reproduce-tiny --threads 2)
set_tests_properties(ReproduceTiny.PipelineRunsEndToEnd PROPERTIES LABELS slow TIMEOUT 180
  PASS_REGULAR_EXPRESSION "reproduce.sh: done in")

# `analyze task` and `evolve --check-only` with few, short trials (seconds).
le_add_test_suite(analyze_task_cli_tests LABEL fast SOURCES analyze_task_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(analyze_task_cli_tests analyze evolve)
target_compile_definitions(analyze_task_cli_tests PRIVATE
  ANALYZE_BIN="$<TARGET_FILE:analyze>"
  EVOLVE_BIN="$<TARGET_FILE:evolve>"
  LE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
)

# What every app's command line shares (apps/cli): strict seeds, and on the built apps --version, no prefix
# guessing and no negative seed.
le_add_test_suite(apps_command_line_tests LABEL fast SOURCES command_line_test.cpp LIBS cli::cli common::common)
add_dependencies(apps_command_line_tests evolve replay report_app analyze plot bench)
target_compile_definitions(apps_command_line_tests PRIVATE
  EVOLVE_BIN="$<TARGET_FILE:evolve>"
  REPLAY_BIN="$<TARGET_FILE:replay>"
  REPORT_BIN="$<TARGET_FILE:report_app>"
  ANALYZE_BIN="$<TARGET_FILE:analyze>"
  PLOT_BIN="$<TARGET_FILE:plot>"
  BENCH_BIN="$<TARGET_FILE:bench>"
  LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LE_PROJECT_VERSION="${PROJECT_VERSION}"
  TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
)
