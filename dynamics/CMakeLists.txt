# auvplan::dynamics: vehicle models in Fossen's 6-DOF form (BlueROV2 Heavy, REMUS 100, one's
# own), RK4, actuators with their limits and power, LOS guidance and the tracking controller.
# Needs only Eigen: a vehicle model knows nothing of worlds or planners.
add_library(auvplan_dynamics
  Actuators.cpp
  RigidBodyDynamics.cpp
  TrackingController.cpp
  TranslationalModel.cpp
  VehicleParameters.cpp)
add_library(auvplan::dynamics ALIAS auvplan_dynamics)
auvplan_layout(auvplan_dynamics PRIVATE dynamics)
target_link_libraries(auvplan_dynamics PUBLIC auvplan_options auvplan_eigen)
