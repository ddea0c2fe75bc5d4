format: auvplan-scenario/1
name: huge
world:
  bounds: {min: [-1e999, -1e308, 0], max: [1e308, 1e308, 1e-400]}
  obstacles: [{sphere: {center: [0x10, 0o7, .5e1], radius: 1e308}}]
vehicles:
  - {name: a, start: [0, 0, 1], goals: [[1, 1, 1]], radius: 1e-320}
