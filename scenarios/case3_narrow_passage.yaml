# Case study 3 (thesis Section 10.4, Appendix A.3): a 10 x 1.4 x 1.4 m narrow passage.
# The thesis gives only the start, the goal and the passage size. Here the passage runs
# along x from x = 0 to x = 10, centred on y = 0 and z = 0.83 (the depth of start and goal),
# so its cross-section is y in [-0.7, 0.7], z in [0.13, 1.53]. Four boxes form the walls and
# fill the whole cross-section of the workspace, so the passage is the only way through.
# The floor box is only 0.13 m thick: a motion check that samples could cut through it.
format: auvplan-scenario/1
name: case3_narrow_passage
description: >-
  Thesis case study 3: narrow passage. A 10 x 1.4 x 1.4 m tunnel through a wall that fills
  the workspace; start and goal exactly as in Appendix A.3. N = 10, |k| = 1.0 m (Section 10.4).

# Not given by the thesis: a 0.8 m vehicle (radius 0.4 m) leaves 0.3 m to each wall of the
# 1.4 m passage. 1 m/s cruise speed.
vehicle: {radius: 0.4, speed: 1.0}

planner:
  horizon: 10                 # N (Section 10.4)
  step: 1.0                   # |k| (Section 10.4)
  rate_hz: 5.0                # not given by the thesis
  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 3, clearance: 0.1}
  local: {safety_margin: 0.03}

world:
  # Not given by the thesis: 21 x 8 x 4 m around the wall.
  bounds: {min: [-7, -4, 0], max: [14, 4, 4]}
  obstacles:
    - box: {min: [0, -4.0, 0.0],  max: [10, -0.7, 4.0]}   # wall on the -y side
    - box: {min: [0,  0.7, 0.0],  max: [10,  4.0, 4.0]}   # wall on the +y side
    - box: {min: [0, -0.7, 0.0],  max: [10,  0.7, 0.13]}  # floor of the passage (0.13 m thick)
    - box: {min: [0, -0.7, 1.53], max: [10,  0.7, 4.0]}   # ceiling of the passage

vehicles:
  - name: auv1
    start: [-5.0, -0.85, 0.83]  # Appendix A.3
    goals: [[12.0, 0.0, 0.83]]  # Appendix A.3

limits: {time_s: 300, goal_tolerance: 0.5}
expect: {success: true}
