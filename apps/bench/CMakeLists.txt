# bench: one executable: the floor, the network step, the control step and whole generations (own harness,
# table or --json), plus the Google Benchmark cases of sim and controller behind `bench --cases`.
find_package(benchmark REQUIRED)
add_executable(bench
  main.cpp
  harness.cpp
  floor.cpp
  suite.cpp
  sim_bench.cpp
  controller_bench.cpp
)
target_link_libraries(bench PRIVATE storage::storage evolution::evolution sim::sim controller::controller box2d::box2d benchmark::benchmark
                      cli::cli)
le_set_warnings(bench)
