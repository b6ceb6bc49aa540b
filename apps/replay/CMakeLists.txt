# replay: re-runs a saved controller on its trials (bit-for-bit check), traces and draws one of them.
# The drawing (Cairo, giflib) lives here, not in the libraries: only replay draws.
find_library(LE_GIF_LIBRARY gif REQUIRED)
find_path(LE_GIF_INCLUDE_DIR gif_lib.h REQUIRED)

add_library(replay_lib STATIC
  options.cpp
  subject.cpp
  trace.cpp
  render.cpp
)
target_include_directories(replay_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${LE_GIF_INCLUDE_DIR})
target_link_libraries(replay_lib
  PUBLIC storage::storage evolution::evolution cli::cli
  PRIVATE PkgConfig::CAIRO ${LE_GIF_LIBRARY}
)
le_set_warnings(replay_lib)

add_executable(replay main.cpp)
target_link_libraries(replay PRIVATE replay_lib)
le_set_warnings(replay)
