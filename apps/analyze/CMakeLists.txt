# analyze: the reproduction's analysis (issue 6) over evolution/reproduction.h; scripts/reproduce.sh calls it.
add_executable(analyze main.cpp)
target_link_libraries(analyze PRIVATE evolution::evolution Boost::program_options)
le_set_warnings(analyze)
