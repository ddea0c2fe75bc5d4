auvplan_add_test_suite(test_scenario
  SOURCES
    AssetKeysTest.cpp
    FuzzRegressionTest.cpp
    ScenarioLoaderTest.cpp
  LIBS auvplan_scenario auvplan_planners auvplan_assets)
