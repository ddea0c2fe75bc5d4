#!/usr/bin/env bash
# The behaviour fingerprint of a build: SHA-256 of trajectory.csv, plans.csv and events.jsonl
# of the built-in mission and every shipped scenario under --deterministic. A refactoring that
# keeps behaviour keeps every line (issue 13 kept all 24 from bf50ccf to 0956155).
#
#   scripts/behaviour-hashes.sh [BIN] [OUT]   BIN: the auvplan binary (default build/auvplan),
#                                             OUT: where the runs go (default a temp dir)
# Prints "<sha256>  <scenario>/<file>" per line; compare two builds with diff.
set -uo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BIN=${1:-$ROOT/build/auvplan}
OUT=${2:-$(mktemp -d)}
mkdir -p "$OUT" || exit 2
cd "$ROOT" || exit 2
status=0
for s in default scenarios/*.yaml; do
  name=$(basename "$s" .yaml)
  args=(run --deterministic --quiet --out "$OUT/$name")
  [[ $s != default ]] && args+=("$s")
  "$BIN" "${args[@]}" >/dev/null 2>&1
  rc=$?
  # Exit 1 is a mission that failed (its files are still written); anything else is a problem.
  if [[ $rc -ne 0 && $rc -ne 1 ]]; then
    echo "behaviour-hashes: $name: auvplan exited $rc" >&2
    status=1
  fi
  for f in trajectory.csv plans.csv events.jsonl; do
    if [[ -f $OUT/$name/$f ]]; then
      printf '%s  %s/%s\n' "$(sha256sum "$OUT/$name/$f" | cut -c1-64)" "$name" "$f"
    else
      echo "behaviour-hashes: $name: no $f" >&2
      status=1
    fi
  done
done
exit $status
