# A 6 m cage, 5 m deep, its wall covered from 1 to 4 m by one kinematic vehicle (bench coverage smoke test).
format: auvplan-scenario/1
name: coverage_small
vehicle: {radius: 0.3, speed: 0.5}
planner:
  horizon: 10
  step: 0.5
  inspection: coverage
  coverage: {standoff: 1.5, speed: 0.25, camera_fov_deg: [60, 45], max_incidence_deg: 30, depth: [1, 4]}
world:
  bounds: {min: [-8, -8, 0], max: [8, 8, 6]}
  cage: {center: [0, 0], radius: 6, depth: 5, net_clearance: 0.3}
vehicles:
  - name: auv1
    start: [0, 0, 2]
    goals: [[0, 0, 1]]
limits: {time_s: 2000, goal_tolerance: 0.5}
