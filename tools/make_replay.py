#!/usr/bin/env python3
"""Write the interactive 3-D replay of an auvplan run: one self-contained HTML file.

    make_replay.py RUN_DIR [--scenario FILE] [--out FILE] [--bundle FILE]

The page (default RUN_DIR/replay.html) holds the run's data as JSON and the replay script
bundled with three.js (tools/replay/src/replay.js, bundled at build time by
tools/CMakeLists.txt into BUILD/tools/replay/replay.bundle.js); it loads nothing from the
network. No browser is needed to write it.

The bundle is --bundle, else $AUVPLAN_REPLAY_BUNDLE, else the newest
build*/tools/replay/replay.bundle.js of this repository.

Exit status: 0 written; 2 invalid input (not a run directory, no bundle); 3 a Python module
is missing.
"""

import argparse
import glob
import html
import json
import os
import re
import sys

try:
    import numpy as np
    import yaml
except ImportError as _error:
    sys.stderr.write(f"make_replay.py: {_error}; install python3-numpy and python3-yaml (scripts/install-deps.sh)\n")
    sys.exit(3)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import auvplan_run  # noqa: E402
from auvplan_run import RunFilesError  # noqa: E402

TOOLS_DIR = os.path.dirname(os.path.abspath(__file__))
TEMPLATE = os.path.join(TOOLS_DIR, "replay", "template.html")
BUNDLE_NAME = os.path.join("tools", "replay", "replay.bundle.js")
#: Decimals kept for positions and times in the page (mm, ms).
DECIMALS = 3


def find_bundle(explicit=None):
    """The replay bundle to inline; RunFilesError with what to do when there is none."""
    if explicit:
        if not os.path.isfile(explicit):
            raise RunFilesError(f"replay bundle {explicit} does not exist (build the auvplan_replay_bundle target: "
                                "it fetches three.js with npm)")
        return explicit
    from_env = os.environ.get("AUVPLAN_REPLAY_BUNDLE")
    if from_env:
        return find_bundle(from_env)
    repo = os.path.dirname(TOOLS_DIR)
    found = [p for p in glob.glob(os.path.join(repo, "build*", BUNDLE_NAME)) if os.path.isfile(p)]
    if not found:
        raise RunFilesError("no replay bundle: build auvplan (its auvplan_replay_bundle target fetches three.js with "
                            f"npm into BUILD/{BUNDLE_NAME}) or pass --bundle FILE")
    return max(found, key=os.path.getmtime)


class Current:
    """The scenario's water current (world.current), evaluated as environment/Current.cpp does:

        v(z, t) = f(z) * (v0 + d * s_tide(t))

    v0 the surface velocity (NED, m/s), d = v0 / |v0|, f(z) the profile factor (linear between
    the [depth, factor] rows, held beyond them; 1 without a profile), s_tide(t) = amplitude *
    sin(2 pi t / period_s + phase). The seeded Gauss-Markov variation is random: the figures
    and the replay draw the mean current without it (and say so). Read here, for both tools,
    from the scenario file itself (auvplan_run.Scenario does not read world.current).
    """

    def __init__(self, spec, where="world.current"):
        if not isinstance(spec, dict) or "velocity" not in spec:
            raise RunFilesError(f"{where}: expected a map with a velocity, got {spec!r}")
        self.velocity = auvplan_run._vec(spec["velocity"], 3, where + ".velocity")
        rows = spec.get("profile") or []
        try:
            self.profile = np.asarray(rows, dtype=float).reshape(-1, 2)
        except (TypeError, ValueError) as error:
            raise RunFilesError(f"{where}.profile: expected [[depth, factor], ...], got {rows!r}") from error
        tidal, gauss_markov = spec.get("tidal"), spec.get("gauss_markov")
        try:
            self.tidal = None if tidal is None else {
                "amplitude": float(tidal.get("amplitude", 0.0)), "period_s": float(tidal.get("period_s", 44712.0)),
                "phase": float(tidal.get("phase", 0.0))}
            self.gauss_markov = None if gauss_markov is None else {
                "sigma": float(gauss_markov.get("sigma", 0.0)), "tau_s": float(gauss_markov.get("tau_s", 60.0)),
                "seed": int(gauss_markov.get("seed", 1))}
        except (AttributeError, TypeError, ValueError) as error:
            raise RunFilesError(f"{where}: tidal and gauss_markov must be maps of numbers ({error})") from error
        self.speed = float(np.linalg.norm(self.velocity))  # at the surface, without the variations
        self.direction = self.velocity / self.speed if self.speed > 0.0 else np.zeros(3)

    @classmethod
    def of_scenario(cls, path):
        """The current of the scenario file at path; None when it has none (or a still one)."""
        try:
            with open(path, encoding="utf-8") as stream:
                doc = yaml.safe_load(stream)
        except (OSError, yaml.YAMLError) as error:
            raise RunFilesError(f"{path}: cannot read the scenario ({error})") from error
        spec = ((doc or {}).get("world") or {}).get("current")
        if spec is None:
            return None
        current = cls(spec)
        return current if current.speed > 0.0 else None

    def factor(self, depth):
        """f(z), the profile factor at depth(s) z."""
        if not len(self.profile):
            return np.ones_like(np.asarray(depth, dtype=float))
        return np.interp(depth, self.profile[:, 0], self.profile[:, 1])  # held beyond the rows

    def tide(self, t):
        """s_tide(t), the tide's speed along the current's direction (m/s)."""
        if self.tidal is None:
            return 0.0
        return self.tidal["amplitude"] * np.sin(2.0 * np.pi * t / self.tidal["period_s"] + self.tidal["phase"])

    def at(self, depth, t=None):
        """The velocity (3,) at a depth; at time t with the tide, the mean one when t is None."""
        variation = 0.0 if t is None else float(self.tide(t))
        return float(self.factor(depth)) * (self.velocity + self.direction * variation)

    def max_speed(self):
        """The largest speed the tide and the profile give (the Gauss-Markov variation left out)."""
        factor = float(self.profile[:, 1].max()) if len(self.profile) else 1.0
        return factor * (self.speed + (self.tidal["amplitude"] if self.tidal else 0.0))

    def as_json(self):
        """The current in the scenario's own terms, for the replay page."""
        return {"velocity": self.velocity.tolist(), "profile": self.profile.tolist(), "tidal": self.tidal,
                "gauss_markov": self.gauss_markov, "max_speed": self.max_speed()}


