# controller: feed-forward tanh networks, plastic synapses, the layered controller. Knows nothing of Box2D.
add_library(controller
  src/genome.cpp
  src/plasticity.cpp
  src/network.cpp
  src/connection_layer.cpp
  src/layered_controller.cpp
  src/paper_layouts.cpp
)
add_library(controller::controller ALIAS controller)
target_include_directories(controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(controller PUBLIC common::common Eigen3::Eigen)
le_set_warnings(controller)
# Lets GCC if-convert and vectorise the tanh loops; no value changes (no fast-math, no FMA contraction).
target_compile_options(controller PRIVATE -fno-trapping-math)
