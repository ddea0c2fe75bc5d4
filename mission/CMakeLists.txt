# auvplan::mission: scenarios, the mission sequencer and the simulation.
add_library(auvplan_mission
  ScenarioLoader.cpp)
add_library(auvplan::mission ALIAS auvplan_mission)
target_link_libraries(auvplan_mission
  PUBLIC auvplan_environment
  PRIVATE yaml-cpp fmt::fmt)
