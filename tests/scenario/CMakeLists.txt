auvplan_add_test_suite(test_scenario
  SOURCES
    FuzzRegressionTest.cpp
    ScenarioLoaderTest.cpp
  LIBS auvplan_scenario auvplan_planners)
