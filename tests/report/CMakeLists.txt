auvplan_add_test_suite(test_report
  SOURCES
    RunOutputTest.cpp
  LIBS auvplan_report)
