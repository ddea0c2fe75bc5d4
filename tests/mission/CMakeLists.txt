auvplan_add_test_suite(test_mission
  SOURCES
    MissionTest.cpp
    RunOutputTest.cpp
    SafetyCheckTest.cpp
    ScenarioGeneratorTest.cpp
    ScenarioLoaderTest.cpp
  LIBS auvplan_mission)
