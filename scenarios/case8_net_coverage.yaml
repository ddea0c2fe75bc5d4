# Case study 8 (issue 17): inspect the whole net, not only chosen points.
# A 50 m cage (157 m circumference, the SINTEF SOLAQUA cage's size), its net deforming in a
# 0.2 m/s current (world.cage.net, docs/net.md). A BlueROV2 Heavy (von Benzon et al. 2022)
# sweeps the wall from 1 to 15 m depth: vertical passes 1.5 m off the net as it believes it
# (the planners' envelope), at 0.25 m/s along the net (SOLAQUA inspections: 0.1-0.3 m/s,
# standoff 0.5-2.0 m), its camera counting a patch within 1.5 +- 0.5 m at an incidence of 30
# degrees or less (docs/coverage.md). Then it returns to where it started.
# The net is the mechanical model (Loland's loads as they are: 3.8 % of the volume lost), not the
# default full-scale calibration: calibrated, a 0.2 m/s current lifts this net's upstream wall to
# within 0.8 m of the surface over its top 3 m and folds its lower edge, which no camera inside the
# cage sees 1.5 +- 0.5 m off at 30 degrees (80 % coverage with the bounds widened; docs/net.md).
format: auvplan-scenario/1
name: case8_net_coverage
description: >-
  Issue 17 case study: a BlueROV2 Heavy covers the whole wall of a 50 m cage, 1-15 m deep,
  whose net a 0.2 m/s current deforms, following the net 1.5 m off at 0.25 m/s.

vehicle: {radius: 0.4, speed: 0.3, model: bluerov2_heavy}   # 0.39 m: the half-diagonal of its 457 x 575 x 254 mm frame
sensors: {range: 25, position_noise: 0.1, rate_hz: 5, navigation_noise: 0.05}

planner:
  horizon: 10
  step: 0.5
  rate_hz: 5.0
  global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 8}
  inspection: coverage
  coverage:
    standoff: 1.5
    speed: 0.25
    camera_fov_deg: [60, 45]
    max_incidence_deg: 30
    depth: [1, 15]

world:
  current:
    velocity: [0.2, 0.0, 0.0]
  bounds: {min: [-27, -27, 0], max: [27, 27, 16]}
  cage:
    center: [0, 0]
    radius: 25
    depth: 15
    net_clearance: 0.3
    net: {solidity: 0.25, sinker_weight_n: 40000, calibration: mechanical}

vehicles:
  - name: auv1
    start: [22.0, 0.5, 1.0]
    goals: [[22.0, 0.5, 1.0]]

limits: {time_s: 9000, goal_tolerance: 0.5}
expect: {success: true}
