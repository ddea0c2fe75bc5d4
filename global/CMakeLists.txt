# auvplan::global: the global planner interface, the planner registry, the OMPL-backed
# planners and the "waypoints" planner (issue 3).

# OMPL without the extra libraries of its CMake config: omplConfig.cmake appends
# /usr/lib/x86_64-linux-gnu/libboost_{serialization,filesystem,system}.so to OMPL_LIBRARIES,
# development symlinks that Debian 12's libompl-dev does not pull in, so anything linking
# a target built from OMPL_LIBRARIES fails to link on a machine set up by
# scripts/install-deps.sh. libompl.so records its own dependencies; link it alone.
list(GET OMPL_LIBRARIES 0 AUVPLAN_OMPL_LIBRARY)
add_library(auvplan_global_ompl INTERFACE)
target_include_directories(auvplan_global_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(auvplan_global_ompl INTERFACE ${AUVPLAN_OMPL_LIBRARY} Boost::boost)

add_library(auvplan_global
  GlobalPlanner.cpp
  PathTools.cpp
  PlanningClearance.cpp
  PlannerRegistry.cpp
  WaypointPlanner.cpp
  OmplRandomSession.cpp
  OmplProblem.cpp
  OmplPlanner.cpp
  OmplPlanners.cpp
  OmplPlannerRegistry.cpp)
add_library(auvplan::global ALIAS auvplan_global)
auvplan_layout(auvplan_global PRIVATE common environment global)
# OMPL is PUBLIC only because the opt-in headers OmplProblem.h and OmplPlannerRegistry.h
# include it; GlobalPlanner.h, PlannerRegistry.h, OmplPlanner.h and WaypointPlanner.h do not.
target_link_libraries(auvplan_global
  PUBLIC auvplan_environment auvplan_global_ompl)
