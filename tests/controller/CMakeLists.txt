# controller tests: one file per source of controller/src.
le_add_test_suite(controller_tests LABEL fast
  SOURCES
    genome_test.cpp
    plasticity_test.cpp
    network_test.cpp
    connection_layer_test.cpp
    layered_controller_test.cpp
    subsumption_switch_test.cpp
    paper_layouts_test.cpp
    layout_definition_test.cpp
  LIBS controller::controller nlohmann_json::nlohmann_json
)
