#!/usr/bin/env python3
"""Flying a mission from Python (README, "Python"): a scenario as a dict, a global planner
written in Python registered by name, the world's clearance query, and the run's results as
numpy arrays.

    PYTHONPATH=build/python python3 examples/python_mission.py [OUT_DIR]

Without OUT_DIR the run's files go to a temporary directory that is deleted afterwards (their
contents are in the result all the same).
"""
import heapq
import sys

import numpy as np

import auvplan

scenario = {
    "format": "auvplan-scenario/1",
    "name": "python_mission",
    "vehicle": {"radius": 0.5, "speed": 1.0},
    "planner": {"horizon": 10, "step": 1.0, "rate_hz": 5.0, "global": {"algorithm": "RRTstar", "time_limit_s": 0.5}},
    "world": {
        "bounds": {"min": [-1, -6, 0], "max": [22, 6, 8]},
        "obstacles": [
            {"sphere": {"center": [6.0, 0.0, 4.0], "radius": 1.5}},
            {"box": {"min": [13.0, -1.0, 0.0], "max": [15.0, 2.0, 8.0]}},
        ],
    },
    "vehicles": [{"name": "auv1", "start": [0.0, 0.0, 4.0], "goals": [[20.0, 0.0, 4.0]]}],
    "limits": {"time_s": 120, "goal_tolerance": 0.5},
}

# check() validates like `auvplan check` (it raises auvplan.ScenarioError naming the key).
print("scenario:", auvplan.check(scenario))


def grid_planner(start, goal, request):
    """A global planner in Python: Dijkstra on a 1 m grid in the horizontal plane of the
    start (8 neighbours), an edge wherever the world says the segment is free with the
    requested clearance, then the path pulled tight. auvplan checks the path it returns
    like any planner's (and refuses it if a segment is not free)."""
    world = request.world
    r, margin = request.vehicle_radius, request.clearance

    def free(a, b):
        return world.segment_is_free(a, b, radius=r, margin=margin)

    lo, hi = world.bounds
    h = 1.0
    nodes = {}  # (i, j) -> point
    for i in range(int((lo[0] - start[0]) // h), int((hi[0] - start[0]) // h) + 1):
        for j in range(int((lo[1] - start[1]) // h), int((hi[1] - start[1]) // h) + 1):
            p = start + np.array([i * h, j * h, 0.0])
            if np.all(p >= lo) and np.all(p <= hi) and free(p, p):
                nodes[(i, j)] = p
    best = {(0, 0): 0.0}
    previous = {}
    queue = [(0.0, (0, 0))]
    reached = None
    while queue:
        d, k = heapq.heappop(queue)
        if d > best[k]:
            continue
        if free(nodes[k], goal):  # the goal in sight: done
            reached = k
            break
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                n = (k[0] + di, k[1] + dj)
                if n == k or n not in nodes or not free(nodes[k], nodes[n]):
                    continue
                nd = d + h * float(np.hypot(di, dj))
                if nd < best.get(n, np.inf):
                    best[n], previous[n] = nd, k
                    heapq.heappush(queue, (nd, n))
    if reached is None:
        return None  # no path
    path = [goal, nodes[reached]]
    while reached != (0, 0):
        reached = previous[reached]
        path.append(nodes[reached])
    path[-1] = start
    path.reverse()
    # Pull tight: from each point, jump to the farthest point in sight.
    tight, i = [path[0]], 0
    while i < len(path) - 1:
        j = len(path) - 1
        while j > i + 1 and not free(path[i], path[j]):
            j -= 1
        tight.append(path[j])
        i = j
    return np.array(tight)


auvplan.register_global_planner("grid", grid_planner, "Dijkstra on a 1 m grid, pulled tight (Python)")

world = auvplan.World(scenario)
c = world.clearance([6.0, 3.0, 4.0])
print(f"clearance at [6, 3, 4]: {c.value:.3f} m to {c.kind} {c.index}")  # 3 - 1.5 - 0.5 = 1.0

out = sys.argv[1] if len(sys.argv) > 1 else None
for planner in ("RRTstar", "grid"):
    r = auvplan.run(scenario, seed=1, deterministic=True, global_planner=planner, out=out and f"{out}/{planner}")
    v = r.summary["vehicles"][0]
    xyz = r.trajectory[:, 2:5]
    print(
        f"{planner:9s} {'SUCCESS' if r.success else 'FAILED: ' + r.failure}: "
        f"goals {v['goals_reached']}/{len(v['goals'])}, path {v['path_length_m']:.1f} m, "
        f"min clearance {v['min_clearance_m']:.3f} m, {len(r.global_path)} global waypoints, "
        f"{int(r.plans[:, 1].max()) + 1 if len(r.plans) else 0} cycles, "
        f"{len(xyz)} trajectory samples ending at {np.round(xyz[-1], 2).tolist()}"
    )
    if not r.success:
        sys.exit(1)
