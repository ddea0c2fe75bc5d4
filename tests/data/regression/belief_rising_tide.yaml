# A rising tide (0.1 to 0.35 m/s over 300 s) moves the net a vehicle believes in onto it: its
# belief (its current estimate, 120 s of forecast ahead) is rebuilt as the tide rises, and the
# upstream wall it passes comes within half the safety margin. Until d6f71c4 every plan away
# from the net was refused there by the net's 1 mm sphere-tracing tolerance; the vehicle stayed,
# and its global planner refused the start ("invalid start") 11 s in. Its net is the mechanical
# model it was found with (`calibration: mechanical`; not the default full_scale,
# docs/net.md).
format: auvplan-scenario/1
name: belief_rising_tide
vehicle: {radius: 0.5, speed: 0.12, model: bluerov2_heavy}
planner:
  horizon: 12
  step: 1.0
  rate_hz: 5.0
  global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 7}
world:
  current:
    velocity: [0.1, 0.0, 0.0]
    tidal: {amplitude: 0.25, period_s: 1200, phase: 0.0}
  bounds: {min: [-21, -21, 0], max: [24, 21, 21]}
  cage:
    center: [0, 0]
    radius: 20
    depth: 20
    net_clearance: 1.0
    net: {solidity: 0.25, sinker_weight_n: 40000, calibration: mechanical}
vehicles:
  - name: auv1
    start: [-11.0, -6.0, 10.0]
    goals: [[-7.0, 6.0, 10.0]]
limits: {time_s: 600, goal_tolerance: 0.5}
