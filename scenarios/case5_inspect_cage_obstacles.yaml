# Case study 5 (thesis Section 10.6, Appendix A.5): inspect a fish cage with an obstacle.
# The cage of case study 4 (radius 25 m, depth 25 m) with one large obstacle and three
# points of interest on the net wall.
#
# The appendix start [24, 0, 0.5] is 24 m from the axis, beyond the 23.5 m the vehicle centre
# may reach (radius 0.5 m + net_clearance 1.0 m); it is moved 1 m inwards to [23, 0, 0.5].
# The goal and everything else are as given. The obstacle (radius 4 m at 22.6 m from the axis)
# reaches through the net: a structure such as a feed pipe or a mooring.
format: auvplan-scenario/1
name: case5_inspect_cage_obstacles
description: >-
  Thesis case study 5: inspect a fish cage with an obstacle; three points of interest on the
  net. N = 10 (Figure 22). Start moved 1 m inside the net clearance.

vehicle: {radius: 0.5, speed: 1.0}   # not given by the thesis

planner:
  horizon: 10                 # N (Figure 22)
  step: 1.0                   # |k|, as in the other case studies
  rate_hz: 5.0                # not given by the thesis
  observation_distance: 2.0   # d_obsrv: not given by the thesis
  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 5}

world:
  bounds: {min: [-26, -26, 0], max: [26, 26, 26]}
  cage: {center: [0, 0], radius: 25, depth: 25, net_clearance: 1.0}
  obstacles:
    - sphere: {center: [16.0, -16.0, 4.5], radius: 4.0}    # Appendix A.5, o_0
  points_of_interest:                                      # Appendix A.5, x_0 .. x_2
    - [21.0, -10.0,  8.0]
    - [10.0, -21.0,  5.0]
    - [ 0.0, -24.0, 11.0]

vehicles:
  - name: auv1
    start: [23.0, 0.0, 0.5]       # appendix: [24, 0, 0.5], outside the net clearance; moved inside
    goals: [[10.0, -20.0, 0.5]]   # Appendix A.5

limits: {time_s: 600, goal_tolerance: 0.5}
expect: {success: true}
