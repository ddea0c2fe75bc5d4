cmake_minimum_required(VERSION 3.22)

project(auvplan
  VERSION 0.1.0
  DESCRIPTION "Path planning for autonomous underwater vehicles in fish farms (OMPL global + Ipopt NMPC local)"
  LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(AUVPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(AUVPLAN_BUILD_BENCH "Build the benchmarks" ON)
option(AUVPLAN_BUILD_EXAMPLES "Build the examples" ON)
option(AUVPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AUVPLAN_WERROR "Treat warnings as errors" OFF)
option(AUVPLAN_FUZZ "Build the libFuzzer targets (clang only; instruments everything with ASan + UBSan)" OFF)

include(cmake/AuvplanTooling.cmake)
include(cmake/AuvplanDependencies.cmake)

# libFuzzer (scripts/fuzz.sh): every target gets the fuzzer's coverage instrumentation and the
# sanitizers, so that the loader and everything it calls are checked; only the fuzz targets
# link libFuzzer's main.
set(AUVPLAN_FUZZ_TARGETS OFF)
if(AUVPLAN_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(AUVPLAN_FUZZ_TARGETS ON)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(AUVPLAN_FUZZ)
  message(WARNING "auvplan: AUVPLAN_FUZZ needs clang (CC=clang CXX=clang++); the fuzz targets are not built")
endif()

# Everything includes from the repository root: #include "environment/World.h".
add_library(auvplan_options INTERFACE)
target_include_directories(auvplan_options INTERFACE ${PROJECT_SOURCE_DIR})
auvplan_set_warnings(auvplan_options)

add_subdirectory(environment)
add_subdirectory(global)
add_subdirectory(local)
add_subdirectory(mission)
add_subdirectory(bench)   # the benchmark library is part of `auvplan bench`
add_subdirectory(apps)
add_subdirectory(tools)

if(AUVPLAN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(AUVPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AUVPLAN_FUZZ_TARGETS)
  add_subdirectory(tests/fuzz)
endif()
