auvplan_add_test_suite(test_assets
  SOURCES
    MeshShapeTest.cpp
    ImportTest.cpp
  LIBS auvplan_assets auvplan_environment)
