format: [auvplan-scenario/1]
name: {a: b}
vehicle: 7
planner: {horizon: 2.5, global: [RRTstar], local: "nmpc"}
world: {bounds: [0, 0, 0], cage: true, obstacles: {sphere: 1}, moving_obstacles: 3, points_of_interest: [[1, 2]]}
vehicles: {name: a}
limits: [600]
expect: {success: maybe}
