"""Read the files an `auvplan run` writes into its output directory.

The files and their columns are the contract of docs/scenario-format.md and the README
("Files a run writes"). Everything here uses only the standard library, numpy and yaml, so
that the figures (plot_run.py) and the replay (make_replay.py) share one reader.

Frame NED: x north, y east, z down (z is depth, z >= 0 under water).
"""

import csv
import json
import math
import os
import re

import numpy as np
import yaml

#: Files a run directory must hold for the figures and the replay.
REQUIRED_FILES = ("summary.json", "trajectory.csv", "global_path.csv", "plans.csv")

#: Vehicle defaults of the scenario format (scenario/Scenario.h).
DEFAULT_VEHICLE_RADIUS = 0.5
DEFAULT_OBSERVATION_DISTANCE = 2.0
#: Smallest depth range of the depth colour scale (m).
MIN_DEPTH_SPAN = 1.0

#: Distinct vehicle colours, chosen to stand out against the depth colour map (viridis).
VEHICLE_COLOURS = ("#d62728", "#ff7f0e", "#9467bd", "#e377c2", "#8c564b", "#17becf", "#1f3b99", "#7f7f7f")

_POI_INDEX = re.compile(r"point of interest (\d+)")


class RunFilesError(Exception):
    """A run directory or scenario file is missing or does not follow the contract."""


def vehicle_colour(index):
    """The colour of the index-th vehicle."""
    return VEHICLE_COLOURS[index % len(VEHICLE_COLOURS)]


def _vec(value, size, where):
    try:
        out = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError) as error:
        raise RunFilesError(f"{where}: expected {size} numbers, got {value!r}") from error
    if out.size != size:
        raise RunFilesError(f"{where}: expected {size} numbers, got {value!r}")
    return out


class MovingObstacle:
    """A moving sphere and its motion model, evaluated as the C++ MotionModel does."""

    def __init__(self, radius, motion, where):
        self.radius = float(radius)
        if not isinstance(motion, dict) or len(motion) != 1:
            raise RunFilesError(f"{where}.motion: expected exactly one motion model")
        (self.kind, params), = motion.items()
        if self.kind == "constant_velocity":
            self.start = _vec(params["start"], 3, where + ".start")
            self.velocity = _vec(params["velocity"], 3, where + ".velocity")
        elif self.kind == "sinusoid":
            self.center = _vec(params["center"], 3, where + ".center")
            self.amplitude = _vec(params["amplitude"], 3, where + ".amplitude")
            self.omega = float(params["omega"])
            self.phase = float(params.get("phase", 0.0))
        elif self.kind == "waypoints":
            rows = np.asarray(params, dtype=float).reshape(-1, 4)
            self.times = rows[:, 0]
            self.points = rows[:, 1:4]
        else:
            raise RunFilesError(f"{where}.motion: unknown motion model '{self.kind}'")

    def position(self, t):
        """Centre at time(s) t: shape (3,) for a scalar, (n, 3) for an array."""
        ts = np.atleast_1d(np.asarray(t, dtype=float))
        if self.kind == "constant_velocity":
            out = self.start[None, :] + ts[:, None] * self.velocity[None, :]
        elif self.kind == "sinusoid":
            out = self.center[None, :] + self.amplitude[None, :] * np.sin(self.omega * ts + self.phase)[:, None]
        else:  # waypoints: piecewise linear in time, held at the ends
            out = np.stack([np.interp(ts, self.times, self.points[:, k]) for k in range(3)], axis=1)
        return out[0] if np.ndim(t) == 0 else out

    def as_json(self):
        """The motion model in the scenario's own terms, for the replay page."""
        if self.kind == "constant_velocity":
            return {"constant_velocity": {"start": self.start.tolist(), "velocity": self.velocity.tolist()}}
        if self.kind == "sinusoid":
            return {"sinusoid": {"center": self.center.tolist(), "amplitude": self.amplitude.tolist(),
                                 "omega": self.omega, "phase": self.phase}}
        return {"waypoints": np.column_stack([self.times, self.points]).tolist()}


