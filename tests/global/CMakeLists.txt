# Tests for auvplan::global (issue 3): one file per unit.
auvplan_add_test_suite(test_global
  SOURCES
    GlobalPlannerTest.cpp
    PathToolsTest.cpp
    PlanningClearanceTest.cpp
    PlannerRegistryTest.cpp
    OmplProblemTest.cpp
    OmplPlannerTest.cpp
    WaypointPlannerTest.cpp
  LIBS auvplan_global auvplan_planners auvplan_scenario)
