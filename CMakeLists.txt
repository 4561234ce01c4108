cmake_minimum_required(VERSION 3.25)
project(softcut VERSION 0.1.0 LANGUAGES CXX)

# Release unless the caller asks otherwise: the experiments and benchmarks assume optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SOFTCUT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SOFTCUT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SOFTCUT_BUILD_BENCHMARKS "Build the Google Benchmark drivers" ON)
option(SOFTCUT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SoftcutCompileOptions)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CHOLMOD REQUIRED)
find_package(SUNDIALS REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(VTK REQUIRED COMPONENTS
  CommonCore CommonDataModel IOXML IOLegacy FiltersVerdict)

add_subdirectory(fem)
add_subdirectory(cutting)
add_subdirectory(coupling)
add_subdirectory(scenes)

if(SOFTCUT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOFTCUT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
