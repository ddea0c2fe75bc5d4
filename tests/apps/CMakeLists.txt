auvplan_add_test_suite(test_apps
  SOURCES
    CommandLineTest.cpp
  LIBS)
add_dependencies(test_apps auvplan)

# `auvplan plot` and `run --plot` (figures and replay page).
auvplan_add_test_suite(test_plot
  SOURCES
    PlotCommandTest.cpp
  LIBS)
add_dependencies(test_plot auvplan)
if(TARGET auvplan_replay_bundle)
  add_dependencies(test_plot auvplan_replay_bundle)
endif()

# The C++ API example flies its mission to success (exit status 0).
if(TARGET mission_from_code)
  add_test(NAME Examples.MissionFromCode
           COMMAND mission_from_code ${PROJECT_BINARY_DIR}/examples-out/mission_from_code)
endif()

# Smoke runs of the benchmarks: small runs whose output is checked (the figures come from
# scripts/benchmarks.sh, never from a timed test).
auvplan_add_test_suite(test_bench_smoke
  SOURCES
    BenchSmokeTest.cpp
  LIBS)
add_dependencies(test_bench_smoke auvplan)
if(TARGET bench_global)
  # It passes only when RRT* solved the leg of case 1 (1/1) and reported a first-solution time.
  add_test(NAME Bench.global.Smoke COMMAND bench_global --quick --planners RRTstar --scenarios case1_cluttered)
  set_tests_properties(Bench.global.Smoke PROPERTIES PASS_REGULAR_EXPRESSION "RRTstar +1/1 +[0-9.]+ \\([0-9.]+\\) +[0-9.]+")
endif()
