cmake_minimum_required(VERSION 3.25)
project(vipro VERSION 0.1.0 DESCRIPTION "Headless co-simulator for networked mobile robots" LANGUAGES CXX)

# Tests, tools and benchmarks are built only when vipro is the top-level project.
if(PROJECT_IS_TOP_LEVEL)
  set(_vipro_top ON)
else()
  set(_vipro_top OFF)
endif()
option(VIPRO_BUILD_TESTS "Build the Catch2 and CLI test suites" ${_vipro_top})
option(VIPRO_BUILD_BENCH "Build the Google Benchmark programs in tools/bench" ${_vipro_top})
option(VIPRO_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ${_vipro_top})
option(VIPRO_NATIVE "Tune for the build machine (-march=native); results stay bit-identical" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(cmake/vipro_options.cmake)

find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(box2d 2.4 REQUIRED)

add_subdirectory(src)

if(VIPRO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VIPRO_BUILD_BENCH)
  add_subdirectory(tools/bench)
endif()

include(cmake/vipro_install.cmake)
