# Case study 1 (thesis Section 10.2, Appendix A.1): a cluttered box.
# A 31 x 16 x 8 m box (thesis Figure 7: L = 31 m, W = 16 m, H = 8 m) with nine spherical
# obstacles; the vehicle crosses it from one end to the other.
format: auvplan-scenario/1
name: case1_cluttered
description: >-
  Thesis case study 1: cluttered environment. Nine spheres in a 31 x 16 x 8 m box;
  start and goal exactly as in Appendix A.1. N = 10, |k| = 1.0 m (Section 10.2).

# Not given by the thesis: a 1 m bounding sphere (radius 0.5 m) and 1 m/s cruise speed,
# typical of a small inspection AUV.
vehicle: {radius: 0.5, speed: 1.0}

planner:
  horizon: 10                 # N (Section 10.2)
  step: 1.0                   # |k| (Section 10.2)
  rate_hz: 5.0                # not given by the thesis; 5 Hz replanning
  observation_distance: 2.0   # unused here (no points of interest)
  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 1}

world:
  # The box of Figure 7: x in [-1, 30] (31 m), y in [-8, 8] (16 m), z in [0, 8] (8 m).
  bounds: {min: [-1, -8, 0], max: [30, 8, 8]}
  obstacles:                                     # Appendix A.1, o_0 .. o_8
    - sphere: {center: [18.0, -1.0, 4.5], radius: 2.0}
    - sphere: {center: [10.0,  0.0, 1.8], radius: 1.5}
    - sphere: {center: [ 6.0,  1.0, 3.0], radius: 1.0}
    - sphere: {center: [ 5.0,  4.0, 4.0], radius: 2.0}
    - sphere: {center: [ 5.0, -4.0, 4.0], radius: 2.0}
    - sphere: {center: [25.0,  4.0, 4.0], radius: 2.0}
    - sphere: {center: [25.0, -4.0, 4.0], radius: 2.0}
    - sphere: {center: [15.0,  4.0, 2.0], radius: 1.0}
    - sphere: {center: [15.0, -4.0, 2.0], radius: 1.0}

vehicles:
  - name: auv1
    start: [0.0, 0.0, 1.0]     # Appendix A.1
    goals: [[29.0, 0.0, 6.0]]  # Appendix A.1

limits: {time_s: 300, goal_tolerance: 0.5}
expect: {success: true}
