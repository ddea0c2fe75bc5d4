auvplan_add_test_suite(test_mission
  SOURCES
    CampaignTest.cpp
    DeterminismTest.cpp
    FaultInjectionTest.cpp
    FuzzRegressionTest.cpp
    InspectionTest.cpp
    MissionTest.cpp
    RunOutputTest.cpp
    SafetyCheckTest.cpp
    ScenarioGeneratorTest.cpp
    ScenarioLoaderTest.cpp
  LIBS auvplan_mission)
# CampaignTest and DeterminismTest run the auvplan binary.
add_dependencies(test_mission auvplan)