def _flat(points):
    return np.round(np.asarray(points, dtype=float), DECIMALS).reshape(-1).tolist()


MAX_NET_SHAPES = 200  # the replay keeps at most this many of net.csv's shapes (evenly spread)


def net_shapes(run_dir):
    """net.csv as the replay's net: one topology (strips of wall points down each azimuth, then
    the bottom points from the ring inwards) and every shape's points in that order, or None."""
    shapes = auvplan_run.read_net(run_dir)
    if not shapes:
        return None
    times = sorted(shapes)
    first = shapes[times[0]]
    radius = max(k[2] for k in first)
    azimuths = sorted({k[0] for k in first})
    strips = []
    for a in azimuths:
        wall = sorted((k for k in first if k[0] == a and k[2] == radius), key=lambda k: k[1])
        bottom = sorted((k for k in first if k[0] == a and k[2] < radius), key=lambda k: -k[2])
        strips.append(wall + bottom)
    keys = [k for strip in strips for k in strip]
    if len(times) > MAX_NET_SHAPES:
        times = [times[round(i * (len(times) - 1) / (MAX_NET_SHAPES - 1))] for i in range(MAX_NET_SHAPES)]
    return {
        "strip_lengths": [len(s) for s in strips],
        "wall_points": [sum(1 for k in s if k[2] == radius) for s in strips],
        "t": [round(t, DECIMALS) for t in times],
        "points": [_flat(np.array([shapes[t].get(k, first[k]) for k in keys])) for t in times],
    }


#: How far inside the undeformed net wall the replay draws the coverage patches (m), so that
#: the net's wireframe does not hide them.
COVERAGE_INSET = 0.05


def coverage_patches(run_dir):
    """coverage.csv as the replay's net patches: their centres on the undeformed wall (azimuth
    deg, depth m), when each was first seen (s; None for a patch never seen) and the patch size,
    with "bottom" (bottom_patches) when the run covered the net's bottom too; or None when the
    run did not inspect the net for coverage."""
    coverage = auvplan_run.read_coverage(run_dir)
    if coverage is None or not len(coverage):
        return None
    first_seen = np.round(coverage.first_seen_t, DECIMALS)
    out = {
        "azimuth_deg": np.round(coverage.azimuth, 4).tolist(),
        "depth": np.round(coverage.depth, DECIMALS).tolist(),
        "first_seen_t": [float(t) if np.isfinite(t) else None for t in first_seen],
        "width_deg": round(coverage.width, 6),
        "height_m": round(coverage.height, DECIMALS),
        "inset_m": COVERAGE_INSET,
    }
    bottom = bottom_patches(run_dir)
    if bottom is not None:
        out["bottom"] = bottom
    return out


def bottom_patches(run_dir):
    """coverage_bottom.csv as the replay's bottom patches: their centres on the undeformed bottom
    disk (azimuth deg about the cage axis, radius m; the page draws them inset_m above the cage
    depth), when each was first seen (s; None for a patch never seen) and the typical patch size
    (m: the ring spacing and the median cell width along its ring), or None when the run did not
    cover the net's bottom (no coverage_bottom.csv: the page data is then as without the bottom)."""
    bottom = auvplan_run.read_coverage_bottom(run_dir)
    if bottom is None or not len(bottom):
        return None
    first_seen = np.round(bottom.first_seen_t, DECIMALS)
    along = np.radians(bottom.width) * bottom.radius
    return {
        "azimuth_deg": np.round(bottom.azimuth, 4).tolist(),
        "radius_m": np.round(bottom.radius, DECIMALS).tolist(),
        "first_seen_t": [float(t) if np.isfinite(t) else None for t in first_seen],
        "ring_m": round(bottom.dr, DECIMALS),
        "width_m": round(float(np.median(along)), DECIMALS),
        "inset_m": COVERAGE_INSET,
    }


