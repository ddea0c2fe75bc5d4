# auvplan::fish: a school of individual fish in the cage (world.fish): zones of repulsion,
# orientation and attraction, the net's wall force, circling, holding station, fleeing vehicles.
add_library(auvplan_fish
  Ring.cpp
  School.cpp)
add_library(auvplan::fish ALIAS auvplan_fish)
auvplan_layout(auvplan_fish PRIVATE common environment fish)
target_link_libraries(auvplan_fish
  PUBLIC auvplan_environment
  PRIVATE fmt::fmt)
