# auvplan::mission: scenarios, the mission sequencer, the simulation and the run's files.

# The default mission is compiled in from its scenario file.
set(_default_scenario ${PROJECT_SOURCE_DIR}/scenarios/default_inspection.yaml)
file(READ ${_default_scenario} AUVPLAN_DEFAULT_SCENARIO)
configure_file(DefaultScenario.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/DefaultScenario.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_default_scenario})

add_library(auvplan_mission
  ${CMAKE_CURRENT_BINARY_DIR}/DefaultScenario.cpp
  FailureReason.cpp
  Inspection.cpp
  Mission.cpp
  RrtReplanPlanner.cpp
  RunOutput.cpp
  SafetyCheck.cpp
  ScenarioGenerator.cpp
  ScenarioWriter.cpp
  ScenarioLoader.cpp)
add_library(auvplan::mission ALIAS auvplan_mission)
target_link_libraries(auvplan_mission
  PUBLIC auvplan_environment auvplan_global auvplan_local nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp fmt::fmt)
