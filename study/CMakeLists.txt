# study: the analysis across finished run folders: the study plan, reading them back, rank tests, the paper's
# comparisons, reference scores, the neutral-drift control, learning-trace analysis, fitness figures and the report.
add_library(study
  src/study_folder.cpp
  src/rank_tests.cpp
  src/reference_scores.cpp
  src/comparisons.cpp
  src/neutral_drift.cpp
  src/learning_traces.cpp
  src/study_plan.cpp
  src/study_plan_conditions.cpp
  src/study_runner.cpp
  src/reproduction_report.cpp
  src/reproduction_study.cpp
  src/reproduction_tables.cpp
  src/fitness_plot.cpp
  src/child_process.cpp
  src/task_check.cpp
  src/task_check_criteria.cpp
  src/task_check_report.cpp
  src/task_check_evolved.cpp
  src/reference_search.cpp
  src/stage_diagnostics.cpp
  src/folder_comparison.cpp
)
add_library(study::study ALIAS study)
target_include_directories(study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(study PUBLIC storage::storage evolution::evolution sim::sim controller::controller strictjson::strictjson
  PRIVATE common::common nlohmann_json::nlohmann_json)
le_set_warnings(study)
