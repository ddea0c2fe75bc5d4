auvplan_add_test_suite(test_verify
  SOURCES
    SafetyCheckTest.cpp
  LIBS auvplan_verify auvplan_sim)
