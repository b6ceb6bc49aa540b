# cli: what the apps' command lines share: Boost.Program_options without prefix guessing, and strict seeds.
add_library(cli STATIC src/command_line.cpp)
add_library(cli::cli ALIAS cli)
target_include_directories(cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cli PUBLIC Boost::program_options PRIVATE common::common)
le_set_warnings(cli)
