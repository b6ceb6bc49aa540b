# CLI tests: GoogleTest cases that run the built evolve and plot binaries (paths via compile definitions).
le_add_test_suite(apps_tests LABEL fast
  SOURCES evolve_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json
)
add_dependencies(apps_tests evolve plot)
target_compile_definitions(apps_tests PRIVATE
  EVOLVE_BIN="$<TARGET_FILE:evolve>"
  PLOT_BIN="$<TARGET_FILE:plot>"
  TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
)

# The progress reporter evolve prints with (a library plug-in, tested without the binary).
le_add_test_suite(console_progress_tests LABEL fast
  SOURCES console_progress_test.cpp
  LIBS evolution::evolution
)

# The reproduction pipeline (scripts/reproduce.sh) end to end on its tiny configuration: every experiment and
# sensitivity variant with 2 runs of 2 generations, figures, traces and the report, in seconds. So it cannot rot.
add_test(NAME ReproduceTiny.PipelineRunsEndToEnd
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/reproduce.sh --tiny --fresh --bin ${CMAKE_BINARY_DIR}/apps
          --out ${CMAKE_CURRENT_BINARY_DIR}/scratch/reproduce-tiny --threads 2)
set_tests_properties(ReproduceTiny.PipelineRunsEndToEnd PROPERTIES LABELS slow TIMEOUT 180
  PASS_REGULAR_EXPRESSION "reproduce.sh: done in")
