# tests/storage: the file formats (experiments, presets, controllers, layers, checkpoints), atomic writes,
# the output folder and the job runner.
le_add_test_suite(storage_tests LABEL fast
  SOURCES json_io_test.cpp atomic_file_test.cpp presets_test.cpp job_test.cpp
  LIBS storage::storage)
# The presets test compares the embedded texts with the files in assets/experiments.
target_compile_definitions(storage_tests PRIVATE LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
