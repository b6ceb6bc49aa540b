# bench: throughput of the simulation, the networks and whole generations (Google Benchmark).
find_package(benchmark REQUIRED)
add_executable(bench
  sim_bench.cpp
  controller_bench.cpp
)
target_link_libraries(bench PRIVATE sim::sim controller::controller box2d::box2d benchmark::benchmark benchmark::benchmark_main)
le_set_warnings(bench)
