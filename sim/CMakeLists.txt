# sim: the Box2D world (arena, obstacles, lights, differential-drive robot, sensors). Box2D stays in here.
add_library(sim
  src/world_config.cpp
  src/world.cpp
  src/placement.cpp
  src/placement_stress.cpp
  src/allocator.cpp
)
add_library(sim::sim ALIAS sim)
target_include_directories(sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(sim PUBLIC common::common PRIVATE box2d::box2d)
le_set_warnings(sim)
