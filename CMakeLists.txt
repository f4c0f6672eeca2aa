cmake_minimum_required(VERSION 3.25)
project(pgff VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Particle-Guided Feature Fusion LiDAR-inertial mapping")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # A default, not a forced type: -DCMAKE_BUILD_TYPE=... always wins.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PGFF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PGFF_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(PGFF_WERROR "Treat warnings as errors" OFF)
option(PGFF_BUILD_FUZZERS "Build the libFuzzer harnesses of fuzz/ (clang only; scripts/fuzz.sh)" OFF)
set(PGFF_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the real recordings and golden values (tests skip when absent)")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(PgffModule)

# Debian packages only (scripts/install_deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(Open3D REQUIRED)
find_package(OpenMP REQUIRED)  # only to pin Open3D's registration to one thread (loop/verification.cc)
find_package(Ceres REQUIRED)  # pose graph (graph module)

add_subdirectory(src)
add_subdirectory(data_loaders)
add_subdirectory(render)
# The viewer (issue 23) needs Open3D's GUI resources (Debian package open3d-gui-data) at run time and an X
# display; without it `pgff view` says how it was built and the rest of pgff is unchanged.
set(PGFF_OPEN3D_RESOURCES_DIR "/usr/share/open3d-gui/resources" CACHE PATH
    "Open3D GUI resources (fonts, Filament materials) for the viewer")
if(EXISTS "${PGFF_OPEN3D_RESOURCES_DIR}/defaultUnlit.filamat")
  set(PGFF_VIEWER_DEFAULT ON)
else()
  set(PGFF_VIEWER_DEFAULT OFF)
endif()
option(PGFF_BUILD_VIEWER "Build `pgff view` (Open3D GUI; on when the GUI resources are found)"
       ${PGFF_VIEWER_DEFAULT})
if(PGFF_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()
add_subdirectory(src/cli ${CMAKE_BINARY_DIR}/cli)

if(PGFF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(PGFF_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(PGFF_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
