#!/bin/bash
# One shard of an auvplan campaign per task of a Slurm job array.
#
#   sbatch --array=0-$((K - 1)) scripts/campaign.sbatch DIR CAMPAIGN_OPTIONS...
#
# Task T runs `auvplan campaign CAMPAIGN_OPTIONS --out DIR/shards/T`; auvplan takes its shard
# I/K from SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT (any range
# works: --array=0-3, 1-4 or 0-6:2 are the shards 1/4 .. 4/4; a list such as 1,3,7 is refused).
# CAMPAIGN_OPTIONS are those of `auvplan campaign` (--count N --seed S ...) without --out and
# --shard; without --jobs, a task runs SLURM_CPUS_PER_TASK runs at a time (sbatch -c), else 1.
# Then `auvplan campaign merge DIR/shards/* --out DIR` combines the shards;
# scripts/slurm-campaign.sh submits both, the merge as a job that depends on the array.
#
# The auvplan binary: $AUVPLAN, else `auvplan` on PATH (of the nodes). DIR must be on a file
# system every node sees. Exit status: 0 when the shard ran (its targets met or not: that is the
# merged summary's verdict, and the merge must still run), auvplan's status (2: invalid options)
# otherwise, so `--dependency=afterok` holds the merge back only when a shard did not run.
#SBATCH --job-name=auvplan-campaign
#SBATCH --ntasks=1
set -euo pipefail

if [ $# -lt 1 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
    echo "usage: sbatch --array=0-\$((K - 1)) $0 DIR CAMPAIGN_OPTIONS... (a Slurm job array)" >&2
    exit 2
fi
dir=$1
shift
for option in "$@"; do
    case $option in
    --out | --out=* | --shard | --shard=*)
        echo "campaign.sbatch: $option is set by the script (DIR/shards/TASK and the task's shard)" >&2
        exit 2
        ;;
    esac
done
jobs_option=()
case " $* " in
*" --jobs "* | *" --jobs="*) ;;
*) jobs_option=(--jobs "${SLURM_CPUS_PER_TASK:-1}") ;;
esac

auvplan=${AUVPLAN:-auvplan}
out="$dir/shards/$SLURM_ARRAY_TASK_ID"
echo "campaign.sbatch: job ${SLURM_ARRAY_JOB_ID:-?} task $SLURM_ARRAY_TASK_ID on $(hostname -s): $auvplan campaign $* ${jobs_option[*]} --out $out"
mkdir -p "$dir/shards"
status=0
"$auvplan" campaign "$@" "${jobs_option[@]}" --out "$out" || status=$?
if [ "$status" -eq 1 ]; then
    echo "campaign.sbatch: the shard ran; its targets are not met (the merged summary says for the campaign)"
    status=0
fi
exit "$status"
