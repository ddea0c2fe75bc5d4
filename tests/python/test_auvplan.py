"""Tests of the `auvplan` Python module (python/): run, check, Python global planners, the
clearance query. Run by ctest (Python.Module) with build/python on PYTHONPATH."""
import csv
import io
import json
import os
import pathlib
import re

import numpy as np
import pytest

import auvplan

SOURCE = os.environ.get("AUVPLAN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))

SPHERE_CENTER = (5.0, 0.0, 3.0)
SPHERE_RADIUS = 1.5
VEHICLE_RADIUS = 0.5
START = (0.0, 0.0, 3.0)
GOAL = (10.0, 0.0, 3.0)
DETOUR = (5.0, 3.5, 3.0)  # 3.5 m from the sphere's centre: free for the vehicle


def small_scenario(algorithm="RRTstar"):
    """One vehicle crosses a 13 x 10 x 6 m box past one sphere."""
    return {
        "format": "auvplan-scenario/1",
        "name": "python_small",
        "vehicle": {"radius": VEHICLE_RADIUS, "speed": 1.0},
        "planner": {
            "horizon": 10,
            "step": 1.0,
            "rate_hz": 5.0,
            "global": {"algorithm": algorithm, "time_limit_s": 0.3, "seed": 3},
        },
        "world": {
            "bounds": {"min": [-1, -5, 0], "max": [12, 5, 6]},
            "obstacles": [{"sphere": {"center": list(SPHERE_CENTER), "radius": SPHERE_RADIUS}}],
        },
        "vehicles": [{"name": "auv1", "start": list(START), "goals": [list(GOAL)]}],
        "limits": {"time_s": 60, "goal_tolerance": 0.5},
    }


def read_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], rows[1:]


def assert_array_matches_csv(array, text, vehicles):
    """The array holds the file's rows: the vehicle column as the index of its name."""
    header, rows = read_csv(text)
    assert array.shape == (len(rows), len(header))
    for i, row in enumerate(rows):
        assert vehicles[int(array[i, 0])] == row[0]
        np.testing.assert_array_equal(array[i, 1:], [float(x) for x in row[1:]])


def min_distance_to_sphere(points):
    return float(np.min(np.linalg.norm(points - np.array(SPHERE_CENTER), axis=1)))


# --- run -------------------------------------------------------------------------------


def test_run_dict_returns_the_files_it_writes(tmp_path):
    out = tmp_path / "run"
    r = auvplan.run(small_scenario(), seed=5, deterministic=True, out=out)
    assert r.success, r.failure
    assert r.out == str(out)
    assert r.vehicles == ["auv1"]
    assert r.seed == 5 and r.summary["seed"] == 5
    assert r.global_planner == "RRTstar"
    # summary is summary.json as a dict
    with open(out / "summary.json") as f:
        assert r.summary == json.load(f)
    assert r.summary["vehicles"][0]["goals_reached"] == 1
    assert r.summary["vehicles"][0]["collided"] is False
    # the arrays are the CSV files, column for column
    assert r.trajectory.ndim == 2 and r.trajectory.shape[1] == 5 and r.trajectory.shape[0] > 50
    assert r.plans.ndim == 2 and r.plans.shape[1] == 7 and r.plans.shape[0] > 10
    assert r.global_path.shape[1] == 6
    for array, name in ((r.trajectory, "trajectory.csv"), (r.plans, "plans.csv"), (r.global_path, "global_path.csv")):
        with open(out / name) as f:
            text = f.read()
        assert r.files[name] == text
        assert_array_matches_csv(array, text, r.vehicles)
    # every file written is in files, with its content
    written = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    assert sorted(r.files) == written
    assert {"summary.json", "trajectory.csv", "plans.csv", "global_path.csv", "events.jsonl", "scenario.yaml"} <= set(
        written
    )
    assert len(r.events) == len(r.files["events.jsonl"].splitlines())
    # a second run into the same directory: a file it does not write is not among its files
    (out / "notes.txt").write_text("mine")
    again = auvplan.run(small_scenario(), seed=5, deterministic=True, out=out)
    assert "notes.txt" not in again.files
    assert sorted(again.files) == written
    assert again.files["trajectory.csv"] == r.files["trajectory.csv"]
    assert any(e["type"] == "goal_reached" for e in r.events)
    # the flight: from the start to the goal, never inside the sphere
    np.testing.assert_allclose(r.trajectory[0, 2:5], START)
    assert np.linalg.norm(r.trajectory[-1, 2:5] - np.array(GOAL)) <= 0.5 + 1e-9
    assert min_distance_to_sphere(r.trajectory[:, 2:5]) >= SPHERE_RADIUS + VEHICLE_RADIUS
    # scenario.yaml is the dict as YAML: `auvplan check` and check() take it
    assert auvplan.check(str(out / "scenario.yaml"))["obstacles"] == 1


