# Case study 2 (thesis Section 10.3, Appendix A.2): two vehicles on a collision course.
# Both run the same planners without talking to each other; each sees the other as a
# moving obstacle whose velocity it estimates from what it observes.
format: auvplan-scenario/1
name: case2_multi_robot
description: >-
  Thesis case study 2: multi-robot coordination. Two vehicles whose straight routes cross,
  three obstacles; starts, goals and obstacles exactly as in Appendix A.2. N = 10 (Figure 15).

# Not given by the thesis: radius 0.5 m and 1 m/s for both vehicles.
vehicle: {radius: 0.5, speed: 1.0}

planner:
  horizon: 10                 # N = 10 (Figure 15)
  step: 1.0                   # |k| = 1 m, as in the other case studies
  rate_hz: 5.0                # not given by the thesis
  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 2}

world:
  # Not given by the thesis: an open box around both routes, 8 m deep.
  bounds: {min: [-2, -10, 0], max: [42, 10, 8]}
  obstacles:                                     # Appendix A.2, o_0 .. o_2
    - sphere: {center: [ 7.5,  0.0, 4.5], radius: 0.5}
    - sphere: {center: [30.0, -3.0, 1.2], radius: 1.5}
    - sphere: {center: [30.0,  3.0, 1.7], radius: 1.5}

vehicles:                                        # Appendix A.2
  - name: auv1
    start: [0.0, 5.0, 1.0]
    goals: [[40.0, -5.0, 1.5]]
  - name: auv2
    start: [0.0, -5.0, 1.5]
    goals: [[40.0, 5.0, 2.0]]

limits: {time_s: 300, goal_tolerance: 0.5}
expect: {success: true}
