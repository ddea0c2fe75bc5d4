#!/usr/bin/env python3
"""Whether two campaign directories hold the same campaign (tests/slurm/slurm_campaign_test.sh).

    compare_campaigns.py LOCAL MERGED

"The same" is every file of the campaign's outcome, exactly, except what says how and when it
ran:

- summary.json: equal but for "date", "host", "command", "shards", "jobs" (how it was run) and
  "wall_time_s", "run_wall_time_s" (wall-clock times); the directory's own path in the
  replay commands of "failures" is replaced by DIR on both sides.
- results.jsonl: the same rows (by index), each equal but for "wall_time_s".
- campaign.csv: the same header and lines but for the wall_time_s column.
- scenarios/*.yaml and failures/*.yaml: the same files, byte for byte; failures/replay.sh the
  same with the directory replaced by DIR.

Prints every difference; exit status 0 when there is none, 1 when there is, 2 for bad usage.
"""

import csv
import io
import json
import sys
from pathlib import Path

HOW_AND_WHEN = {"date", "host", "command", "shards", "jobs", "wall_time_s", "run_wall_time_s"}


def summary_of(directory):
    summary = json.loads((directory / "summary.json").read_text())
    for key in HOW_AND_WHEN:
        summary.pop(key, None)
    for failure in summary.get("failures", []):
        failure["replay"] = failure["replay"].replace(str(directory), "DIR")
    return summary


def rows_of(directory):
    rows = {}
    for line in (directory / "results.jsonl").read_text().splitlines():
        if line.strip():
            row = json.loads(line)
            row.pop("wall_time_s")
            rows[row["index"]] = row
    return rows


def csv_of(directory):
    table = list(csv.reader(io.StringIO((directory / "campaign.csv").read_text())))
    column = table[0].index("wall_time_s")
    return [line[:column] + line[column + 1:] for line in table]


def files_of(directory, pattern):
    return {p.relative_to(directory).as_posix(): p.read_bytes() for p in sorted(directory.glob(pattern))}


def differences(local, merged):
    found = []

    def same(what, a, b):
        if a != b:
            found.append(f"{what}: {local} has {a!r}, {merged} has {b!r}")

    a, b = summary_of(local), summary_of(merged)
    for key in sorted(set(a) | set(b)):
        same(f"summary.json {key}", a.get(key), b.get(key))
    a, b = rows_of(local), rows_of(merged)
    same("results.jsonl indices", sorted(a), sorted(b))
    for index in sorted(set(a) & set(b)):
        same(f"results.jsonl row {index}", a[index], b[index])
    same("campaign.csv without wall_time_s", csv_of(local), csv_of(merged))
    for pattern in ("scenarios/*.yaml", "failures/*.yaml"):
        a, b = files_of(local, pattern), files_of(merged, pattern)
        same(f"{pattern} files", sorted(a), sorted(b))
        for name in sorted(set(a) & set(b)):
            if a[name] != b[name]:
                found.append(f"{name} differs")
    a = (local / "failures" / "replay.sh").read_text().replace(str(local), "DIR")
    b = (merged / "failures" / "replay.sh").read_text().replace(str(merged), "DIR")
    same("failures/replay.sh", a, b)
    return found


def main():
    if len(sys.argv) != 3:
        print("usage: compare_campaigns.py LOCAL MERGED", file=sys.stderr)
        return 2
    local, merged = Path(sys.argv[1]), Path(sys.argv[2])
    found = differences(local, merged)
    for line in found:
        print(line)
    if not found:
        summary = json.loads((merged / "summary.json").read_text())
        print(f"compare_campaigns: {local} and {merged} are the same campaign ({summary['count']} scenarios, "
              f"{summary['goals_reached']} of {summary['goals_total']} goals), but for their wall times and how they ran")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
