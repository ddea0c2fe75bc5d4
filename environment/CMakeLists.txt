# auvplan::environment: the world model and its collision queries (FCL broad phase).
add_library(auvplan_environment
  Geometry.cpp
  MeshShape.cpp
  Current.cpp
  MotionModel.cpp
  Net.cpp
  World.cpp)
add_library(auvplan::environment ALIAS auvplan_environment)
auvplan_layout(auvplan_environment PRIVATE common environment)
target_link_libraries(auvplan_environment
  PUBLIC auvplan_options auvplan_eigen
  PRIVATE auvplan_fcl)