class Scenario:
    """The parts of a scenario file (auvplan-scenario/1) that the figures show."""

    def __init__(self, path):
        try:
            with open(path, encoding="utf-8") as stream:
                doc = yaml.safe_load(stream)
        except OSError as error:
            raise RunFilesError(f"{path}: cannot read the scenario ({error.strerror})") from error
        except yaml.YAMLError as error:
            raise RunFilesError(f"{path}: not valid YAML ({error})") from error
        if not isinstance(doc, dict) or "world" not in doc:
            raise RunFilesError(f"{path}: not an auvplan scenario (no 'world')")
        self.path = path
        self.name = str(doc.get("name", os.path.basename(path)))
        world = doc["world"] or {}
        try:
            self.bounds_min = _vec(world["bounds"]["min"], 3, "world.bounds.min")
            self.bounds_max = _vec(world["bounds"]["max"], 3, "world.bounds.max")
        except (KeyError, TypeError) as error:
            raise RunFilesError(f"{path}: world.bounds with min and max is required") from error
        self.cage = None
        if world.get("cage"):
            cage = world["cage"]
            self.cage = {"center": _vec(cage["center"], 2, "world.cage.center"), "radius": float(cage["radius"]),
                         "depth": float(cage["depth"]), "net_clearance": float(cage.get("net_clearance", 0.0))}
        self.spheres = []  # (center (3,), radius)
        self.boxes = []  # (min (3,), max (3,))
        for i, obstacle in enumerate(world.get("obstacles") or []):
            where = f"world.obstacles[{i}]"
            if "sphere" in obstacle:
                s = obstacle["sphere"]
                self.spheres.append((_vec(s["center"], 3, where + ".sphere.center"), float(s["radius"])))
            elif "box" in obstacle:
                b = obstacle["box"]
                self.boxes.append((_vec(b["min"], 3, where + ".box.min"), _vec(b["max"], 3, where + ".box.max")))
            else:
                raise RunFilesError(f"{path}: {where}: expected a sphere or a box")
        self.moving = [MovingObstacle(m["radius"], m["motion"], f"world.moving_obstacles[{i}]")
                       for i, m in enumerate(world.get("moving_obstacles") or [])]
        pois = world.get("points_of_interest") or []
        self.pois = np.asarray(pois, dtype=float).reshape(-1, 3)
        planner = doc.get("planner") or {}
        self.horizon = planner.get("horizon")
        self.observation_distance = float(planner.get("observation_distance", DEFAULT_OBSERVATION_DISTANCE))
        default_radius = float((doc.get("vehicle") or {}).get("radius", DEFAULT_VEHICLE_RADIUS))
        self.vehicles = []
        for v in doc.get("vehicles") or []:
            self.vehicles.append({"name": str(v["name"]), "start": _vec(v["start"], 3, "start"),
                                  "goals": np.asarray(v.get("goals") or [], dtype=float).reshape(-1, 3),
                                  "radius": float(v.get("radius", default_radius))})


def _read_csv(path, columns):
    """Rows of a CSV file as {column: list of strings}, checking the header."""
    try:
        with open(path, newline="", encoding="utf-8") as stream:
            reader = csv.reader(stream)
            header = next(reader, None)
            if header is None:
                raise RunFilesError(f"{path}: empty file (expected the header {','.join(columns)})")
            index = {name: i for i, name in enumerate(header)}
            missing = [c for c in columns if c not in index]
            if missing:
                raise RunFilesError(f"{path}: missing column(s) {', '.join(missing)} (header: {','.join(header)})")
            rows = [row for row in reader if row]
    except OSError as error:
        raise RunFilesError(f"{path}: cannot read ({error.strerror})") from error
    return {c: [row[index[c]] for row in rows] for c in header}


def _group(table, key, float_columns):
    """{key value: float array (n, len(float_columns))}, rows in file order."""
    groups = {}
    for i, name in enumerate(table[key]):
        groups.setdefault(name, []).append(i)
    out = {}
    for name, rows in groups.items():
        out[name] = np.array([[float(table[c][i]) for c in float_columns] for i in rows], dtype=float)
    return out


class Plans:
    """The locally optimal path of every planning cycle of one vehicle (plans.csv)."""

    def __init__(self, rows):
        # rows: (cycle, t, index, x, y, z)
        self.cycles = []
        self.times = np.zeros(0)
        self.paths = []
        if rows.size == 0:
            return
        order = np.lexsort((rows[:, 2], rows[:, 0]))
        rows = rows[order]
        times = []
        for chunk in np.split(rows, np.flatnonzero(np.diff(rows[:, 0])) + 1):
            self.cycles.append(int(chunk[0, 0]))
            times.append(float(chunk[0, 1]))
            self.paths.append(chunk[:, 3:6])
        self.times = np.array(times)

    def __len__(self):
        return len(self.cycles)

    def nearest(self, t):
        """Index of the cycle nearest in time to t (None without cycles)."""
        if not self.cycles:
            return None
        return int(np.argmin(np.abs(self.times - t)))

    def current(self, t):
        """Index of the last cycle planned at or before t (the plan being flown)."""
        if not self.cycles:
            return None
        return max(0, int(np.searchsorted(self.times, t + 1e-9, side="right")) - 1)


