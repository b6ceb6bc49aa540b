add_library(storage src/job.cpp)
target_link_libraries(storage PUBLIC evolution::evolution)
