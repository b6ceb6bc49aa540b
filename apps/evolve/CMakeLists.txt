# evolve: runs an experiment (a preset or a file) into an output folder; thin over storage:: (files, job runner) and evolution:: (the GA).
# The console progress reporter is a library of the app's own, so its tests link it without the binary.
add_library(evolve_lib STATIC console_progress.cpp)
target_include_directories(evolve_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(evolve_lib PUBLIC storage::storage evolution::evolution)
le_set_warnings(evolve_lib)

add_executable(evolve
  main.cpp
  commands.cpp
  options.cpp
)
target_include_directories(evolve PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(evolve PRIVATE evolve_lib report::report study::study storage::storage evolution::evolution cli::cli)
if(LE_WITH_MPI)
  # Under mpirun/srun, the job over the ranks (cluster/); a plain `evolve` never initialises MPI.
  target_sources(evolve PRIVATE mpi_main.cpp)
  target_compile_definitions(evolve PRIVATE LE_WITH_MPI)
  target_link_libraries(evolve PRIVATE cluster::cluster)
endif()
le_set_warnings(evolve)
