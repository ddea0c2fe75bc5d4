auvplan_add_test_suite(test_apps
  SOURCES
    CommandLineTest.cpp
  LIBS)
add_dependencies(test_apps auvplan)

# The C++ API example flies its mission to success (exit status 0).
if(TARGET mission_from_code)
  add_test(NAME Examples.MissionFromCode
           COMMAND mission_from_code ${PROJECT_BINARY_DIR}/examples-out/mission_from_code)
endif()
