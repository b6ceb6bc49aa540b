# strictjson: the one strict JSON reader every file format is read with (the parse with its limits and duplicate
# keys refused, objects checked against their keys, typed values with "SOURCE: key.path: expected X, got Y").
# Below controller, so the layout files it parses read as storage's formats do.
add_library(strictjson
  src/parse.cpp
  src/reader.cpp
)
add_library(strictjson::strictjson ALIAS strictjson)
target_include_directories(strictjson PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(strictjson PUBLIC common::common nlohmann_json::nlohmann_json)
le_set_warnings(strictjson)
