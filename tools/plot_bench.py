#!/usr/bin/env python3
"""The thesis's Figure 19 from `auvplan bench nmpc --json FILE`: planning time against the
horizon length N, one curve per number of obstacles (0, 1, 4, 9), auvplan and the seed's
formulation side by side; and the solver iterations.

    plot_bench.py BENCH.json [--out DIR] [--formats png,svg] [--dpi 100] [--scale auto|linear|log]

BENCH.json is a list of rows (or {"rows": [...]}) with at least
{"formulation": "auvplan" | "seed", "N": int, "obstacles": int, "p50_ms": float,
 "p95_ms": float, "iterations": float}, and "options" ("auvplan" | "default": the solver
option set of the row), "solver" ("fast" | "ipopt" | "slsqp") and "model" ("kinematic" |
"dynamic"); other keys are ignored. The dynamic formulation's rows are not drawn (Figure 19 is
the thesis's kinematic NLP); auvplan's rows are one curve per solver. Only the rows of one option set are drawn
(--options, default auvplan: both formulations on the same solver options, like-for-like);
rows without "options" are drawn whatever --options says. Writes
DIR/planning_time_vs_horizon.{png,svg} (DIR: the JSON file's folder by default). The time
axis is linear as in the thesis unless the p50 times span more than two decades (auto).

Exit status: 0 written; 2 invalid input; 3 a Python module is missing.
"""

import argparse
import json
import os
import sys

try:
    import numpy as np  # noqa: F401  (matplotlib needs it; checked here to report it clearly)
    import matplotlib
except ImportError as _error:
    sys.stderr.write(f"plot_bench.py: {_error}; install python3-numpy and python3-matplotlib "
                     "(scripts/install-deps.sh)\n")
    sys.exit(3)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REQUIRED = {"formulation": str, "N": int, "obstacles": int, "p50_ms": float, "p95_ms": float, "iterations": float}
STEM = "planning_time_vs_horizon"
FORMULATION_STYLE = {"auvplan": {"ls": "-", "marker": "o"}, "auvplan (fast)": {"ls": "-", "marker": "o"},
                     "auvplan (ipopt)": {"ls": "-.", "marker": "D"}, "seed": {"ls": "--", "marker": "s"}}


class BenchFileError(Exception):
    """The JSON file does not hold rows of the expected format."""


def load_rows(path):
    """The rows of a bench JSON file, checked."""
    try:
        with open(path, encoding="utf-8") as stream:
            doc = json.load(stream)
    except OSError as error:
        raise BenchFileError(f"{path}: cannot read ({error.strerror})") from error
    except json.JSONDecodeError as error:
        raise BenchFileError(f"{path}: not valid JSON ({error})") from error
    rows = doc.get("rows") if isinstance(doc, dict) else doc
    if not isinstance(rows, list) or not rows:
        raise BenchFileError(f"{path}: expected a non-empty list of rows (or {{\"rows\": [...]}})")
    out = []
    for k, row in enumerate(rows):
        if not isinstance(row, dict):
            raise BenchFileError(f"{path}: row {k}: expected an object, got {type(row).__name__}")
        missing = [key for key in REQUIRED if key not in row]
        if missing:
            raise BenchFileError(f"{path}: row {k}: missing {', '.join(missing)}")
        try:
            checked = {key: kind(row[key]) for key, kind in REQUIRED.items()}
            checked["options"] = str(row["options"]) if "options" in row else None
            if str(row.get("model", "kinematic")) != "kinematic":
                continue
            solver = row.get("solver")
            checked["series"] = (f"{checked['formulation']} ({solver})"
                                 if solver is not None and checked["formulation"] == "auvplan" else checked["formulation"])
            out.append(checked)
        except (TypeError, ValueError) as error:
            raise BenchFileError(f"{path}: row {k}: {error}") from error
    return out


def use_log_scale(rows, scale="auto"):
    """Whether the time axis is logarithmic: auto when the p50 times span more than 100x."""
    if scale != "auto":
        return scale == "log"
    positive = [r["p50_ms"] for r in rows if r["p50_ms"] > 0]
    return bool(positive) and max(positive) > 100 * min(positive)


