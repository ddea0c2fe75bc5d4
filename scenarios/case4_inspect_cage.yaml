# Case study 4 (thesis Section 10.5, Appendix A.4): inspect a fish cage.
# A cage net of radius 25 m and depth 25 m (Section 10.5); five points of interest near the
# net wall, to be observed on the way from one side of the cage to the other.
#
# The appendix puts the start [25, 0, 0] and the goal [-25, 0, 15] on the net itself (radius
# 25 m). The vehicle must keep net_clearance from the net, so with radius 0.5 m and
# net_clearance 1.0 m its centre stays within 23.5 m of the axis. Start and goal are moved
# 2 m inwards along the x axis, to [23, 0, 0] and [-23, 0, 15]; everything else is as given.
# (tests/mission/ScenarioLoaderTest.cpp shows the original positions being refused.)
format: auvplan-scenario/1
name: case4_inspect_cage
description: >-
  Thesis case study 4: inspect a fish cage (radius 25 m, depth 25 m) with five points of
  interest near the net. N = 20, |k| = 1.0 m (Section 10.5). Start and goal moved 2 m inside
  the net (the appendix places them on it).

# Not given by the thesis: radius 0.5 m, 1 m/s.
vehicle: {radius: 0.5, speed: 1.0}

planner:
  horizon: 20                 # N (Section 10.5)
  step: 1.0                   # |k| (Section 10.5)
  rate_hz: 5.0                # not given by the thesis
  observation_distance: 2.0   # d_obsrv: not given by the thesis; a camera range of 2 m
  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 4}

world:
  bounds: {min: [-26, -26, 0], max: [26, 26, 26]}   # not given: just around the cage
  cage: {center: [0, 0], radius: 25, depth: 25, net_clearance: 1.0}   # Section 10.5; clearance chosen
  points_of_interest:                               # Appendix A.4, x_0 .. x_4
    - [ 20.0, -10.0,  2.0]
    - [ 10.0, -20.0,  4.0]
    - [  0.0, -22.0,  6.0]
    - [-10.0, -20.0,  8.0]
    - [-20.0, -10.0, 10.0]

vehicles:
  - name: auv1
    start: [23.0, 0.0, 0.0]       # appendix: [25, 0, 0], on the net; moved inside
    goals: [[-23.0, 0.0, 15.0]]   # appendix: [-25, 0, 15], on the net; moved inside

limits: {time_s: 600, goal_tolerance: 0.5}
expect: {success: true}
