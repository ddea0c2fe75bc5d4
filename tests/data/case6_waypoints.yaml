# Case study A.6's static world flown along a given route with two legs, the first with no
# intermediate points (a scenario test with waypoint sequences, `algorithm: waypoints`).
format: auvplan-scenario/1
name: case6_waypoints
vehicle: {radius: 0.5, speed: 1.0}
planner:
  horizon: 10
  step: 1.0
  rate_hz: 5.0
  observation_distance: 2.0
  global: {algorithm: waypoints}
world:
  bounds: {min: [-3, -3, 0], max: [25, 25, 6]}
  obstacles:
    - sphere: {center: [14.0, 18.0, 0.0], radius: 2.0}
    - sphere: {center: [12.0, 18.0, 0.0], radius: 2.0}
    - sphere: {center: [19.0, 10.0, 0.0], radius: 1.5}
  points_of_interest:
    - [22.0, 5.0, 0.0]
    - [17.0, 15.0, 0.5]
vehicles:
  - name: auv1
    start: [0.0, 1.0, 0.0]
    goals: [[20.0, 20.0, 0.3], [0.0, 17.0, 0.5]]
    waypoints:
      - []                                            # leg 1: straight to goal 1
      - [[16.0, 21.5, 0.5], [9.0, 21.5, 0.5]]         # leg 2: around o_0 and o_1 on the +y side
limits: {time_s: 400, goal_tolerance: 0.5}
expect: {success: true}