def select_options(rows, options):
    """The rows of one solver option set ("all": every row); rows that name none are kept."""
    if options == "all":
        return rows
    return [r for r in rows if r["options"] in (None, options)]


def figure(rows, log=False, options="auvplan"):
    """Planning time (p50 line, p50..p95 band) and iterations against N."""
    fig, (ax_time, ax_iter) = plt.subplots(1, 2, figsize=(12, 4.6), layout="constrained")
    counts = sorted({r["obstacles"] for r in rows})
    colours = {n: plt.get_cmap("viridis")(i / max(len(counts) - 1, 1) * 0.85) for i, n in enumerate(counts)}
    formulations = sorted({r["series"] for r in rows}, key=lambda f: (not f.startswith("auvplan"), f))
    for formulation in formulations:
        style = FORMULATION_STYLE.get(formulation, {"ls": ":", "marker": "^"})
        for n in counts:
            sel = sorted((r for r in rows if r["series"] == formulation and r["obstacles"] == n),
                         key=lambda r: r["N"])
            if not sel:
                continue
            label = f"{formulation}, {n} obstacle{'s' if n != 1 else ''}"
            for opts in sorted({str(r["options"]) for r in sel}):
                line = [r for r in sel if str(r["options"]) == opts]
                horizon = [r["N"] for r in line]
                p50 = [r["p50_ms"] for r in line]
                p95 = [r["p95_ms"] for r in line]
                named = label if options != "all" or opts == "None" else f"{label} ({opts} options)"
                ax_time.plot(horizon, p50, color=colours[n], label=named, **style)
                ax_time.fill_between(horizon, p50, p95, color=colours[n], alpha=0.12, lw=0)
                ax_iter.plot(horizon, [r["iterations"] for r in line], color=colours[n], label=named, **style)
    ax_time.set_xlabel("horizon length N (states)")
    ax_time.set_ylabel("planning time per cycle [ms] (line: p50, band: to p95)")
    which = {"auvplan": "both on auvplan's solver options", "default": "both on Ipopt's default options",
             "all": "every option set"}.get(options, f"{options} options")
    ax_time.set_title(f"Planning time against horizon length (thesis Figure 19), {which}", fontsize=10)
    ax_iter.set_xlabel("horizon length N (states)")
    ax_iter.set_ylabel("solver iterations per cycle (mean)")
    ax_iter.set_title("Solver iterations", fontsize=10)
    for ax in (ax_time, ax_iter):
        ax.grid(True, which="both", lw=0.3, alpha=0.6)
    if log:
        ax_time.set_yscale("log")
    else:
        ax_time.set_ylim(bottom=0)
    ax_iter.set_ylim(bottom=0)
    ax_time.legend(fontsize=8, ncol=2 if len(formulations) > 1 else 1)
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description="Figure 19 from `auvplan bench nmpc --json FILE`.")
    parser.add_argument("bench_json")
    parser.add_argument("--out", help="output folder (default: the JSON file's folder)")
    parser.add_argument("--formats", default="png,svg")
    parser.add_argument("--dpi", type=float, default=100.0)
    parser.add_argument("--scale", choices=("auto", "linear", "log"), default="auto", help="time axis (default: auto)")
    parser.add_argument("--options", choices=("auvplan", "default", "all"), default="auvplan",
                        help="the solver option set drawn (default: auvplan, like-for-like)")
    args = parser.parse_args(argv)
    try:
        rows = load_rows(args.bench_json)
    except BenchFileError as error:
        sys.stderr.write(f"plot_bench.py: {error}\n")
        return 2
    out_dir = args.out or os.path.dirname(os.path.abspath(args.bench_json))
    os.makedirs(out_dir, exist_ok=True)
    rows = select_options(rows, args.options)
    if not rows:
        sys.stderr.write(f"plot_bench.py: {args.bench_json}: no row ran on the {args.options} options\n")
        return 2
    fig = figure(rows, use_log_scale(rows, args.scale), args.options)
    written = []
    for fmt in [f.strip() for f in args.formats.split(",") if f.strip()]:
        path = os.path.join(out_dir, f"{STEM}.{fmt}")
        fig.savefig(path, dpi=args.dpi, metadata={"Date": None} if fmt == "svg" else None)
        written.append(path)
    plt.close(fig)
    print("figure: " + ", ".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
