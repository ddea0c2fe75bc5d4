# Hand-made for the fuzzer: a valid world.meshes and world.octomap entry (the shipped assets,
# relative to this file); it loads, writes back and loads again with its geometry.
format: auvplan-scenario/1
name: meshes_valid
world:
  bounds: {min: [-34, -34, 0], max: [34, 34, 33]}
  meshes:
    - {file: ../../../scenarios/assets/feed_barge.stl, position: [18, -14, 0], rotation_deg: [0, 0, 30], scale: 1.0}
  octomap: {file: ../../../scenarios/assets/site_map.bt, occupied_threshold: 0.5}
vehicles:
  - name: auv1
    start: [-28, -26, 1.5]
    goals: [[-4, 6, 1.5]]
