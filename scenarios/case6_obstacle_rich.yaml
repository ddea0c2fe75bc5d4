# Case study 6 (thesis Section 10.7, Appendix A.6): obstacle-rich environment with points of
# interest. Three legs; two fast moving obstacles sweep across the first and last legs,
# three static obstacles, two points of interest on the second leg.
#
# Moving obstacles of Appendix A.6:
#   o_3 = [8, 40 sin(0.2 t) + 40, 1],  radius 1.0
#   o_4 = [12, 60 sin(0.2 t) + 40, 1], radius 1.2
format: auvplan-scenario/1
name: case6_obstacle_rich
description: >-
  Thesis case study 6: obstacle-rich environment with points of interest. Three goals, three
  static spheres, two moving spheres on sinusoids, two points of interest; all as in
  Appendix A.6. N = 10, |k| = 1.0 m (Section 10.7).

vehicle: {radius: 0.5, speed: 1.0}   # not given by the thesis

planner:
  horizon: 10                 # N (Section 10.7)
  step: 1.0                   # |k| (Section 10.7)
  rate_hz: 5.0                # not given by the thesis
  observation_distance: 2.0   # d_obsrv: not given by the thesis
  prediction: constant_velocity
  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 6}

world:
  # Not given by the thesis: 28 x 28 m around the three legs, 6 m deep. The moving
  # obstacles travel beyond these bounds; only the vehicle has to stay inside.
  bounds: {min: [-3, -3, 0], max: [25, 25, 6]}
  obstacles:                                              # Appendix A.6, o_0 .. o_2
    - sphere: {center: [14.0, 18.0, 0.0], radius: 2.0}
    - sphere: {center: [12.0, 18.0, 0.0], radius: 2.0}
    - sphere: {center: [19.0, 10.0, 0.0], radius: 1.5}
  moving_obstacles:                                       # Appendix A.6, o_3 and o_4
    - radius: 1.0
      motion:
        sinusoid: {center: [8, 40, 1], amplitude: [0, 40, 0], omega: 0.2, phase: 0}
    - radius: 1.2
      motion:
        sinusoid: {center: [12, 40, 1], amplitude: [0, 60, 0], omega: 0.2, phase: 0}
  points_of_interest:                                     # Appendix A.6, x_0 and x_1
    - [22.0, 5.0, 0.0]
    - [17.0, 15.0, 0.5]

vehicles:
  - name: auv1
    start: [0.0, 1.0, 0.0]                                # Appendix A.6
    goals: [[19.0, 2.0, 0.5], [20.0, 20.0, 0.3], [0.0, 17.0, 0.5]]

limits: {time_s: 600, goal_tolerance: 0.5}
expect: {success: true}