def test_run_without_out_keeps_nothing_and_is_deterministic(tmp_path):
    kept = auvplan.run(small_scenario(), seed=5, deterministic=True, out=tmp_path / "kept")
    r = auvplan.run(small_scenario(), seed=5, deterministic=True)
    assert r.success and r.out is None
    np.testing.assert_array_equal(r.trajectory, kept.trajectory)
    np.testing.assert_array_equal(r.plans, kept.plans)
    assert r.files["trajectory.csv"] == kept.files["trajectory.csv"]
    # the temporary directory the files went to is gone (summary.json names it in the replay command)
    match = re.search(r"auvplan run (\S*auvplan-run-[A-Za-z0-9]+)/scenario\.yaml", json.dumps(r.summary))
    assert match, "the summary's replay command names the temporary directory"
    assert not os.path.exists(match.group(1))


def test_run_a_file_with_seed_and_planner_override(tmp_path):
    path = tmp_path / "s.yaml"
    r0 = auvplan.run(small_scenario(), out=tmp_path / "first")
    path.write_text(r0.files["scenario.yaml"])
    r = auvplan.run(str(path), seed=11, global_planner="RRTConnect", deterministic=True)
    assert r.success, r.failure
    assert r.seed == 11 and r.global_planner == "RRTConnect"


def test_run_unknown_planner_is_a_value_error():
    with pytest.raises(ValueError, match="known planners"):
        auvplan.run(small_scenario(), global_planner="NoSuchPlanner")


def test_run_bad_scenario_raises_scenario_error():
    bad = small_scenario()
    bad["vehicles"][0]["start"] = [0, 0]
    with pytest.raises(auvplan.ScenarioError, match=r"<dict>: vehicles\[0\]\.start"):
        auvplan.run(bad)


# --- check -----------------------------------------------------------------------------


def test_check_a_good_file_and_dict():
    info = auvplan.check(os.path.join(SOURCE, "scenarios", "case1_cluttered.yaml"))
    assert info == {
        "name": "case1_cluttered",
        "vehicles": 1,
        "goals": 1,
        "obstacles": 9,
        "meshes": 0,
        "map_boxes": 0,
        "moving_obstacles": 0,
        "points_of_interest": 0,
    }
    site = auvplan.check(os.path.join(SOURCE, "scenarios", "case9_farm_site.yaml"))
    assert site["meshes"] == 2 and site["map_boxes"] > 100
    assert auvplan.check(small_scenario())["name"] == "python_small"
    assert auvplan.check(pathlib.Path(SOURCE) / "scenarios" / "case1_cluttered.yaml")["obstacles"] == 9


def test_check_bad_dict_names_the_key():
    bad = small_scenario()
    bad["world"]["obstacles"][0]["sphere"]["radius"] = -1
    bad["vehicle"]["speed"] = "fast"
    with pytest.raises(auvplan.ScenarioError) as caught:
        auvplan.check(bad)
    assert isinstance(caught.value, ValueError)
    message = str(caught.value)
    assert "<dict>: world.obstacles[0].sphere.radius" in message
    assert "vehicle.speed" in message
    keys = {e["key"] for e in caught.value.errors}
    assert {"world.obstacles[0].sphere.radius", "vehicle.speed"} <= keys
    assert all(e["file"] == "<dict>" and e["line"] == 0 for e in caught.value.errors)


def test_check_bad_file_names_file_line_and_key(tmp_path):
    path = tmp_path / "bad.yaml"
    text = open(os.path.join(SOURCE, "scenarios", "case1_cluttered.yaml")).read()
    path.write_text(text.replace("vehicle: {radius: 0.5, speed: 1.0}", "vehicle: {radius: -0.5, speed: 1.0}"))
    with pytest.raises(auvplan.ScenarioError, match=re.escape(str(path)) + r":\d+: vehicle\.radius"):
        auvplan.check(str(path))
    with pytest.raises(auvplan.ScenarioError, match="cannot be opened"):
        auvplan.check(str(tmp_path / "missing.yaml"))


