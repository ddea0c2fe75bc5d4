#!/usr/bin/env bash
# Submits an auvplan campaign to Slurm: a job array of K shards (scripts/campaign.sbatch) and a
# job that merges them once every shard has run (--dependency=afterok).
#
#   scripts/slurm-campaign.sh --tasks K --out DIR [--auvplan PATH] [SBATCH OPTION...] \
#       -- CAMPAIGN_OPTIONS...
#
#   e.g. scripts/slurm-campaign.sh --tasks 20 --out /shared/camp --auvplan /shared/bin/auvplan \
#            --partition=batch --time=2:00:00 -c 2 -- --count 1000 --seed 100001 --sea
#
# Task T of `--array=0-(K-1)` writes DIR/shards/T (auvplan takes its shard T+1/K from the array
# variables); the merge job writes the campaign into DIR (campaign.csv, results.jsonl,
# summary.json, failures/ ...), its exit status is the campaign's (0: targets met, 1: not).
# Logs: DIR/logs/<job>_<task>.out and DIR/logs/<job>-merge.out. Options before `--` that are
# not this script's go to both sbatch calls (partition, time, account, -c for runs at a time).
# CAMPAIGN_OPTIONS are `auvplan campaign`'s without --out and --shard.
#
# The auvplan binary: --auvplan PATH, else $AUVPLAN, else `auvplan` on PATH; it and DIR must be
# on a file system every node sees. Prints what it submitted on stderr and the merge job's id on
# stdout (for `scontrol show job ID`, or another --dependency). Exit status 2 for bad usage.
set -euo pipefail

usage() {
    echo "usage: $0 --tasks K --out DIR [--auvplan PATH] [SBATCH OPTION...] -- CAMPAIGN_OPTIONS..." >&2
    echo "$0: $1" >&2
    exit 2
}

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tasks=""
dir=""
auvplan=${AUVPLAN:-}
sbatch_options=()
while [ $# -gt 0 ]; do
    case $1 in
    --tasks) [ $# -ge 2 ] || usage "--tasks needs a value"; tasks=$2; shift 2 ;;
    --tasks=*) tasks=${1#--tasks=}; shift ;;
    --out) [ $# -ge 2 ] || usage "--out needs a value"; dir=$2; shift 2 ;;
    --out=*) dir=${1#--out=}; shift ;;
    --auvplan) [ $# -ge 2 ] || usage "--auvplan needs a value"; auvplan=$2; shift 2 ;;
    --auvplan=*) auvplan=${1#--auvplan=}; shift ;;
    --) shift; break ;;
    *) sbatch_options+=("$1"); shift ;;
    esac
done
campaign_options=("$@")

[[ $tasks =~ ^[1-9][0-9]*$ ]] || usage "--tasks must be a positive integer, got \"$tasks\""
[ -n "$dir" ] || usage "--out DIR is required"
[ ${#campaign_options[@]} -gt 0 ] || usage "no campaign options after -- (at least --count N)"
for option in "${campaign_options[@]}"; do
    case $option in
    --out | --out=* | --shard | --shard=*) usage "$option is set by the script (give --out before --)" ;;
    esac
done
if [ -z "$auvplan" ]; then
    auvplan=$(command -v auvplan) || usage "no auvplan on PATH: give --auvplan PATH"
fi
[ -x "$auvplan" ] || usage "--auvplan $auvplan is not an executable"
auvplan=$(cd "$(dirname "$auvplan")" && pwd)/$(basename "$auvplan")
command -v sbatch >/dev/null || usage "no sbatch on PATH (Slurm's client commands)"

mkdir -p "$dir/logs"
dir=$(cd "$dir" && pwd)

array_job=$(AUVPLAN=$auvplan sbatch --parsable "${sbatch_options[@]}" --array="0-$((tasks - 1))" \
    --job-name=auvplan-campaign --output="$dir/logs/%A_%a.out" \
    "$ROOT/scripts/campaign.sbatch" "$dir" "${campaign_options[@]}")
array_job=${array_job%%;*} # "ID;CLUSTER" on a multi-cluster setup
shards=()
for ((t = 0; t < tasks; ++t)); do
    shards+=("$dir/shards/$t")
done
merge_command=$(printf '%q ' "$auvplan" campaign merge "${shards[@]}" --out "$dir")
merge_job=$(sbatch --parsable "${sbatch_options[@]}" --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
    --job-name=auvplan-campaign-merge --output="$dir/logs/$array_job-merge.out" --wrap "$merge_command")
merge_job=${merge_job%%;*}
echo "slurm-campaign: job array $array_job ($tasks tasks: $dir/shards/0 .. $((tasks - 1))), merge job $merge_job after it into $dir" >&2
echo "$merge_job"
