# tests/study: rank tests, comparisons, reference scores, the neutral-drift control, trace analysis, study folders, the fitness figure.
le_add_test_suite(study_tests LABEL fast SOURCES rank_tests_test.cpp reproduction_test.cpp fitness_plot_test.cpp LIBS study::study)