def replay_data(run):
    """Everything the page draws, as JSON-ready values (NED, metres, seconds)."""
    sc = run.scenario
    vehicles = []
    for v in run.vehicles:
        offsets = [0]
        for path in v.plans.paths:
            offsets.append(offsets[-1] + len(path))
        keep = ("goals_reached", "goals_total", "collided", "min_clearance_m", "path_length_m", "duration_s")
        vehicles.append({
            "name": v.name,
            "colour": v.colour,
            "radius": v.radius,
            "start": None if v.start is None else v.start.tolist(),
            "goals": v.goals.tolist(),
            "t": np.round(v.t, DECIMALS).tolist(),
            "path": _flat(v.path),
            "global_legs": [_flat(points) for _, points in v.global_legs],
            "replans": [{"leg": leg, "t": t, "path": _flat(points)} for leg, _, t, points in v.replans],
            "plan_t": np.round(v.plans.times, DECIMALS).tolist(),
            "plan_offsets": offsets,
            "plans": _flat(np.concatenate(v.plans.paths)) if len(v.plans) else [],
            "summary": {k: v.summary[k] for k in keep if k in v.summary},
        })
    current = Current.of_scenario(sc.path)
    cage = None
    if sc.cage:
        cage = {"center": sc.cage["center"].tolist(), "radius": sc.cage["radius"], "depth": sc.cage["depth"],
                "net_clearance": sc.cage["net_clearance"]}
    return {
        "format": "auvplan-replay/1",
        "scenario": run.name,
        "success": run.success,
        "t_end": round(run.t_end, DECIMALS),
        "bounds": {"min": sc.bounds_min.tolist(), "max": sc.bounds_max.tolist()},
        "cage": cage,
        "net_shapes": net_shapes(run.dir),
        "coverage": coverage_patches(run.dir) if sc.cage else None,
        "spheres": [{"center": c.tolist(), "radius": r} for c, r in sc.spheres],
        "boxes": [{"min": a.tolist(), "max": b.tolist()} for a, b in sc.boxes],
        "moving": [{"radius": m.radius, "motion": m.as_json()} for m in sc.moving],
        "pois": sc.pois.tolist(),
        "pois_observed": sorted(run.pois_observed),
        "poi_observed_time": {str(k): t for k, t in sorted(run.poi_observed_time.items())},
        "observation_distance": sc.observation_distance,
        "current": current.as_json() if current else None,
        "vehicles": vehicles,
    }


def render_html(run, bundle_text):
    """The page's text."""
    with open(TEMPLATE, encoding="utf-8") as stream:
        template = stream.read()
    # Inside <script>: no "</script" may appear; "<" escaped is still the same JSON / JS string.
    data = json.dumps(replay_data(run), separators=(",", ":")).replace("<", "\\u003c")
    script = re.sub(r"</(script)", r"<\\/\1", bundle_text, flags=re.IGNORECASE)
    verdict = "success" if run.success else "FAILED"
    values = {
        "TITLE": html.escape(f"auvplan replay: {run.name}"),
        "HEADING": html.escape(f"{run.name}: {verdict}, {len(run.vehicles)} vehicle(s), "
                               f"{run.t_end:.1f} s simulated"),
        "DATA": data,
        "BUNDLE": script,
    }
    # One pass, so that nothing inserted is substituted again.
    return re.sub(r"@@(TITLE|HEADING|DATA|BUNDLE)@@", lambda m: values[m.group(1)], template)


def write_replay(run, bundle, out_path):
    """Write the replay page of run to out_path; returns out_path."""
    try:
        with open(bundle, encoding="utf-8") as stream:
            bundle_text = stream.read()
    except OSError as error:
        raise RunFilesError(f"replay bundle {bundle}: cannot read ({error.strerror})") from error
    text = render_html(run, bundle_text)
    tmp = out_path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as stream:
        stream.write(text)
    os.replace(tmp, out_path)
    return out_path


def main(argv=None):
    parser = argparse.ArgumentParser(description="Write the 3-D replay page of an auvplan run directory.")
    parser.add_argument("run_dir", help="directory written by `auvplan run ... --out DIR`")
    parser.add_argument("--scenario", help="scenario file (default: RUN_DIR/scenario.yaml)")
    parser.add_argument("--out", help="page to write (default: RUN_DIR/replay.html)")
    parser.add_argument("--bundle", help="the three.js replay bundle (default: see above)")
    args = parser.parse_args(argv)
    try:
        run = auvplan_run.Run(args.run_dir, args.scenario)
        out = write_replay(run, find_bundle(args.bundle), args.out or os.path.join(args.run_dir, "replay.html"))
    except RunFilesError as error:
        sys.stderr.write(f"make_replay.py: {error}\n")
        return 2
    print(f"replay page: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
