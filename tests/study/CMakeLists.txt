# tests/study: rank tests, comparisons, reference scores, the neutral-drift control, trace analysis, study folders, the fitness figure,
# the task check and the reference layer files.
le_add_test_suite(study_tests LABEL fast SOURCES rank_tests_test.cpp reproduction_test.cpp fitness_plot_test.cpp task_check_test.cpp
  LIBS study::study)
target_compile_definitions(study_tests PRIVATE LE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