class Vehicle:
    """One vehicle of a run: its scenario entry and everything the run wrote about it."""

    def __init__(self, name, index):
        self.name = name
        self.index = index
        self.colour = vehicle_colour(index)
        self.radius = DEFAULT_VEHICLE_RADIUS
        self.start = None
        self.goals = np.zeros((0, 3))
        self.t = np.zeros(0)
        self.path = np.zeros((0, 3))
        self.global_legs = []  # [(leg, points (k, 3))]
        self.replans = []  # [(leg, replan, t, points (k, 3))]
        self.plans = Plans(np.zeros((0, 6)))
        self.summary = {}
        self.cycle_times = None  # (t, planning_ms) per cycle, when the run wrote them

    def position(self, t):
        """Executed position at time t (held at the ends)."""
        if self.t.size == 0:
            return self.start if self.start is not None else np.zeros(3)
        return np.array([np.interp(t, self.t, self.path[:, k]) for k in range(3)])


def read_net(run_dir):
    """net.csv as {t: {(azimuth_deg, depth, radius_m): (x, y, z)}}, or None without one."""
    path = os.path.join(run_dir, "net.csv")
    if not os.path.isfile(path):
        return None
    shapes = {}
    with open(path, encoding="utf-8") as stream:
        header = stream.readline().strip().split(",")
        if header != ["t", "azimuth_deg", "depth", "radius_m", "x", "y", "z"]:
            raise RunFilesError(f"{path}: header {','.join(header)}, expected t,azimuth_deg,depth,radius_m,x,y,z")
        for number, line in enumerate(stream, start=2):
            try:
                t, a, d, r, x, y, z = (float(v) for v in line.split(","))
            except ValueError as error:
                raise RunFilesError(f"{path}:{number}: not seven numbers ({error})") from error
            shapes.setdefault(t, {})[(a, d, r)] = (x, y, z)
    return shapes


#: Columns of coverage.csv and coverage_gaps.csv (a run with planner.inspection: coverage).
COVERAGE_COLUMNS = ("azimuth_deg", "depth", "first_seen_t", "best_standoff_m", "best_incidence_deg")
COVERAGE_GAP_COLUMNS = ("azimuth_deg", "depth", "reason")
#: Why a patch was never seen (coverage_gaps.csv), in the order the figures list them.
COVERAGE_GAP_REASONS = ("obstacle", "fish", "out_of_reach", "not_viewed")


def _read_numbers(path, columns):
    """A CSV file whose header is exactly columns, as a float array (rows, len(columns)); the literal
    `nan` (any case), or an empty field, is NaN."""
    rows = []
    with open(path, encoding="utf-8") as stream:
        header = stream.readline().strip().split(",")
        if header != list(columns):
            raise RunFilesError(f"{path}: header {','.join(header)}, expected {','.join(columns)}")
        for number, line in enumerate(stream, start=2):
            if not line.strip():
                continue
            try:
                row = [float(v) if v.strip() else math.nan for v in line.split(",")]
            except ValueError as error:
                raise RunFilesError(f"{path}:{number}: not {len(columns)} numbers ({error})") from error
            if len(row) != len(columns):
                raise RunFilesError(f"{path}:{number}: {len(row)} fields, expected {len(columns)}")
            rows.append(row)
    return np.array(rows, dtype=float).reshape(-1, len(columns))


def _grid_axis(values, single):
    """(centres, edges, spacing) of the grid whose cell centres are values: the distinct values in
    order, the cell edges halfway between them (continued by half a spacing at both ends) and the
    typical spacing (single: the spacing when there is one value only, e.g. 360 deg of azimuth)."""
    centres = np.unique(values)
    if centres.size == 0:
        return centres, np.zeros(1), float(single)
    step = float(np.median(np.diff(centres))) if centres.size > 1 else float(single)
    middles = 0.5 * (centres[:-1] + centres[1:])
    edges = np.concatenate([[centres[0] - 0.5 * step], middles, [centres[-1] + 0.5 * step]])
    return centres, edges, step


