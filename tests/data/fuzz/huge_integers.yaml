format: auvplan-scenario/1
name: ints
planner: {horizon: 99999999999999999999999, global: {seed: -1}}
world: {bounds: {min: [0, 0, 0], max: [10, 10, 10]}}
vehicles: [{name: a, start: [1, 1, 1], goals: [[2, 2, 2]]}]
