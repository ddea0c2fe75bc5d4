# Benchmarks (not tests).

# The benchmarks behind `auvplan bench` (always built: the command line links them).
add_library(auvplan_bench
  CoverageBenchmark.cpp
  GeometryBenchmark.cpp
  NetBenchmark.cpp
  NmpcBenchmark.cpp
  SuiteBenchmarks.cpp)
target_link_libraries(auvplan_bench
  PUBLIC auvplan_options
  PRIVATE auvplan_everything auvplan_assets auvplan_local auvplan_planners auvplan_sim auvplan_report fmt::fmt nlohmann_json::nlohmann_json)

if(NOT AUVPLAN_BUILD_BENCH)
  return()
endif()

# bench_global compares OMPL global planners on the cage scenarios.
#   build/bench/bench_global [--quick] [--seeds N] [--planners A,B] [--log PREFIX]
add_executable(bench_global bench_global.cpp)
target_link_libraries(bench_global PRIVATE auvplan_global auvplan_planners auvplan_scenario auvplan_everything CLI11::CLI11 fmt::fmt)
target_compile_definitions(bench_global PRIVATE AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
