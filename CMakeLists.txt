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
option(AUVPLAN_BUILD_PYTHON "Build the Python module (python/, pybind11) into build/python/" ON)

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

add_library(auvplan_options INTERFACE)
auvplan_set_warnings(auvplan_options)

# Includes name the library folder (#include "environment/World.h"), but a library sees only
# the folders it may depend on: each target gets a directory of links to those folders
# (auvplan_layout in cmake/AuvplanTooling.cmake), so an include the wrong way fails to build.
# The libraries, in dependency order (each may include only those before it):
#   common       header-only: the planner registry template
#   environment  the world and its collision queries
#   fish         the fish school in the cage (world.fish): an individual-based model
#   coverage     net inspection coverage: patches, camera, sweep (issue 17)
#   dynamics     vehicle models (Fossen 6-DOF), actuators, guidance and control (Eigen only)
#   global       the global planner contract, the registry, OMPL planners, "waypoints"
#   local        the local planner contract, the NMPC of the thesis, its NLP and solvers
#   baselines    baseline local planners (potential field, RRT replanning)
#   planners     the one composition point: every built-in planner registered by name
#   scenario     the scenario model, loader, writer and the built-in mission
#   verify       the independent safety and motion check (needs only the world)
#   sim          the mission sequencer and the simulation
#   report       a run's files and typed failure reasons
#   campaign     the random scenario generator and the campaign engine
set(AUVPLAN_LIBRARY_FOLDERS common environment assets fish coverage dynamics global local baselines planners scenario verify sim report campaign)
# Programs, tests, examples and benchmarks see every library.
add_library(auvplan_everything INTERFACE)
auvplan_layout(auvplan_everything INTERFACE ${AUVPLAN_LIBRARY_FOLDERS} apps bench examples tests)
target_link_libraries(auvplan_everything INTERFACE auvplan_options)

add_subdirectory(environment)
add_subdirectory(assets)
add_subdirectory(fish)
add_subdirectory(coverage)
add_subdirectory(dynamics)
add_subdirectory(global)
add_subdirectory(local)
add_subdirectory(baselines)
add_subdirectory(planners)
add_subdirectory(scenario)
add_subdirectory(verify)
add_subdirectory(sim)
add_subdirectory(report)
add_subdirectory(campaign)
add_subdirectory(bench)   # the benchmark library is part of `auvplan bench`
add_subdirectory(apps)
add_subdirectory(tools)
# The Python module (`import auvplan`, python/): over the libraries like apps/; not under the
# sanitizers (python3 does not load an ASan-instrumented module).
set(AUVPLAN_PYTHON_MODULE OFF)
if(AUVPLAN_BUILD_PYTHON AND NOT AUVPLAN_SANITIZE AND NOT AUVPLAN_FUZZ)
  add_subdirectory(python)
endif()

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
