# evolution: the GA, the tasks (where sim and controller meet), schedules, evaluators, checkpoints.

# The experiment presets, embedded into the library at build time so `evolve` works from any directory.
# Listed explicitly: a new preset file is added here too.
set(LE_PRESET_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/../assets/experiments/incremental.json
  ${CMAKE_CURRENT_SOURCE_DIR}/../assets/experiments/layered.json
  ${CMAKE_CURRENT_SOURCE_DIR}/../assets/experiments/merging-connections.json
  ${CMAKE_CURRENT_SOURCE_DIR}/../assets/experiments/merging.json
  ${CMAKE_CURRENT_SOURCE_DIR}/../assets/experiments/modularised-learning.json
  ${CMAKE_CURRENT_SOURCE_DIR}/../assets/experiments/modularised.json
  ${CMAKE_CURRENT_SOURCE_DIR}/../assets/experiments/monolithic-biased.json
  ${CMAKE_CURRENT_SOURCE_DIR}/../assets/experiments/monolithic-phototaxis-obstacles.json
  ${CMAKE_CURRENT_SOURCE_DIR}/../assets/experiments/monolithic-phototaxis.json
  ${CMAKE_CURRENT_SOURCE_DIR}/../assets/experiments/monolithic.json
)
set(LE_PRESETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/presets_data.cpp)
add_custom_command(
  OUTPUT ${LE_PRESETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${LE_PRESETS_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_presets.cmake
          ${LE_PRESET_FILES}
  DEPENDS ${LE_PRESET_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_presets.cmake
  COMMENT "Embedding the experiment presets (assets/experiments/*.json)"
  VERBATIM
)

add_library(evolution
  src/ga_config.cpp
  src/task.cpp
  src/operators.cpp
  src/ga.cpp
  src/experiment.cpp
  src/evaluator.cpp
  src/run.cpp
  src/base_layers.cpp
  src/checkpoint_reporter.cpp
  src/csv_reporter.cpp
  src/atomic_file.cpp
  src/json_io.cpp
  src/presets.cpp
  ${LE_PRESETS_CPP}
)
add_library(evolution::evolution ALIAS evolution)
target_include_directories(evolution PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(evolution
  PUBLIC controller::controller sim::sim nlohmann_json::nlohmann_json common::common
  PRIVATE Threads::Threads
)
le_set_warnings(evolution)

# Hand-built reference controllers (SPEC section 7), used by replay and the tests.
target_sources(evolution PRIVATE src/reference_controllers.cpp)

# The output folder of an evolve job: manifest, run folders, summary, progress, figures (apps/evolve, apps/plot).
target_sources(evolution PRIVATE
  src/output_folder.cpp
  src/job.cpp
  src/console_progress.cpp
  src/fitness_plot.cpp
)

# Rank tests and summaries for the reproduction.
target_sources(evolution PRIVATE src/statistics.cpp)
# The reproduction's analysis (issue 6): run folders read back, references, comparisons, report (apps/analyze).
target_sources(evolution PRIVATE src/study_folder.cpp src/reproduction.cpp src/reproduction_report.cpp)
