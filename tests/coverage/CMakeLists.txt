auvplan_add_test_suite(test_coverage
  SOURCES
    CoverageTest.cpp
  LIBS auvplan_coverage)
