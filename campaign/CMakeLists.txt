# auvplan::campaign: the seeded random scenario generator and the campaign engine.
add_library(auvplan_campaign
  ScenarioGenerator.cpp)
add_library(auvplan::campaign ALIAS auvplan_campaign)
auvplan_layout(auvplan_campaign PRIVATE common environment global local planners scenario verify sim report campaign)
target_link_libraries(auvplan_campaign
  PUBLIC auvplan_scenario auvplan_report
  PRIVATE auvplan_planners yaml-cpp fmt::fmt)
