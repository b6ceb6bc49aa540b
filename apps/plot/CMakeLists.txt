# plot: the paper-style fitness figure of an evolve output folder (gnuplot).
add_executable(plot main.cpp)
target_link_libraries(plot PRIVATE study::study cli::cli)
le_set_warnings(plot)
