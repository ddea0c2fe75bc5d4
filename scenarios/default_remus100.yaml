# The built-in default mission flown by a REMUS 100 (Prestero 2001) at 1.2 m/s instead of a
# BlueROV2 Heavy (issue 15): a torpedo that cannot hover or turn on the spot, with a full-rudder
# turning circle of 4.3 m radius. The dynamic NMPC knows its turn, every plan is judged by the
# flight it expects to make of it, and a goal inside its turning circle it reaches by going on
# first and coming back round (docs/vehicle-models.md). Otherwise the same file.
# The built-in default mission of `auvplan run` (compiled into the binary from this file).
# A net-cage inspection: a 40 m cage, 20 m deep, with a feed pipe, a mooring buoy and a
# ballast weight inside it, a school of fish circling, a second vehicle crossing, and six points
# of interest on the net to look at, between three goals. In the sea (issue 14): a 0.2 m/s
# current that weakens with depth and varies, (there) a BlueROV2 Heavy (von Benzon et al. 2022)
# flying at 0.4 m/s, sensors that see 25 m with 0.1 m of noise, and a navigation 0.05 m off.
format: auvplan-scenario/1
name: default_remus100
description: >-
  Fish-cage inspection: net of radius 20 m and depth 20 m, three static structures, a
  circling fish school and a crossing vehicle, six points of interest on the net, three goals;
  a 0.2 m/s current, a REMUS 100 at 1.2 m/s, sensor and navigation noise.

vehicle: {radius: 0.5, speed: 1.2, model: remus100}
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
  bounds: {min: [-21, -21, 0], max: [21, 21, 21]}
  cage: {center: [0, 0], radius: 20, depth: 20, net_clearance: 1.0}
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
    goals: [[0.0, 15.0, 6.0], [-15.0, 0.0, 10.0], [5.0, -15.0, 4.0]]

limits: {time_s: 600, goal_tolerance: 0.5}
expect: {success: true}