def test_check_unsupported_value_in_dict():
    bad = small_scenario()
    bad["vehicle"]["radius"] = object()
    with pytest.raises(auvplan.ScenarioError, match=r"<dict>: vehicle\.radius must be a dict, list"):
        auvplan.check(bad)


def test_numpy_values_in_a_dict_are_numbers():
    s = small_scenario()
    s["vehicles"][0]["start"] = np.array(START)
    s["vehicle"]["radius"] = np.float32(0.5)
    s["planner"]["horizon"] = np.int64(10)
    assert auvplan.check(s)["vehicles"] == 1


# --- Python global planners -----------------------------------------------------------


def test_python_planner_registered_and_flown():
    calls = []

    def detour(start, goal, request):
        calls.append(request)
        assert request.world.clearance(start).value > 0
        return [start, DETOUR, goal]

    auvplan.register_global_planner("py_detour", detour, "via a point beside the sphere")
    assert "py_detour" in auvplan.global_planners()
    assert "py_detour" in auvplan.python_global_planners()
    r = auvplan.run(small_scenario("py_detour"), deterministic=True)
    assert r.success, r.failure
    assert r.global_planner == "py_detour"
    assert calls, "the planner was called"
    np.testing.assert_array_equal(calls[0].start, START)
    np.testing.assert_array_equal(calls[0].goal, GOAL)
    assert calls[0].vehicle_radius == VEHICLE_RADIUS and calls[0].step == 1.0
    # deterministic runs give an iteration limit, and a wall-clock safety net of 60 s
    assert calls[0].iteration_limit == 150000 and calls[0].time_limit_s >= 60.0
    # its waypoints are the leg's global path (subdivided at the step, every point kept)
    path = r.global_path[r.global_path[:, 1] == 0][:, 3:6]
    for point in (START, DETOUR, GOAL):
        assert np.min(np.linalg.norm(path - np.array(point), axis=1)) < 1e-3, point
    assert np.max(np.linalg.norm(np.diff(path, axis=0), axis=1)) <= 1.0 + 1e-3
    # the vehicle went round by the detour's side
    assert np.max(r.trajectory[:, 3]) > 2.0
    # should_stop() is the time limit during the call (0.3 s here); a request kept after it says stop
    assert all(request.should_stop() for request in calls)

    # the override flies it too, for a scenario that names another planner
    r2 = auvplan.run(small_scenario("RRTstar"), global_planner="py_detour", deterministic=True)
    assert r2.success and r2.global_planner == "py_detour"
    np.testing.assert_array_equal(r2.global_path, r.global_path)


def test_an_anytime_python_planner_stops_when_told():
    improvements = []

    def anytime(start, goal, request):
        best = None
        while not request.should_stop():  # the time limit (0.3 s) ends it
            best = [start, DETOUR, goal]
            improvements.append(1)
        return best

    auvplan.register_global_planner("py_anytime", anytime)
    limits = []

    def recording(start, goal, request):
        limits.append(request.iteration_limit)
        return [start, DETOUR, goal]

    auvplan.register_global_planner("py_anytime_limits", recording)
    r = auvplan.run(small_scenario("py_anytime"), deterministic=False)
    assert r.success, r.failure
    assert improvements
    assert auvplan.run(small_scenario("py_anytime_limits"), deterministic=False).success
    assert limits and all(limit is None for limit in limits)  # only the time limit without --deterministic


def test_python_planner_through_an_obstacle_is_refused():
    auvplan.register_global_planner("py_straight", lambda start, goal, request: [start, goal])
    r = auvplan.run(small_scenario("py_straight"), deterministic=True)
    assert not r.success
    text = r.failure + r.files["events.jsonl"] + r.files["summary.json"]
    assert "fails the exact check" in text, text
    # never handed out: no global route, and the vehicle never came near the sphere
    assert r.global_path.shape[0] == 0
    assert min_distance_to_sphere(r.trajectory[:, 2:5]) >= SPHERE_RADIUS + VEHICLE_RADIUS