def read_coverage_gaps(run_dir):
    """coverage_gaps.csv as (azimuth_deg (n,), depth (n,), reasons [n strings]), or None without one."""
    path = os.path.join(run_dir, "coverage_gaps.csv")
    if not os.path.isfile(path):
        return None
    azimuth, depth, reasons = [], [], []
    with open(path, encoding="utf-8") as stream:
        header = stream.readline().strip().split(",")
        if header != list(COVERAGE_GAP_COLUMNS):
            raise RunFilesError(f"{path}: header {','.join(header)}, expected {','.join(COVERAGE_GAP_COLUMNS)}")
        for number, line in enumerate(stream, start=2):
            if not line.strip():
                continue
            fields = line.strip().split(",")
            try:
                a, d = float(fields[0]), float(fields[1])
                reason = fields[2].strip()
            except (IndexError, ValueError) as error:
                raise RunFilesError(f"{path}:{number}: expected azimuth_deg,depth,reason ({error})") from error
            azimuth.append(a)
            depth.append(d)
            reasons.append(reason)
    return np.array(azimuth, dtype=float), np.array(depth, dtype=float), reasons


class _Patches:
    """What the wall's and the bottom's patch sets share: first_seen_t, seen and reason per patch."""

    def fraction_at(self, t):
        """Fraction of the patches (counted, as summary.json counts them) first seen at or before time(s) t."""
        if len(self) == 0:
            return np.zeros_like(np.asarray(t, dtype=float))
        times = np.sort(self.first_seen_t[self.seen])
        return np.searchsorted(times, np.asarray(t, dtype=float) + 1e-9, side="right") / len(self)

    def gap_counts(self):
        """{reason: unseen patches}, the contract's reasons first (each, even at 0), then any other."""
        counts = {reason: 0 for reason in COVERAGE_GAP_REASONS}
        for reason in self.reason[~self.seen]:
            counts[reason] = counts.get(reason, 0) + 1
        return counts


class Coverage(_Patches):
    """The net patches of a coverage run (coverage.csv, coverage_gaps.csv): a regular grid of
    azimuth (deg, [0, 360)) by depth (m) on the undeformed cage wall. Per patch (file order):
    azimuth, depth, first_seen_t (s), best_standoff (m), best_incidence (deg), all NaN for a
    patch never seen, and reason: '' when seen, else why not (coverage_gaps.csv; 'unknown' for
    an unseen patch that file does not list, or without the file)."""

    def __init__(self, rows, gaps=None):
        self.azimuth, self.depth = rows[:, 0], rows[:, 1]
        self.first_seen_t, self.best_standoff, self.best_incidence = rows[:, 2], rows[:, 3], rows[:, 4]
        self.seen = np.isfinite(self.first_seen_t)
        self.azimuths, self.azimuth_edges, self.width = _grid_axis(self.azimuth, 360.0)
        self.depths, self.depth_edges, self.height = _grid_axis(
            self.depth, 2.0 * float(self.depth.max()) if len(self.depth) and self.depth.max() > 0 else 1.0)
        self.column = np.searchsorted(self.azimuths, self.azimuth)
        self.row = np.searchsorted(self.depths, self.depth)
        self.reason = np.where(self.seen, "", "unknown").astype(object)
        if gaps is not None:
            index = {(c, r): i for i, (c, r) in enumerate(zip(self.column, self.row))}
            for a, d, reason in zip(*gaps):
                i = index.get((self._nearest(self.azimuths, a), self._nearest(self.depths, d)))
                if i is not None and not self.seen[i]:
                    self.reason[i] = reason

    @staticmethod
    def _nearest(centres, value):
        return int(np.argmin(np.abs(centres - value))) if len(centres) else -1

    def __len__(self):
        return len(self.azimuth)

    def grid(self, values, fill=np.nan):
        """values (one per patch) as a (rows = depths, columns = azimuths) array, fill where no patch is."""
        values = np.asarray(values)
        dtype = object if values.dtype == object else float
        out = np.full((len(self.depths), len(self.azimuths)), fill, dtype=dtype)
        out[self.row, self.column] = values
        return out



