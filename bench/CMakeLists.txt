# Benchmarks (not tests): bench_global compares OMPL global planners on the cage scenarios.
#   build-global/bench/bench_global [--quick] [--seeds N] [--planners A,B] [--log PREFIX]
add_executable(bench_global bench_global.cpp)
target_link_libraries(bench_global PRIVATE auvplan_global auvplan_mission auvplan_options CLI11::CLI11 fmt::fmt)
target_compile_definitions(bench_global PRIVATE AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
