# analyze: the reproduction's analysis (issue 6) over study/; scripts/reproduce.sh calls it.
add_executable(analyze main.cpp flags.cpp task_command.cpp)
target_link_libraries(analyze PRIVATE study::study cli::cli)
le_set_warnings(analyze)