def read_coverage(run_dir):
    """coverage.csv (with coverage_gaps.csv, when there is one) as a Coverage, or None without one."""
    path = os.path.join(run_dir, "coverage.csv")
    if not os.path.isfile(path):
        return None
    return Coverage(_read_numbers(path, COVERAGE_COLUMNS), read_coverage_gaps(run_dir))


#: Columns of coverage_bottom.csv (a coverage run with planner.coverage.bottom: true).
COVERAGE_BOTTOM_COLUMNS = ("azimuth_deg", "radius_m", "first_seen_t", "best_standoff_m", "best_incidence_deg",
                           "reason")


def _number(text):
    """A CSV field as a float: the literal `nan` (any case) or an empty field is NaN."""
    text = text.strip()
    return float(text) if text else math.nan


class CoverageBottom(_Patches):
    """The bottom patches of a coverage run (coverage_bottom.csv): a polar grid on the undeformed
    bottom disk (z = the cage depth) about the cage axis, rings of width dr at radius_m =
    (j + 0.5) dr, each ring split into its own number of equal azimuth cells (deg, [0, 360),
    atan2(y - cy, x - cx) of the cell centre). Per patch (file order): azimuth, radius,
    first_seen_t (s), best_standoff (m), best_incidence (deg), all NaN for a patch never seen,
    and reason: '' when seen, else why not ('unknown' for an unseen patch the file gives none).
    Per patch too: its ring (index into rings), its azimuth width (deg) and its radial edges."""

    def __init__(self, azimuth, radius, first_seen_t, best_standoff, best_incidence, reasons):
        self.azimuth = np.asarray(azimuth, dtype=float).reshape(-1)
        self.radius = np.asarray(radius, dtype=float).reshape(-1)
        self.first_seen_t = np.asarray(first_seen_t, dtype=float).reshape(-1)
        self.best_standoff = np.asarray(best_standoff, dtype=float).reshape(-1)
        self.best_incidence = np.asarray(best_incidence, dtype=float).reshape(-1)
        self.seen = np.isfinite(self.first_seen_t)
        reasons = np.asarray([str(r).strip() for r in reasons] if len(reasons) else [], dtype=object)
        self.reason = np.where(self.seen, "", np.where(reasons == "", "unknown", reasons)).astype(object)
        # Rings: the distinct radii (to 0.1 mm, as the file rounds them), their spacing dr.
        self.rings = np.unique(np.round(self.radius, 4)) if len(self.radius) else np.zeros(0)
        self.ring = np.searchsorted(self.rings, np.round(self.radius, 4))
        if len(self.rings) > 1:
            self.dr = float(np.median(np.diff(self.rings)))
        else:
            self.dr = 2.0 * float(self.rings[0]) if len(self.rings) and self.rings[0] > 0 else 1.0
        per_ring = np.bincount(self.ring, minlength=len(self.rings)) if len(self.rings) else np.zeros(0, int)
        #: Cells of each ring, and each patch's azimuth width (deg): 360 / the cells of its ring.
        self.ring_cells = per_ring
        self.width = 360.0 / np.maximum(per_ring[self.ring], 1) if len(self.ring) else np.zeros(0)
        self.radius_inner = np.maximum(self.radius - 0.5 * self.dr, 0.0)
        self.radius_outer = self.radius + 0.5 * self.dr

    def __len__(self):
        return len(self.azimuth)

    @property
    def outer_radius(self):
        """The disk's radius: the outer edge of the outermost ring (0 without patches)."""
        return float(self.radius_outer.max()) if len(self) else 0.0

    def area(self):
        """Each patch's area (m^2): its annular sector."""
        return np.radians(self.width) * 0.5 * (self.radius_outer ** 2 - self.radius_inner ** 2)

    def xy(self, centre):
        """The patch centres (n, 2) in x, y for the cage axis at centre (cx, cy)."""
        a = np.radians(self.azimuth)
        return np.column_stack([centre[0] + self.radius * np.cos(a), centre[1] + self.radius * np.sin(a)])



