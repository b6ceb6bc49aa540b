# The layout files (assets/layouts/*.json), embedded so a stage's "controller" name works from any directory. In this
# order: the paper's five first (errors list them so).
set(LE_LAYOUT_FILES
  ${PROJECT_SOURCE_DIR}/assets/layouts/mono.json
  ${PROJECT_SOURCE_DIR}/assets/layouts/mono-conditional.json
  ${PROJECT_SOURCE_DIR}/assets/layouts/L1.json
  ${PROJECT_SOURCE_DIR}/assets/layouts/L1+L2.json
  ${PROJECT_SOURCE_DIR}/assets/layouts/L1+L2+L3.json
  ${PROJECT_SOURCE_DIR}/assets/layouts/L1+L3.json
  ${PROJECT_SOURCE_DIR}/assets/layouts/L1+L2+L3+L4.json
)
set(LE_LAYOUTS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_layouts.cpp)
add_custom_command(
  OUTPUT ${LE_LAYOUTS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${LE_LAYOUTS_CPP} -DFUNCTION=embeddedLayouts -DNAMESPACE=controller::detail
          -DINCLUDE=embedded_layouts.h -DTYPE=EmbeddedLayout -P ${PROJECT_SOURCE_DIR}/cmake/embed_json.cmake ${LE_LAYOUT_FILES}
  DEPENDS ${LE_LAYOUT_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_json.cmake
  COMMENT "Embedding the layouts (assets/layouts/*.json)"
  VERBATIM
)

# controller: feed-forward tanh networks, plastic synapses, the layered controller. Knows nothing of Box2D.
add_library(controller
  src/genome.cpp
  src/plasticity.cpp
  src/network.cpp
  src/connection_layer.cpp
  src/layered_controller.cpp
  src/subsumption_switch.cpp
  src/paper_layouts.cpp
  src/layout_definition.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_layouts.cpp
)
add_library(controller::controller ALIAS controller)
target_include_directories(controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(controller PUBLIC common::common Eigen3::Eigen PRIVATE strictjson::strictjson)
le_set_warnings(controller)
# Lets GCC if-convert and vectorise the tanh loops; no value changes (no fast-math, no FMA contraction).
target_compile_options(controller PRIVATE -fno-trapping-math)
