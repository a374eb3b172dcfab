cmake_minimum_required(VERSION 3.20)
# C is enabled because VTK 9.1's CMake package needs MPI::MPI_C (see DESIGN.md §2).
project(TrueSeams VERSION 0.1.0 LANGUAGES C CXX)

option(TRUESEAMS_BUILD_PLUGIN "Build the MeshLab 2020.09 filter plugin (meshlabserver)" ON)
option(TRUESEAMS_BUILD_PLUGIN_2025
  "Build the MeshLab 2025.07 / PyMeshLab filter plugin when its SDK headers and libmeshlab-common.so are found" ON)
option(TRUESEAMS_BUILD_VIZ "Build trueseams-validate (CGAL + VTK)" ON)
option(TRUESEAMS_BUILD_TESTS "Build the Catch2 test suite" ON)
option(TRUESEAMS_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(NLopt REQUIRED)
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB QUIET)

if(TRUESEAMS_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(core)

if(TRUESEAMS_BUILD_VIZ)
  add_subdirectory(viz)
endif()

if(TRUESEAMS_BUILD_PLUGIN OR TRUESEAMS_BUILD_PLUGIN_2025)
  add_subdirectory(plugin)
endif()

if(TRUESEAMS_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(TRUESEAMS_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
