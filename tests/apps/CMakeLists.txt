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
