# cluster: MPI distribution of evolve jobs (an MpiEvaluator behind evolution::Evaluator, whole runs per rank).
# Built only with LE_WITH_MPI; nothing else in the project depends on it except apps/evolve.
add_library(cluster
  src/wire.cpp
  src/partition.cpp
  src/mpi_session.cpp
  src/mpi_evaluator.cpp
  src/distributed_job.cpp
)
add_library(cluster::cluster ALIAS cluster)
target_include_directories(cluster PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cluster PUBLIC storage::storage evolution::evolution controller::controller common::common MPI::MPI_CXX)
le_set_warnings(cluster)
