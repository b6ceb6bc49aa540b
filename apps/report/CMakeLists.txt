# report: the self-contained HTML report of one or more evolve output folders; thin over report::.
add_executable(report_app main.cpp)
set_target_properties(report_app PROPERTIES OUTPUT_NAME report)
target_link_libraries(report_app PRIVATE report::report cli::cli)
le_set_warnings(report_app)
