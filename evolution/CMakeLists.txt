# evolution: the GA core: config, operators, ranking and breeding, the tasks (where sim and controller meet),
# experiments as data, evaluators, the resumable run loop and its reporter interface, reference controllers,
# the summary statistic. No file formats and no file I/O: those are storage/'s.
add_library(evolution
  src/ga_config.cpp
  src/task.cpp
  src/operators.cpp
  src/ga.cpp
  src/experiment.cpp
  src/stage_plan.cpp
  src/evaluator.cpp
  src/run.cpp
  src/reference_controllers.cpp
  src/reference_layers.cpp
  src/summary.cpp
  src/trial_score.cpp
  src/trace.cpp
)
add_library(evolution::evolution ALIAS evolution)
target_include_directories(evolution PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(evolution
  PUBLIC controller::controller sim::sim common::common
  PRIVATE Threads::Threads
)
le_set_warnings(evolution)
