# Tests for auvplan::baselines (issue 13): the baseline local planners, one file per planner.
auvplan_add_test_suite(test_baselines
  SOURCES
    ApfPlannerTest.cpp
    RrtReplanPlannerTest.cpp
  LIBS auvplan_baselines auvplan_planners auvplan_scenario)
