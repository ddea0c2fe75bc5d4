# auvplan::planners: the one composition point, the process-wide planner registries with
# every built-in global and local planner.
add_library(auvplan_planners
  Planners.cpp)
add_library(auvplan::planners ALIAS auvplan_planners)
auvplan_layout(auvplan_planners PRIVATE common environment dynamics global local baselines planners)
target_link_libraries(auvplan_planners
  PUBLIC auvplan_global auvplan_local
  PRIVATE auvplan_baselines)
