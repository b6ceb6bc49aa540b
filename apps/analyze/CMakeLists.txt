# analyze: the reproduction's analysis (issue 6) over study/; scripts/reproduce.sh calls it.
add_executable(analyze main.cpp)
target_link_libraries(analyze PRIVATE study::study Boost::program_options)
le_set_warnings(analyze)
