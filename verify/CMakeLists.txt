# auvplan::verify: the independent check of a run: every executed trajectory against the true
# world (collisions, clearance) and the vehicle's limits (jumps, turns, climbs).
add_library(auvplan_verify
  SafetyCheck.cpp)
add_library(auvplan::verify ALIAS auvplan_verify)
auvplan_layout(auvplan_verify PRIVATE common environment dynamics local verify)
target_link_libraries(auvplan_verify
  PUBLIC auvplan_environment
  PRIVATE auvplan_local fmt::fmt)
