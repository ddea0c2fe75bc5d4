auvplan_add_test_suite(test_apps
  SOURCES
    CommandLineTest.cpp
  LIBS)
add_dependencies(test_apps auvplan)
