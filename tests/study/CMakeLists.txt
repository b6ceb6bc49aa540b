# tests/study: study folders, rank tests, comparisons, reference scores, the neutral-drift control, trace analysis,
# the study plan, the fitness figure, the task check and the reference layer files.
le_add_test_suite(study_tests LABEL fast
  SOURCES study_folder_test.cpp folder_comparison_test.cpp rank_tests_test.cpp comparisons_test.cpp reference_scores_test.cpp
          neutral_drift_test.cpp learning_traces_test.cpp study_plan_test.cpp fitness_plot_test.cpp child_process_test.cpp task_check_test.cpp
          stage_diagnostics_test.cpp reproduction_steps_test.cpp task_check_steps_test.cpp task_check_evolved_test.cpp
          study_conditions_test.cpp
  LIBS study::study)
target_compile_definitions(study_tests PRIVATE LE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