def test_python_planner_exception_is_a_clear_failure():
    def broken(start, goal, request):
        raise RuntimeError("the planner broke on purpose")

    auvplan.register_global_planner("py_broken", broken)
    r = auvplan.run(small_scenario("py_broken"), deterministic=True)
    assert not r.success
    text = r.failure + r.files["events.jsonl"] + r.files["summary.json"]
    assert "Python global planner 'py_broken' raised RuntimeError: the planner broke on purpose" in text, text
    assert r.global_path.shape[0] == 0


def test_python_planner_bad_answer_and_none():
    auvplan.register_global_planner("py_bad", lambda start, goal, request: "not a path")
    r = auvplan.run(small_scenario("py_bad"), deterministic=True)
    assert not r.success
    assert "must return an (N, 3) array-like" in r.failure + r.files["events.jsonl"]
    # registering the name again replaces the callable
    auvplan.register_global_planner("py_bad", lambda start, goal, request: None)
    r = auvplan.run(small_scenario("py_bad"), deterministic=True)
    assert not r.success
    assert "returned None" in r.failure + r.files["events.jsonl"]


def test_register_refuses_a_cpp_name_and_a_non_callable():
    with pytest.raises(ValueError, match="C\\+\\+ global planner"):
        auvplan.register_global_planner("RRTstar", lambda s, g, r: [s, g])
    with pytest.raises(ValueError, match="callable"):
        auvplan.register_global_planner("py_not_callable", 42)


# --- clearance ----------------------------------------------------------------------------


def test_clearance_sees_the_meshes_and_the_map_of_the_farm_site():
    # case 9: the barge (world.meshes[0]) and the seabed map; a file path with relative assets
    world = auvplan.World(os.path.join(SOURCE, "scenarios", "case9_farm_site.yaml"))
    c = world.clearance((18.0, -14.0, 4.5), radius=0.5, scope="static")  # 2 m under the keel
    assert c.kind == "mesh" and c.index == 0 and c.value == pytest.approx(2.0 - 0.5, abs=1e-6)
    assert world.clearance((18.0, -14.0, 1.0), scope="static").value < 0.0  # inside the hull
    near_floor = world.clearance((-22.0, 22.0, 25.0), radius=0.5, scope="static")  # above a mooring block
    assert near_floor.kind == "map_cell" and 0.0 < near_floor.value < 4.0
    assert world.segment_is_free((-4.0, -10.0, 1.5), (-4.0, 0.0, 1.5))  # under the collar
    assert not world.segment_is_free((-4.0, -10.0, 0.0), (-4.0, 0.0, 0.0))  # through its pipe



def test_clearance_of_a_sphere_is_distance_minus_radii():
    world = auvplan.World(small_scenario())
    assert world.radius == VEHICLE_RADIUS and world.obstacle_count == 1
    center = np.array(SPHERE_CENTER)
    for direction, distance in (((0, 1, 0), 2.7), ((1, 0, 0), 2.2), ((0.6, 0.8, 0), 2.5), ((0, 0, 1), 1.0)):
        point = center + distance * np.array(direction, dtype=float)
        for radius in (None, 0.2):
            r = VEHICLE_RADIUS if radius is None else radius
            c = world.clearance(point, radius=radius, scope="static")
            assert c.kind == "static_obstacle" and c.index == 0
            assert c.value == pytest.approx(distance - SPHERE_RADIUS - r, abs=1e-9)
    # the whole static world: the nearest thing wins (here the sphere, 0.7 m; the bounds are farther)
    value, kind, index = world.clearance((5.0, 2.7, 3.0))
    assert (kind, index) == ("static_obstacle", 0) and value == pytest.approx(0.7, abs=1e-9)
    # bounds: the centre's distance to the nearest face
    c = world.clearance((5.0, 4.0, 3.0), scope="bounds")
    assert c.kind == "bounds" and c.value == pytest.approx(1.0) and c.index == -1
    # inside the sphere: negative
    assert world.clearance(center).value == pytest.approx(-SPHERE_RADIUS - VEHICLE_RADIUS)
    # a segment through the sphere is not free; one beside it is
    assert not world.segment_is_free(START, GOAL)
    assert world.segment_is_free((0, 3.5, 3), (10, 3.5, 3))
    assert world.segment_clearance(START, GOAL).value < 0
    with pytest.raises(ValueError, match="scope"):
        world.clearance(center, scope="everything")
