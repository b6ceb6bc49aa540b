# common: the pieces every library shares (RNG, the project's error type). Header-only.
add_library(common INTERFACE)
add_library(common::common ALIAS common)
target_include_directories(common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(common INTERFACE cxx_std_20)
