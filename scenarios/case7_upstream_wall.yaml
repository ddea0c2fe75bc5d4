# Case study 7 (issue 16): descend along the upstream wall of a net the current deforms.
# A 0.35 m/s current (the strongest Lader et al. 2008 measured at a full-scale cage) pushes the
# upstream wall of a 40 m cage, 20 m deep, in by up to 10 m and lifts the ring (world.cage.net,
# the default full-scale calibration, held at its half-radius limit: 12 % of the volume lost;
# docs/net.md). A BlueROV2 Heavy (von Benzon et al. 2022) descends along that wall from 2 m to
# 10 m depth, stopping at four depths 2.5 m off the deformed wall, which there is 3.5-8.5 m
# inside where the rigid cylinder would be. The vehicle plans on its own belief
# of the net, from its current estimate (world.cage.net.belief: current_estimate, the default;
# `belief: envelope` plans on the envelope over the gusts' 3 sigma around 0.35 m/s instead);
# the safety check measures against the true net at every step.
format: auvplan-scenario/1
name: case7_upstream_wall
description: >-
  Issue 16 case study: a BlueROV2 Heavy descends along the upstream wall of a 40 m cage whose
  net a 0.35 m/s current pushes in by up to 10 m, to four stops 2.5 m off the deformed wall
  between 3 and 10 m depth.

vehicle: {radius: 0.5, speed: 0.3, model: bluerov2_heavy}
sensors: {range: 25, position_noise: 0.1, rate_hz: 5, navigation_noise: 0.05}

planner:
  horizon: 12
  step: 1.0
  rate_hz: 5.0
  global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 7}

world:
  current:
    velocity: [0.35, 0.0, 0.0]                # north: the upstream wall is the south side (x < 0)
    gauss_markov: {sigma: 0.01, tau_s: 60}
  bounds: {min: [-21, -21, 0], max: [24, 21, 21]}
  cage:
    center: [0, 0]
    radius: 20
    depth: 20
    net_clearance: 1.0
    net: {solidity: 0.25, sinker_weight_n: 40000}
  obstacles:
    - box: {min: [-0.5, -0.5, 0.0], max: [0.5, 0.5, 9.0]}   # feed pipe down the cage axis

vehicles:
  - name: auv1
    start: [-14.0, 1.5, 2.0]
    goals: [[-13.1, 0.0, 3.0], [-11.5, 0.0, 5.0], [-10.3, 0.0, 7.0], [-8.9, 0.0, 10.0]]

limits: {time_s: 400, goal_tolerance: 0.5}
expect: {success: true}
