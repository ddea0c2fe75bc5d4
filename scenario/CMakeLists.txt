# auvplan::scenario: the scenario model, its loader (auvplan-scenario/1, file:line: key
# errors) and writer, and the built-in mission.

# The default mission is compiled in from its scenario file.
set(_default_scenario ${PROJECT_SOURCE_DIR}/scenarios/default_inspection.yaml)
file(READ ${_default_scenario} AUVPLAN_DEFAULT_SCENARIO)
configure_file(DefaultScenario.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/DefaultScenario.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_default_scenario})

add_library(auvplan_scenario
  ${CMAKE_CURRENT_BINARY_DIR}/DefaultScenario.cpp
  Scenario.cpp
  ScenarioLoader.cpp
  ScenarioWriter.cpp)
add_library(auvplan::scenario ALIAS auvplan_scenario)
auvplan_layout(auvplan_scenario PRIVATE common environment assets fish coverage dynamics global local planners scenario)
target_link_libraries(auvplan_scenario
  PUBLIC auvplan_environment auvplan_fish auvplan_coverage auvplan_dynamics auvplan_local
  PRIVATE auvplan_assets auvplan_planners yaml-cpp fmt::fmt)
