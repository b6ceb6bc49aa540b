# tests/evolution: the GA core: operators, ranking and breeding, tasks, the run loop, reference controllers,
# the summary statistic, scores over trials.
le_add_test_suite(evolution_tests LABEL fast
  SOURCES experiment_test.cpp ga_test.cpp run_test.cpp census_test.cpp reference_controllers_test.cpp stage_plan_test.cpp summary_test.cpp
          trial_score_test.cpp
  LIBS evolution::evolution)
# A short real evolution (tens of seconds): slow label, not run under the sanitizers.
le_add_test_suite(evolution_slow_tests LABEL slow SOURCES evolve_phototaxis_test.cpp LIBS evolution::evolution)
