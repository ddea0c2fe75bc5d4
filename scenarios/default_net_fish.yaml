# The built-in default mission in a deforming net with a school of 1,000 fish (issue 16): the
# net of the contract's example (solidity 0.25, 40 kN of sinkers; calibrated to the full-scale
# volume losses, docs/net.md) deforms with the current, and each fish reacts to the vehicle
# (docs/fish.md). Its second goal is [-9, 0, 10] instead of [-15, 0, 10]: the calibrated net at
# 0.2 m/s comes in past that one (the loader refuses a goal inside the deformed net, naming it).
# The bounds are widened to hold the downstream wall, which bulges beyond the rigid cage.
# The built-in mission:
# A net-cage inspection: a 40 m cage, 20 m deep, with a feed pipe, a mooring buoy and a
# ballast weight inside it, a school of fish circling, a second vehicle crossing, and six points
# of interest on the net to look at, between three goals. In the sea (issue 14): a 0.2 m/s
# current that weakens with depth and varies, a BlueROV2 Heavy (von Benzon et al. 2022) flying
# at 0.4 m/s, sensors that see 25 m with 0.1 m of noise, and a navigation 0.05 m off.
format: auvplan-scenario/1
name: default_net_fish
description: >-
  Fish-cage inspection: net of radius 20 m and depth 20 m, three static structures, a
  circling fish school and a crossing vehicle, six points of interest on the net, three goals;
  a 0.2 m/s current, a BlueROV2 Heavy, sensor and navigation noise; a deforming net and a
  school of 1,000 fish.

vehicle: {radius: 0.5, speed: 0.4, model: bluerov2_heavy}
sensors: {range: 25, position_noise: 0.1, rate_hz: 5, navigation_noise: 0.05}

planner:
  horizon: 12
  step: 1.0
  rate_hz: 5.0
  observation_distance: 2.0
  global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 1}

world:
  current:                                                     # sheltered-site figures (Johansson et al. 2014)
    velocity: [0.2, 0.0, 0.0]
    profile: [[0, 1.0], [20, 0.6]]
    gauss_markov: {sigma: 0.02, tau_s: 60}
  bounds: {min: [-29, -29, 0], max: [29, 29, 21]}                 # the deformed wall reaches 27.1 m from the axis
  cage: {center: [0, 0], radius: 20, depth: 20, net_clearance: 1.0, net: {solidity: 0.25, sinker_weight_n: 40000}}
  fish: {count: 1000, body_length: 0.5, speed_bl_s: 0.6, depth: [2, 12], reaction_distance: 3.0}
  obstacles:
    - box: {min: [-0.5, -0.5, 0.0], max: [0.5, 0.5, 9.0]}     # feed pipe down the cage axis
    - sphere: {center: [8.0, 6.0, 1.5], radius: 1.5}           # mooring buoy
    - sphere: {center: [-6.0, -9.0, 14.0], radius: 2.0}        # ballast weight
  moving_obstacles:
    - radius: 1.5                                              # fish school circling the pipe
      motion:
        waypoints: [[0, 10, 0, 6], [15, 0, 10, 6], [30, -10, 0, 6], [45, 0, -10, 6], [60, 10, 0, 6],
                    [75, 0, 10, 6], [90, -10, 0, 6], [105, 0, -10, 6], [120, 10, 0, 6]]
    - radius: 0.6                                              # another vehicle crossing the cage
      motion:
        constant_velocity: {start: [-15, 12, 4], velocity: [0.25, -0.2, 0]}
  points_of_interest:
    - [ 18.0,   4.0,  3.0]
    - [ 12.0,  14.0,  6.0]
    - [-4.0,   18.5,  8.0]
    - [-17.0,   8.0, 10.0]
    - [-15.0, -11.0, 12.0]
    - [  6.0, -18.0,  5.0]

vehicles:
  - name: auv1
    start: [15.0, 0.0, 1.0]
    goals: [[0.0, 15.0, 6.0], [-9.0, 0.0, 10.0], [5.0, -15.0, 4.0]]

limits: {time_s: 600, goal_tolerance: 0.5}
expect: {success: true}
