# A core that reaches up into storage and links a library it never includes (the layering test's bad tree).
add_library(evolution src/run.cpp)
target_link_libraries(evolution PUBLIC controller::controller storage::storage)
