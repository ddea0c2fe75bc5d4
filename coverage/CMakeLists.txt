# auvplan::coverage: net inspection coverage (issue 17): the net's patches, the camera that
# sees them, the sweep that covers them, and the record of what was seen.
add_library(auvplan_coverage
  Coverage.cpp)
add_library(auvplan::coverage ALIAS auvplan_coverage)
auvplan_layout(auvplan_coverage PRIVATE common environment coverage)
target_link_libraries(auvplan_coverage
  PUBLIC auvplan_environment
  PRIVATE fmt::fmt)
