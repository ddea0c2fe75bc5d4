auvplan_add_test_suite(test_campaign
  SOURCES
    CampaignEngineTest.cpp
    CampaignTest.cpp
    FastSolverReferenceTest.cpp
    ScenarioGeneratorTest.cpp
  LIBS auvplan_campaign auvplan_planners)
add_dependencies(test_campaign auvplan)