def read_coverage_bottom(run_dir):
    """coverage_bottom.csv as a CoverageBottom, or None without one (a run that did not cover the
    net's bottom). `nan` (any case) or an empty field is NaN; the reason is the last field."""
    path = os.path.join(run_dir, "coverage_bottom.csv")
    if not os.path.isfile(path):
        return None
    columns = [[] for _ in COVERAGE_BOTTOM_COLUMNS]
    with open(path, encoding="utf-8") as stream:
        header = [h.strip() for h in stream.readline().strip().split(",")]
        if header != list(COVERAGE_BOTTOM_COLUMNS):
            raise RunFilesError(f"{path}: header {','.join(header)}, expected {','.join(COVERAGE_BOTTOM_COLUMNS)}")
        for number, line in enumerate(stream, start=2):
            if not line.strip():
                continue
            fields = line.rstrip("\r\n").split(",")
            if len(fields) != len(COVERAGE_BOTTOM_COLUMNS):
                raise RunFilesError(f"{path}:{number}: {len(fields)} fields, expected {len(COVERAGE_BOTTOM_COLUMNS)} "
                                    f"({','.join(COVERAGE_BOTTOM_COLUMNS)})")
            try:
                values = [_number(v) for v in fields[:-1]]
            except ValueError as error:
                raise RunFilesError(f"{path}:{number}: not five numbers and a reason ({error})") from error
            if not (math.isfinite(values[0]) and math.isfinite(values[1])):
                raise RunFilesError(f"{path}:{number}: azimuth_deg and radius_m must be numbers")
            for column, value in zip(columns, values + [fields[-1].strip()]):
                column.append(value)
    return CoverageBottom(*columns)


