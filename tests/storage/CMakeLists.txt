# tests/storage: the file formats (experiments, presets, worlds, controllers, layers, checkpoints, batch
# settings, manifests, summaries, generations.csv, CSV fields), JSON text, atomic writes, base layers, the
# output folder and the job runner.
le_add_test_suite(storage_tests LABEL fast
  SOURCES json_text_test.cpp experiment_file_test.cpp world_file_test.cpp controller_file_test.cpp
          checkpoint_file_test.cpp batch_settings_test.cpp manifest_test.cpp
          atomic_file_test.cpp presets_test.cpp job_test.cpp csv_test.cpp generations_csv_test.cpp
          summary_file_test.cpp output_folder_test.cpp base_layers_test.cpp world_profile_test.cpp
          user_file_test.cpp folders_test.cpp folder_lock_test.cpp census_files_test.cpp
  LIBS storage::storage)
# The presets test compares the embedded texts with the files in assets/experiments; the manifest test
# loads every manifest committed under docs/reproduction/data.
target_compile_definitions(storage_tests PRIVATE LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
