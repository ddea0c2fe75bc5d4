# Hand-made for the fuzzer: a device as a map file, then a list as the map (errors, no crash).
format: auvplan-scenario/1
name: octomap_hostile2
world:
  bounds: {min: [-10, -10, 0], max: [10, 10, 10]}
  octomap: {file: /dev/zero}
vehicles:
  - name: auv1
    start: [0, 0, 1]
    goals: [[1, 1, 1]]
