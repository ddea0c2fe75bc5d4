#!/usr/bin/env python3
"""The replay page (RUN_DIR/replay.html) in a real headless browser, Debian's chromium.

A real run of the default mission (net, boxes, spheres, moving obstacles, points of
interest); its page is loaded from a file:// URL at two times through the URL fragment
(#t=30, #t=end): the screenshot must show a drawn canvas (the scene's background and enough
pixels that are not background), and the page's DOM (--dump-dom) must report the objects of
the scenario and the time set, its water current (world.current) among them. Then the same
mission in a current of the test's own (a profile and a tide): the screenshot must show the
current's arrows (pixels of their colour, which the page of the same run without the current
has none of), and the page must report them and the speeds at their depths at the time set,
as make_replay.Current computes them. Last, net-inspection coverage: the page must report the
part of the net covered at the time set (`coverage: 42.1 % (3702 of 8800 patches)`), for the
run's own coverage.csv when it wrote one, and for a copy of the run with a coverage.csv of the
test's own; and no coverage for a run without one. Then that copy with a coverage_bottom.csv of
the test's own (the net's bottom): the coverage line counts wall and bottom patches together,
`coverage_bottom:` the bottom's alone, and the screenshot shows more seen patches than without.

    test_replay_browser.py --source SOURCE_DIR --auvplan BUILD/auvplan --bundle BUNDLE

Exit status: 0 passed; 1 failed; 77 skipped (ctest SKIP_RETURN_CODE) only when chromium is
not installed or cannot start here, with the reason on stdout.
"""

import argparse
import decimal
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
import yaml
from matplotlib import image as mpimg

SKIP = 77
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
                  "--use-angle=swiftshader", "--disable-background-networking", "--disable-component-update",
                  "--disable-sync", "--no-first-run", "--disable-quic", "--disable-extensions",
                  "--hide-scrollbars", "--mute-audio"]
BACKGROUND = np.array([0xee, 0xf3, 0xf7]) / 255.0  # COLOURS.background of tools/replay/src/replay.js
CURRENT_COLOUR = np.array([0x0f, 0x8b, 0x8d]) / 255.0  # COLOURS.current of tools/replay/src/replay.js
PATCH_SEEN_COLOUR = np.array([0x1f, 0xaa, 0x3c]) / 255.0  # COLOURS.patchSeen of tools/replay/src/replay.js
#: The default mission in a current: 0.15 m/s north, 0.1 m/s east at the surface, half at 20 m, a tide.
CURRENT = {"velocity": [0.15, 0.1, 0.0], "profile": [[0, 1.0], [20, 0.5]],
           "tidal": {"amplitude": 0.05, "period_s": 100, "phase": 0.3}}
WINDOW = (1000, 700)
BAR_HEIGHT = 48  # the time bar under the canvas

failures = []


def check(condition, message):
    print(("ok   " if condition else "FAIL ") + message)
    if not condition:
        failures.append(message)
    return condition


def chromium_binary():
    for name in ("chromium", "chromium-browser"):
        found = shutil.which(name)
        if found:
            return found
    return "/usr/bin/chromium" if os.path.exists("/usr/bin/chromium") else None


