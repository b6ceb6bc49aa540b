# sim tests: the fast suite runs everywhere (also under the sanitizers); the slow one holds the long
# invariant sweeps. box2d_facts_test.cpp checks Box2D behaviour the world relies on, so it links Box2D.
le_add_test_suite(sim_tests LABEL fast
  SOURCES world_config_test.cpp world_test.cpp world_sensor_test.cpp world_placement_test.cpp placement_stress_test.cpp
          box2d_facts_test.cpp
  LIBS sim::sim box2d::box2d)
le_add_test_suite(sim_slow_tests LABEL slow
  SOURCES world_slow_test.cpp
  LIBS sim::sim)
