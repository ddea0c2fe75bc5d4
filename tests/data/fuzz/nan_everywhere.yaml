format: auvplan-scenario/1
name: nan
planner: {horizon: .nan, step: .NaN, rate_hz: -.inf}
world:
  bounds: {min: [0, 0, 0], max: [10, 10, 10]}
  moving_obstacles:
    - {radius: 1, motion: {waypoints: [[0, 1, 1, 1], [.nan, 2, 2, 2]]}}
    - {radius: 1, motion: {sinusoid: {center: [5, 5, 5], amplitude: [1, 1, 1], omega: .inf}}}
vehicles:
  - {name: a, start: [1, 5, 5], goals: [[9, 5, 5]]}
