# apps: thin mains over the libraries.
add_subdirectory(cli)
add_subdirectory(bench)
add_subdirectory(replay)
add_subdirectory(evolve)
add_subdirectory(plot)
add_subdirectory(analyze)
add_subdirectory(report)
add_subdirectory(study)
