auvplan_add_test_suite(test_mission
  SOURCES
    ScenarioLoaderTest.cpp
  LIBS auvplan_mission)
