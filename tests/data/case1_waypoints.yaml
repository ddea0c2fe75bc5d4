# Case study A.1 flown along a hand-made route (global planner "waypoints"): a scenario
# test with a waypoint sequence. The route passes above o_1 and between o_0 and o_7.
format: auvplan-scenario/1
name: case1_waypoints
vehicle: {radius: 0.5, speed: 1.0}
planner:
  horizon: 10
  step: 1.0
  rate_hz: 5.0
  global: {algorithm: waypoints}
world:
  bounds: {min: [-1, -8, 0], max: [30, 8, 8]}
  obstacles:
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
    start: [0.0, 0.0, 1.0]
    goals: [[29.0, 0.0, 6.0]]
    waypoints:
      - [[6.0, -1.5, 1.0], [10.0, -2.5, 4.0], [18.0, 2.5, 3.0], [24.0, 0.0, 5.5]]
limits: {time_s: 300, goal_tolerance: 0.5}
expect: {success: true}
