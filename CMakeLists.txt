# Layered evolution of subsumption neurocontrollers (Togelius 2004), reimplemented.
cmake_minimum_required(VERSION 3.25)
project(layered_evolution VERSION 0.1.0 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are refused: use a preset, e.g. `cmake --preset release`.")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(LE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI turns this on)" OFF)
option(LE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

include(cmake/warnings.cmake)

# Determinism: no fused multiply-add contraction, so results do not depend on what the compiler fuses.
add_compile_options(-ffp-contract=off)
if(LE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(box2d 2.4 REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# MPI (Open MPI from Debian: libopenmpi-dev, openmpi-bin) for `mpirun evolve`: on by default when found.
# The C API from C++: the deprecated C++ bindings' header is skipped.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(LE_WITH_MPI "Build the MPI distribution of evolve (cluster/); default: on when MPI is found" ${MPI_CXX_FOUND})
if(LE_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "LE_WITH_MPI=ON but no MPI was found: install libopenmpi-dev and openmpi-bin "
                        "(scripts/install-deps.sh) or configure with -DLE_WITH_MPI=OFF")
  endif()
  message(STATUS "MPI: on (MPI ${MPI_CXX_VERSION}, launcher ${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "MPI: off (evolve runs in one process only)")
endif()

add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(controller)
add_subdirectory(evolution)
if(LE_WITH_MPI)
  add_subdirectory(cluster)
endif()
add_subdirectory(apps)

if(LE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
