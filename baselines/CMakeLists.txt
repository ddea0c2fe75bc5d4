# auvplan::baselines: baseline local planners the NMPC is compared with: an artificial
# potential field ("apf") and RRT replanning ("rrt_replan", which uses the global planners).
add_library(auvplan_baselines
  ApfPlanner.cpp
  RrtReplanPlanner.cpp)
add_library(auvplan::baselines ALIAS auvplan_baselines)
auvplan_layout(auvplan_baselines PRIVATE common environment dynamics global local baselines)
target_link_libraries(auvplan_baselines
  PUBLIC auvplan_environment auvplan_global auvplan_local)