class Run:
    """A run directory: summary, trajectories, global paths, plans, events and the scenario."""

    def __init__(self, run_dir, scenario_path=None):
        self.dir = run_dir
        if not os.path.isdir(run_dir):
            raise RunFilesError(f"{run_dir}: no such directory (write one with `auvplan run SCENARIO --out DIR`)")
        scenario_path = scenario_path or os.path.join(run_dir, "scenario.yaml")
        missing = [f for f in REQUIRED_FILES if not os.path.isfile(os.path.join(run_dir, f))]
        if not os.path.isfile(scenario_path):
            missing.append(scenario_path if scenario_path != os.path.join(run_dir, "scenario.yaml") else "scenario.yaml")
        if missing:
            raise RunFilesError(f"{run_dir}: not a complete run directory, missing {', '.join(missing)} "
                                f"(write one with `auvplan run SCENARIO --out DIR`)")
        self.scenario = Scenario(scenario_path)
        try:
            with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as stream:
                self.summary = json.load(stream)
        except json.JSONDecodeError as error:
            raise RunFilesError(f"{run_dir}/summary.json: not valid JSON ({error})") from error

        names = [v["name"] for v in self.scenario.vehicles]
        trajectory = _read_csv(os.path.join(run_dir, "trajectory.csv"), ("vehicle", "t", "x", "y", "z"))
        for name in trajectory["vehicle"]:
            if name not in names:
                names.append(name)
        self.vehicles = [Vehicle(name, i) for i, name in enumerate(names)]
        by_name = {v.name: v for v in self.vehicles}
        for spec in self.scenario.vehicles:
            v = by_name[spec["name"]]
            v.radius, v.start, v.goals = spec["radius"], spec["start"], spec["goals"]
        for entry in self.summary.get("vehicles", []):
            if entry.get("name") in by_name:
                by_name[entry["name"]].summary = entry

        for name, rows in _group(trajectory, "vehicle", ("t", "x", "y", "z")).items():
            order = np.argsort(rows[:, 0], kind="stable")
            by_name[name].t, by_name[name].path = rows[order, 0], rows[order, 1:4]

        table = _read_csv(os.path.join(run_dir, "global_path.csv"), ("vehicle", "leg", "index", "x", "y", "z"))
        for name, rows in _group(table, "vehicle", ("leg", "index", "x", "y", "z")).items():
            legs = []
            for leg in sorted(set(rows[:, 0].astype(int))):
                chunk = rows[rows[:, 0] == leg]
                legs.append((leg, chunk[np.argsort(chunk[:, 1]), 2:5]))
            if name in by_name:
                by_name[name].global_legs = legs

        replans_path = os.path.join(run_dir, "global_replans.csv")
        if os.path.isfile(replans_path):
            table = _read_csv(replans_path, ("vehicle", "leg", "replan", "t", "index", "x", "y", "z"))
            for name, rows in _group(table, "vehicle", ("leg", "replan", "t", "index", "x", "y", "z")).items():
                keys = sorted({(int(a), int(b)) for a, b in rows[:, 0:2]})
                for leg, replan in keys:
                    chunk = rows[(rows[:, 0] == leg) & (rows[:, 1] == replan)]
                    chunk = chunk[np.argsort(chunk[:, 3])]
                    if name in by_name:
                        by_name[name].replans.append((leg, replan, float(chunk[0, 2]), chunk[:, 4:7]))

        plans = _read_csv(os.path.join(run_dir, "plans.csv"), ("vehicle", "cycle", "t", "index", "x", "y", "z"))
        for name, rows in _group(plans, "vehicle", ("cycle", "t", "index", "x", "y", "z")).items():
            if name in by_name:
                by_name[name].plans = Plans(rows)
        self._read_cycle_times(plans)

        self.events = []
        events_path = os.path.join(run_dir, "events.jsonl")
        if os.path.isfile(events_path):
            with open(events_path, encoding="utf-8") as stream:
                for line in stream:
                    line = line.strip()
                    if line:
                        try:
                            self.events.append(json.loads(line))
                        except json.JSONDecodeError:
                            continue

        # Points of interest observed (summary.json) and when (events.jsonl).
        self.pois_observed = set()
        for v in self.vehicles:
            self.pois_observed.update(int(i) for i in v.summary.get("pois_observed", []))
        self.poi_observed_time = {}
        for e in self.events:
            if e.get("type") == "poi_observed":
                match = _POI_INDEX.search(str(e.get("detail", "")))
                if match:
                    i = int(match.group(1))
                    self.poi_observed_time[i] = min(float(e.get("t", 0.0)), self.poi_observed_time.get(i, math.inf))
                    self.pois_observed.add(i)

        ends = [v.t[-1] for v in self.vehicles if v.t.size]
        self.t_end = float(max(ends)) if ends else float(self.summary.get("simulated_time_s", 0.0))

    def _read_cycle_times(self, plans):
        """Per-cycle planning time, when the run wrote it: cycles.csv (vehicle,cycle,t,planning_ms,...)
        or a planning_ms column in plans.csv. Neither is in the contract yet."""
        cycles_path = os.path.join(self.dir, "cycles.csv")
        table = None
        if os.path.isfile(cycles_path):
            table = _read_csv(cycles_path, ("vehicle", "t", "planning_ms"))
        elif "planning_ms" in plans:
            table = plans
        if table is None:
            return
        seen = {}
        for i, name in enumerate(table["vehicle"]):
            key = (name, table["cycle"][i] if "cycle" in table else i)
            if key in seen:
                continue
            seen[key] = (float(table["t"][i]), float(table["planning_ms"][i]),
                         table["status"][i] if "status" in table else "")
        for v in self.vehicles:
            rows = [value for (name, _), value in seen.items() if name == v.name]
            rows.sort(key=lambda r: r[0])
            v.cycle_times = rows

    @property
    def name(self):
        return self.summary.get("scenario", self.scenario.name)

    @property
    def success(self):
        return bool(self.summary.get("success", False))

    def depth_range(self):
        """(min, max) depth over what is coloured by depth: trajectories and plans."""
        values = [v.path[:, 2] for v in self.vehicles if v.path.size]
        values += [p[:, 2] for v in self.vehicles for p in v.plans.paths]
        if not values:
            return 0.0, 1.0
        z = np.concatenate(values)
        lo, hi = float(z.min()), float(z.max())
        if hi - lo < MIN_DEPTH_SPAN:  # a level path is one colour, not a gradient of centimetres
            middle = 0.5 * (lo + hi)
            lo, hi = max(0.0, middle - 0.5 * MIN_DEPTH_SPAN), max(0.0, middle - 0.5 * MIN_DEPTH_SPAN) + MIN_DEPTH_SPAN
        return lo, hi

    def extent(self):
        """(lo (3,), hi (3,)): the world bounds, grown to hold the cage and everything flown."""
        lo, hi = self.scenario.bounds_min.copy(), self.scenario.bounds_max.copy()
        cage = self.scenario.cage
        if cage:
            c, r = cage["center"], cage["radius"]
            lo[:2] = np.minimum(lo[:2], c - r)
            hi[:2] = np.maximum(hi[:2], c + r)
            lo[2], hi[2] = min(lo[2], 0.0), max(hi[2], cage["depth"])
        for v in self.vehicles:
            if v.path.size:
                lo, hi = np.minimum(lo, v.path.min(axis=0)), np.maximum(hi, v.path.max(axis=0))
        return lo, hi