def chromium(binary, *args, timeout=90):
    profile = tempfile.mkdtemp(prefix="auvplan-chromium-")
    try:
        return subprocess.run([binary, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *args],
                              capture_output=True, text=True, timeout=timeout)
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def skip_unless_chromium_starts(binary, work):
    """Exit 77 when chromium cannot start at all (not when the replay page is broken)."""
    page = os.path.join(work, "hello.html")
    with open(page, "w") as f:
        f.write("<!doctype html><p id=hello>hello</p>")
    try:
        result = chromium(binary, "--dump-dom", "file://" + page, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as error:
        print(f"SKIP: chromium ({binary}) cannot start here: {error}")
        sys.exit(SKIP)
    if "id=\"hello\"" not in result.stdout:
        print(f"SKIP: chromium ({binary}) cannot start here (exit {result.returncode}):\n{result.stderr[-2000:]}")
        sys.exit(SKIP)


def status_of(dom):
    match = re.search(r'<pre id="replay-status">(.*?)</pre>', dom, re.S)
    if not match:
        return {}
    out = {}
    for line in match.group(1).splitlines():
        key, _, value = line.partition(":")
        out[key.strip()] = value.strip()
    return out


def middle_of(pixels):
    """The canvas, less the overlays at its edges (title, legend, status): its middle."""
    h, w = pixels.shape[0] - BAR_HEIGHT, pixels.shape[1]
    return pixels[int(0.15 * h):int(0.85 * h), int(0.3 * w):int(0.7 * w)]


def current_pixels(pixels):
    """Fraction of the canvas's middle in the colour of the current's arrows."""
    return float(np.mean(np.abs(middle_of(pixels) - CURRENT_COLOUR).max(axis=2) < 0.06))


def check_current_status(status, current, when):
    """#replay-status reports the current's arrows and the speeds at their depths at the time shown."""
    if current is None:
        check(status.get("current") == "none", f"{when}: status current: {status.get('current')!r} == 'none'")
        return
    count = re.fullmatch(r"(\d+) arrows", status.get("current", ""))
    check(bool(count) and int(count.group(1)) >= 3, f"{when}: status current: {status.get('current')!r}")
    rows = re.findall(r"([0-9.]+) m/s at ([0-9.]+) m", status.get("current_speed", ""))
    shown = float(status.get("time", "nan /").split("/")[0])
    expect = [(f"{np.linalg.norm(current.at(float(depth), shown)):.3f}", depth) for _, depth in rows]
    check(len(rows) >= 2 and rows == expect,
          f"{when}: the speeds at the arrows' depths (tide at t, profile): {rows} == {expect}")


def coverage_text(first_seen, shown):
    """What #replay-status says of coverage at time shown: as the page's toFixed(1) rounds."""
    total = len(first_seen)
    seen = sum(1 for t in first_seen if not math.isnan(t) and t <= shown + 1e-9)
    percent = decimal.Decimal(100 * seen / total if total else 0.0).quantize(decimal.Decimal("0.1"),
                                                                              decimal.ROUND_HALF_UP)
    return f"{percent} % ({seen} of {total} patches)"


def check_coverage_status(status, run_dir, auvplan_run, when):
    """#replay-status reports the part of the net covered at the time shown, only for a coverage run:
    the wall's patches and (with coverage_bottom.csv) the bottom's together, and the bottom alone."""
    coverage = auvplan_run.read_coverage(run_dir)
    if coverage is None:
        check("coverage" not in status, f"{when}: no coverage.csv, no coverage in the status: "
                                         f"{status.get('coverage')!r}")
        return
    shown = float(status.get("time", "nan /").split("/")[0])
    bottom = auvplan_run.read_coverage_bottom(run_dir)
    bottom_seen = [] if bottom is None else list(bottom.first_seen_t)
    expect = coverage_text(list(coverage.first_seen_t) + bottom_seen, shown)
    check(status.get("coverage") == expect, f"{when}: status coverage: {status.get('coverage')!r} == {expect!r}")
    if bottom is None:
        check("coverage_bottom" not in status, f"{when}: no coverage_bottom.csv, no coverage_bottom in the status: "
                                                f"{status.get('coverage_bottom')!r}")
    else:
        expect = coverage_text(bottom_seen, shown)
        check(status.get("coverage_bottom") == expect,
              f"{when}: status coverage_bottom: {status.get('coverage_bottom')!r} == {expect!r}")


def patch_pixels(pixels):
    """Fraction of the canvas's middle in the colour of the patches seen."""
    return float(np.mean(np.abs(middle_of(pixels) - PATCH_SEEN_COLOUR).max(axis=2) < 0.06))


def write_bottom(run_dir, cage, t_end):
    """A coverage_bottom.csv of the test's own for the cage: rings 0.5 m apart, cells about 0.5 m
    wide, seen as the azimuth grows over the run, the inner metre and one ring in four never seen."""
    rings = int(round(cage["radius"] / 0.5))
    with open(os.path.join(run_dir, "coverage_bottom.csv"), "w") as f:
        f.write("azimuth_deg,radius_m,first_seen_t,best_standoff_m,best_incidence_deg,reason\n")
        for j in range(rings):
            r = (j + 0.5) * 0.5
            cells = max(1, int(round(2 * math.pi * r / 0.5)))
            for k in range(cells):
                a = (k + 0.5) * 360.0 / cells
                if r < 1.0 or j % 4 == 3:
                    f.write(f"{a:.4f},{r:.4f},nan,nan,nan,{'fish' if r < 1.0 else 'not_viewed'}\n")
                else:
                    f.write(f"{a:.4f},{r:.4f},{t_end * (k + 0.5) / cells:.3f},1.500,10.00,\n")


def check_coverage(binary, work, run_dir, args, make_replay, auvplan_run):
    """A copy of the run with a coverage.csv of the test's own (1 m patches, a third never seen):
    the page reports how many patches are seen by the time set."""
    copy = os.path.join(work, "coverage-run")
    shutil.copytree(run_dir, copy)
    run = auvplan_run.Run(copy)
    cage = run.scenario.cage
    if not check(cage is not None, "the default mission has a cage (for the coverage check)"):
        return
    columns = max(3, int(round(2 * math.pi * cage["radius"])))
    rows = max(1, int(round(cage["depth"])))
    with open(os.path.join(copy, "coverage.csv"), "w") as f:
        f.write("azimuth_deg,depth,first_seen_t,best_standoff_m,best_incidence_deg\n")
        for i in range(columns):
            for j in range(rows):
                a, d = (i + 0.5) * 360.0 / columns, (j + 0.5) * cage["depth"] / rows
                if (i + j) % 3 == 0:
                    f.write(f"{a:.4f},{d:.4f},nan,nan,nan\n")
                else:
                    f.write(f"{a:.4f},{d:.4f},{run.t_end * (i + 0.5) / columns:.3f},1.500,10.00\n")
    if os.path.exists(os.path.join(copy, "coverage_gaps.csv")):  # the run's own: not of these patches
        os.remove(os.path.join(copy, "coverage_gaps.csv"))
    page = make_replay.write_replay(auvplan_run.Run(copy), args.bundle, os.path.join(copy, "replay.html"))
    t = round(0.4 * run.t_end, 1)
    dump = chromium(binary, f"--window-size={WINDOW[0]},{WINDOW[1]}", "--dump-dom",
                    "file://" + os.path.abspath(page) + f"#t={t}")
    status = status_of(dump.stdout)
    check(bool(re.fullmatch(r"[0-9.]+ % \(\d+ of \d+ patches\)", status.get("coverage", ""))),
          f"coverage run, t={t}: the status has coverage: {status.get('coverage')!r}")
    check_coverage_status(status, copy, auvplan_run, f"coverage run, t={t}")
    wall_only = os.path.join(work, "wall_only.png")
    chromium(binary, f"--window-size={WINDOW[0]},{WINDOW[1]}", f"--screenshot={wall_only}",
             "file://" + os.path.abspath(page) + "#t=end")

    # The net's bottom too (coverage_bottom.csv): a second set of patches just above the bottom,
    # counted with the wall's in the coverage line, alone in coverage_bottom.
    write_bottom(copy, cage, run.t_end)
    page = make_replay.write_replay(auvplan_run.Run(copy), args.bundle, os.path.join(copy, "replay.html"))
    for when in (t, run.t_end):
        dump = chromium(binary, f"--window-size={WINDOW[0]},{WINDOW[1]}", "--dump-dom",
                        "file://" + os.path.abspath(page) + f"#t={when}")
        status = status_of(dump.stdout)
        check(bool(re.fullmatch(r"[0-9.]+ % \(\d+ of \d+ patches\)", status.get("coverage_bottom", ""))),
              f"coverage run with the bottom, t={when}: the status has coverage_bottom: "
              f"{status.get('coverage_bottom')!r}")
        check_coverage_status(status, copy, auvplan_run, f"coverage run with the bottom, t={when}")
    with_bottom = os.path.join(work, "with_bottom.png")
    chromium(binary, f"--window-size={WINDOW[0]},{WINDOW[1]}", f"--screenshot={with_bottom}",
             "file://" + os.path.abspath(page) + "#t=end")
    if check(os.path.isfile(wall_only) and os.path.isfile(with_bottom), "chromium wrote the coverage screenshots"):
        before, after = (patch_pixels(mpimg.imread(p)[..., :3]) for p in (wall_only, with_bottom))
        check(after > before + 0.005, f"the bottom's patches are drawn: {after:.2%} of the middle in the seen "
                                      f"patches' colour (the wall's alone: {before:.2%})")


def check_current(binary, work, args, make_replay, auvplan_run):
    """The default mission in CURRENT: arrows drawn, their speeds reported at the time set."""
    with open(os.path.join(args.source, "scenarios", "default_inspection.yaml")) as f:
        doc = yaml.safe_load(f)
    doc["world"]["current"] = CURRENT
    scenario = os.path.join(work, "current.yaml")
    with open(scenario, "w") as f:
        yaml.safe_dump(doc, f, sort_keys=False)
    del doc["world"]["current"]
    still_water = os.path.join(work, "still_water.yaml")
    with open(still_water, "w") as f:
        yaml.safe_dump(doc, f, sort_keys=False)
    run_dir = os.path.join(work, "current-run")
    result = subprocess.run([args.auvplan, "run", scenario, "--out", run_dir, "--quiet"], capture_output=True,
                            text=True, timeout=300)
    if not check(result.returncode == 0, f"auvplan run default_inspection in a current (exit {result.returncode})"):
        print(result.stdout, result.stderr)
        return
    run = auvplan_run.Run(run_dir)
    current = make_replay.Current.of_scenario(run.scenario.path)
    page = make_replay.write_replay(run, args.bundle, os.path.join(run_dir, "replay.html"))
    url = "file://" + os.path.abspath(page)
    # The same run, its page written from the scenario without the current: the same scene, no arrows.
    still_page = make_replay.write_replay(auvplan_run.Run(run_dir, still_water), args.bundle,
                                          os.path.join(run_dir, "still_water.html"))

    fractions = []
    for name, target in (("current", page), ("still_water", still_page)):
        screenshot = os.path.join(work, f"{name}.png")
        chromium(binary, f"--window-size={WINDOW[0]},{WINDOW[1]}", f"--screenshot={screenshot}",
                 "file://" + os.path.abspath(target) + "#t=30")
        if not check(os.path.isfile(screenshot), f"chromium wrote a screenshot of {os.path.basename(target)}"):
            return
        fractions.append(current_pixels(mpimg.imread(screenshot)[..., :3]))
    check(fractions[0] > 0.002 and fractions[1] < 0.0005,
          f"the current's arrows are drawn: {fractions[0]:.2%} of the middle in their colour "
          f"(the same run without the current: {fractions[1]:.2%})")

    for t in (30.0, run.t_end):
        dump = chromium(binary, f"--window-size={WINDOW[0]},{WINDOW[1]}", "--dump-dom", url + f"#t={t}")
        check_current_status(status_of(dump.stdout), current, f"in a current, t={t}")
        legend = re.search(r'<div id="replay-current"[^>]*>(.*?)</div>', dump.stdout, re.S)
        check(bool(legend) and "current" in legend.group(1) and "tide +-0.05 m/s" in legend.group(1),
              f"t={t}: the legend says what the arrows show: {legend.group(1) if legend else None!r}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--source", required=True)
    parser.add_argument("--auvplan", required=True)
    parser.add_argument("--bundle", required=True)
    args = parser.parse_args()
    sys.path.insert(0, os.path.join(args.source, "tools"))
    import auvplan_run
    import make_replay

    binary = chromium_binary()
    if not binary:
        print("SKIP: chromium is not installed (scripts/install-deps.sh installs Debian's chromium)")
        return SKIP
    if not os.path.isfile(args.bundle):
        print(f"FAIL the replay bundle {args.bundle} was not built (the auvplan_replay_bundle target fetches "
              "three.js with npm; see the build's warnings)")
        return 1

    started = time.monotonic()
    work = tempfile.mkdtemp(prefix="auvplan-replay-test-")
    try:
        run_dir = os.path.join(work, "run")
        result = subprocess.run([args.auvplan, "run", os.path.join(args.source, "scenarios", "default_inspection.yaml"),
                                 "--out", run_dir, "--quiet"], capture_output=True, text=True, timeout=300)
        if not check(result.returncode == 0, f"auvplan run default_inspection (exit {result.returncode})"):
            print(result.stdout, result.stderr)
            return 1
        run = auvplan_run.Run(run_dir)
        page = make_replay.write_replay(run, args.bundle, os.path.join(run_dir, "replay.html"))
        url = "file://" + os.path.abspath(page)
        print(f"page: {page} ({os.path.getsize(page)} bytes)")

        screenshot = os.path.join(work, "replay.png")
        shot = chromium(binary, f"--window-size={WINDOW[0]},{WINDOW[1]}", f"--screenshot={screenshot}", url + "#t=30")
        if not os.path.isfile(screenshot):
            skip_unless_chromium_starts(binary, work)
            check(False, f"chromium wrote a screenshot (exit {shot.returncode}): {shot.stderr[-1500:]}")
            return 1
        pixels = mpimg.imread(screenshot)[..., :3]
        check(pixels.shape[:2] == (WINDOW[1], WINDOW[0]), f"screenshot is {WINDOW[0]}x{WINDOW[1]}: {pixels.shape}")
        middle = middle_of(pixels)
        # Objects (vehicles, obstacles, net, paths) differ from the background by more than the
        # faint water surface does (0.05..0.1); a page whose WebGL failed is white or background.
        distance = np.abs(middle - BACKGROUND).max(axis=2)
        white = np.abs(middle - 1.0).max(axis=2) < 0.02
        cleared = float(np.mean((distance < 0.1) & ~white))
        drawn = float(np.mean(distance > 0.1))
        check(cleared > 0.2, f"the canvas is cleared to the scene background ({cleared:.1%} of the middle)")
        check(drawn > 0.01, f"the scene is drawn: {drawn:.1%} of the middle is objects, not background")

        dump = chromium(binary, f"--window-size={WINDOW[0]},{WINDOW[1]}", "--dump-dom", url + "#t=end")
        status = status_of(dump.stdout)
        if not status:
            skip_unless_chromium_starts(binary, work)
        check(bool(status), "the page writes #replay-status")
        sc = run.scenario
        expect = {
            "scenario": run.name,
            "vehicles": str(len(run.vehicles)),
            "static_obstacles": f"{len(sc.spheres) + len(sc.boxes)} (spheres {len(sc.spheres)}, boxes {len(sc.boxes)})",
            "moving_obstacles": str(len(sc.moving)),
            "points_of_interest": f"{len(sc.pois)} (observed by now {len(run.pois_observed)})",
            "net": "yes" if sc.cage else "no",
            "global_paths": str(sum(len(v.global_legs) for v in run.vehicles)),
            "time": f"{run.t_end:.2f} / {run.t_end:.2f}",
            "webgl": "ok",
        }
        for key, value in expect.items():
            check(status.get(key) == value, f"status {key}: {status.get(key)!r} == {value!r}")
        last_cycles = " ".join(f"{v.name}={len(v.plans) - 1}" for v in run.vehicles)
        check(status.get("plan_cycle") == last_cycles,
              f"at the end the plan is the last cycle's: {status.get('plan_cycle')!r} == {last_cycles!r}")
        canvas = status.get("canvas", "0x0").split("x")
        check(int(canvas[0]) > 0 and int(canvas[1]) > 0, f"canvas has a size: {status.get('canvas')}")
        check_current_status(status, make_replay.Current.of_scenario(sc.path), "the default mission at the end")
        check_coverage_status(status, run_dir, auvplan_run, "the default mission at the end")

        check_coverage(binary, work, run_dir, args, make_replay, auvplan_run)

        check_current(binary, work, args, make_replay, auvplan_run)
        print(f"{time.monotonic() - started:.1f} s")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
