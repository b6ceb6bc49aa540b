# storage: every file a job reads and writes: experiment, controller and layer, checkpoint, batch settings,
# manifest and summary files (nlohmann-json, one strict reader), generations.csv, atomic writes, the embedded
# presets, base layers, the output folder, the file reporters and the job runner that writes a folder.

# The experiment presets, embedded into the library at build time so `evolve` works from any directory.
# Listed explicitly: a new preset file is added here too.
set(LE_PRESET_FILES
  ${PROJECT_SOURCE_DIR}/assets/experiments/incremental.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/layered.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/merging-connections.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/merging.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/modularised-learning.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/modularised.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/monolithic-biased.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/monolithic-phototaxis-obstacles.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/monolithic-phototaxis.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/monolithic.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/stack-escape-all-at-once.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/stack-escape-layered.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/stack-l1l3-all-at-once.json
  ${PROJECT_SOURCE_DIR}/assets/experiments/stack-l1l3-layered.json
)
set(LE_PRESETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/presets_data.cpp)
add_custom_command(
  OUTPUT ${LE_PRESETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${LE_PRESETS_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/embed_json.cmake
          ${LE_PRESET_FILES}
  DEPENDS ${LE_PRESET_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_json.cmake
  COMMENT "Embedding the experiment presets (assets/experiments/*.json)"
  VERBATIM
)

# The world profiles (assets/worlds/*.json), embedded the same way: `--world NAME` and an experiment's
# "worldProfile" name one of them. Listed explicitly too.
set(LE_WORLD_FILES
  ${PROJECT_SOURCE_DIR}/assets/worlds/calibrated.json
  ${PROJECT_SOURCE_DIR}/assets/worlds/spec-v2.json
)
set(LE_WORLDS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/worlds_data.cpp)
add_custom_command(
  OUTPUT ${LE_WORLDS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${LE_WORLDS_CPP} -DFUNCTION=embeddedWorlds
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_json.cmake ${LE_WORLD_FILES}
  DEPENDS ${LE_WORLD_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_json.cmake
  COMMENT "Embedding the world profiles (assets/worlds/*.json)"
  VERBATIM
)

add_library(storage
  src/append_file.cpp
  src/atomic_file.cpp
  src/folders.cpp
  src/user_file.cpp
  src/json_reader.cpp
  src/json_text.cpp
  src/world_file.cpp
  src/experiment_file.cpp
  src/controller_file.cpp
  src/checkpoint_file.cpp
  src/batch_settings.cpp
  src/manifest.cpp
  src/presets.cpp
  src/experiment_source.cpp
  ${LE_PRESETS_CPP}
  src/world_profile.cpp
  ${LE_WORLDS_CPP}
  src/base_layers.cpp
  src/folder_lock.cpp
  src/output_folder.cpp
  src/summary_file.cpp
  src/csv.cpp
  src/generations_csv.cpp
  src/csv_reporter.cpp
  src/retests_csv.cpp
  src/checkpoint_reporter.cpp
  src/job.cpp
)

add_library(storage::storage ALIAS storage)
target_include_directories(storage PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(storage
  PUBLIC evolution::evolution controller::controller sim::sim strictjson::strictjson common::common nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads
)
le_set_warnings(storage)
