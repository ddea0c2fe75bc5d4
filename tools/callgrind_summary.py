#!/usr/bin/env python3
"""Where the instructions of an `auvplan run` go, from a callgrind profile: a Markdown table.

    callgrind_summary.py CALLGRIND.OUT SUMMARY.json

CALLGRIND.OUT is `valgrind --tool=callgrind` of one `auvplan run`; SUMMARY.json is the
summary.json that run wrote (its solver calls and iterations give the per-solve figures).
Reads `callgrind_annotate` (valgrind's) output; prints Markdown on stdout. Instruction counts
(Ir) do not depend on the machine's load: the same binary and input give the same counts.

Exit status: 0 printed; 2 a file is missing or callgrind_annotate failed.
"""

import json
import re
import subprocess
import sys

# (label, regular expression on the annotated function name, how): "incl" takes the
# inclusive count of the first function matching; "self" sums the self counts of every
# function matching.
ROWS = [
    ("whole run", None, "total"),
    ("global planning (OMPL RRT*, `OmplPlanner::plan`)", r"auvplan::global::OmplPlanner::plan\(", "incl"),
    ("local planning (`NmpcPlanner::plan`)", r"auvplan::local::NmpcPlanner::plan\(", "incl"),
    ("  Ipopt (`IpoptSolver::solve`, all of it)", r"auvplan::local::IpoptSolver::solve\(", "incl"),
    ("    Ipopt set-up per solve (`IpoptAlgorithm::InitializeImpl`)", r"Ipopt::IpoptAlgorithm::InitializeImpl\(", "incl"),
    ("    MUMPS (`dmumps_c`, all of it)", r"dmumps_c \[", "incl"),
    ("      MUMPS bookkeeping (`dmumps_compute_memory_save`)", r"dmumps_compute_memory_save \[", "incl"),
    ("      MUMPS numerical factorisation (`dmumps_fac_driver`)", r"dmumps_fac_driver_ \[", "incl"),
    ("      MUMPS triangular solves (`dmumps_solve_driver`)", r"dmumps_solve_driver_ \[", "incl"),
    ("      MUMPS analysis and ordering (`dmumps_ana_driver`)", r"dmumps_ana_driver_ \[", "incl"),
    ("      Fortran string compares inside MUMPS (`_gfortran_compare_string`, self)",
     r"_gfortran_compare_string \[", "self"),
    ("    BLAS (libblas, self)", r"\[.*libblas", "self"),
    ("  auvplan's NLP evaluations (`NmpcTnlp::eval_*`)", r"NmpcTnlp::eval_", "incl-sum"),
    ("malloc and free (self, whole run)", r"malloc/malloc\.c:", "self"),
]

LINE = re.compile(r"^\s*([\d,]+)\s+\([\s\d.]+%\)\s+(.*)$")


def annotate(path, inclusive):
    args = ["callgrind_annotate", "--threshold=100", f"--inclusive={'yes' if inclusive else 'no'}", path]
    out = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    rows = []
    total = None
    for line in out.splitlines():
        m = LINE.match(line)
        if not m:
            continue
        count = int(m.group(1).replace(",", ""))
        name = m.group(2)
        if name.startswith("PROGRAM TOTALS"):
            total = count
            continue
        rows.append((count, name))
    return total, rows


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    try:
        total, inclusive = annotate(argv[1], True)
        _, self_rows = annotate(argv[1], False)
        with open(argv[2], encoding="utf-8") as f:
            summary = json.load(f)
    except (OSError, subprocess.CalledProcessError, json.JSONDecodeError) as error:
        sys.stderr.write(f"callgrind_summary.py: {error}\n")
        return 2
    solves = sum(v.get("solver_calls", 0) for v in summary.get("vehicles", []))
    iterations = sum(v.get("solver_iterations", 0) for v in summary.get("vehicles", []))
    cycles = sum(v.get("cycles", 0) for v in summary.get("vehicles", []))
    print(f"`{summary.get('scenario', '?')}`: {cycles} cycles, {solves} Ipopt solves, {iterations} Ipopt iterations; "
          f"{total:,} instructions in all.\n")
    print("| part | instructions | share of the run | per Ipopt solve |")
    print("|---|---|---|---|")
    for label, pattern, how in ROWS:
        if how == "total":
            count = total
        elif how == "incl":
            count = next((c for c, name in inclusive if re.search(pattern, name)), 0)
        elif how == "incl-sum":
            count = sum(c for c, name in inclusive if re.search(pattern, name))
        else:
            count = sum(c for c, name in self_rows if re.search(pattern, name))
        share = 100.0 * count / total if total else 0.0
        depth = (len(label) - len(label.lstrip())) // 2
        per = f"{count / solves:,.0f}" if solves and depth >= 1 else "-"
        print(f"| {'&nbsp;&nbsp;' * depth}{label.strip()} | {count:,} | {share:.1f} % | {per} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
