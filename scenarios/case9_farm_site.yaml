# Case study 9 (issue 19): real geometry at a farm site. Not in the thesis.
# The site's structures come from files, as a user's would: a feed barge and a neighbouring
# cage's floating collar as triangle meshes (STL, read with assimp), the seabed with its
# mooring blocks and a lost feed pipe as a sonar map (OctoMap .bt, read with liboctomap).
# All three are made by the project (scripts/make-farm-assets.sh; assets/FarmMeshes.cpp) and
# are illustrative, not one farm's (docs/meshes-and-maps.md).
#
# The vehicle starts near the surface west of the barge, visits the barge's side at 1 m depth,
# crosses under the collar pipe into the ring (the pipe floats half out of the water, its
# bottom at 0.25 m), and goes down to inspect a mooring block 2 m above the seabed.
format: auvplan-scenario/1
name: case9_farm_site
description: >-
  A feed barge and a collar ring from STL meshes and the seabed from an OctoMap: the vehicle
  visits the barge, passes under the collar into the ring and inspects a mooring block near
  the seabed. Every planner and the safety check see the meshes and the map.

vehicle: {radius: 0.5, speed: 1.0}

planner:
  horizon: 10
  step: 1.0
  rate_hz: 5.0
  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 9, clearance: 0.2}
  local: {safety_margin: 0.05}

world:
  bounds: {min: [-34, -34, 0], max: [34, 34, 33]}
  meshes:
    - file: assets/feed_barge.stl          # relative to this file
      position: [18, -14, 0]
      rotation_deg: [0, 0, 30]              # roll, pitch, yaw
    - file: assets/collar_ring.stl
      position: [-4, 6, 0]
  octomap: {file: assets/site_map.bt, occupied_threshold: 0.5}

vehicles:
  - name: auv1
    start: [-28, -26, 1.5]
    goals:
      - [22.5, -21.8, 1.0] # 3 m off the barge's side, at 1 m depth
      - [-4, 6, 1.5]       # the centre of the collar ring, under the water
      - [-22, 22, 25.0]    # above the north-west mooring block (its top near 27 m)

limits: {time_s: 600, goal_tolerance: 0.5}
expect: {success: true}
