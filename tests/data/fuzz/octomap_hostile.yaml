# Hand-made for the fuzzer: hostile values in world.octomap (an error, no crash).
format: auvplan-scenario/1
name: octomap_hostile
world:
  bounds: {min: [-10, -10, 0], max: [10, 10, 10]}
  octomap: {file: ../../../scenarios/assets/collar_ring.stl, occupied_threshold: -1e-300}
vehicles:
  - name: auv1
    start: [0, 0, 1]
    goals: [[1, 1, 1]]
