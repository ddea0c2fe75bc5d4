# Hand-made for the fuzzer: hostile values in world.meshes (each must be an error, no crash).
format: auvplan-scenario/1
name: meshes_hostile
world:
  bounds: {min: [-10, -10, 0], max: [10, 10, 10]}
  meshes:
    - {file: [1, 2]}
    - {file: ../../../scenarios/assets/feed_barge.stl, scale: .nan}
    - {file: ../../../scenarios/assets/feed_barge.stl, rotation_deg: {a: 1}}
    - {file: /dev/zero}
    - {file: ""}
    - {file: ../../../scenarios, position: [1e308, 1e308, 1e308]}
    - {file: ../../../scenarios/assets/site_map.bt}
    - {file: ../../../scenarios/assets/feed_barge.stl, scale: 1e300}
    - 17
vehicles:
  - name: auv1
    start: [0, 0, 1]
    goals: [[1, 1, 1]]
