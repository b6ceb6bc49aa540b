# tests/evolution: the GA, tasks, run loop and the file formats.

# File formats (experiments, presets, controllers, layers, checkpoints) and atomic file writes.
le_add_test_suite(evolution_io_tests LABEL fast SOURCES json_io_test.cpp atomic_file_test.cpp presets_test.cpp
                  LIBS evolution::evolution)
# The presets test compares the embedded texts with the files in assets/experiments.
target_compile_definitions(evolution_io_tests PRIVATE LE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")

# The GA core, tasks and the run loop: counts, freezing, determinism across threads, resume.
le_add_test_suite(evolution_tests LABEL fast SOURCES ga_test.cpp run_test.cpp statistics_test.cpp reproduction_test.cpp job_test.cpp
                  LIBS evolution::evolution)
# A short real evolution (tens of seconds): slow label, not run under the sanitizers.
le_add_test_suite(evolution_slow_tests LABEL slow SOURCES evolve_phototaxis_test.cpp LIBS evolution::evolution)
