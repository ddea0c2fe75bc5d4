#!/usr/bin/env bash
# A campaign on a real single-node Slurm equals the same campaign run locally (issue 19).
#
#   tests/slurm/slurm_campaign_test.sh AUVPLAN [SOURCE_DIR]      (ctest: Slurm.CampaignJobArray)
#
# Starts munged, slurmctld and slurmd (Debian's munge and slurm-wlm 22.05) on this machine,
# configured in a temporary directory (own munge key and socket, slurm.conf with free ports,
# state, spool, logs and pid files there; SlurmUser and SlurmdUser the user running it: root
# in CI, but an ordinary user works too), waits for the node to be idle,
# submits `--count 8 --seed 4100` as a job array of 4 shards and a dependent merge through
# scripts/slurm-campaign.sh, runs the same campaign locally meanwhile (`auvplan campaign
# --count 8 --seed 4100 --jobs 2`), waits for the merge and compares the two directories with
# tests/slurm/compare_campaigns.py: everything equal but the wall times and how it ran (date,
# host, command, shards, jobs). It also checks that task T ran shard T+1/4 from the array
# variables and that the merged summary lists the shards 1/4 .. 4/4.
#
# It stops everything it started, also on failure or interrupt: the jobs (scancel), then every
# process whose environment has AUVPLAN_SLURM_TEST=<its directory> (the daemons, the job steps,
# the jobs' and the local campaign's runs), TERM then KILL; then removes the directory (kept with
# AUVPLAN_SLURM_TEST_KEEP=1). Its own deadline (AUVPLAN_SLURM_TEST_DEADLINE, 240 s for the
# jobs) is below ctest's TIMEOUT so that it can clean up.
#
# Exit status: 0 passed, 1 failed, 77 skipped. When Slurm or munge cannot start (not installed,
# a daemon dies, the node never becomes idle) it fails when run as root or with CI set; only
# otherwise (a user without root, outside CI) does it skip, saying why.
# shellcheck disable=SC2317 # cleanup() and our_processes() run from the EXIT trap
set -euo pipefail

auvplan=${1:?usage: $0 AUVPLAN [SOURCE_DIR]}
source_dir=${2:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}
auvplan=$(cd "$(dirname "$auvplan")" && pwd)/$(basename "$auvplan")
count=8
seed=4100
tasks=4
deadline=${AUVPLAN_SLURM_TEST_DEADLINE:-240}
started=$(date +%s)

say() { echo "slurm_campaign_test: $*"; }
fail() {
    say "FAILED: $*"
    exit 1
}
elapsed() { echo $(($(date +%s) - started)); }

dir=""
local_pid=""
# Slurm could not start: a failure as root or in CI, else a skip.
cannot_start() {
    say "Slurm cannot start: $*"
    # Slurm 22.05's slurmd always loads its cgroup plugin: it needs the cgroup file system that
    # systemd mounts on a real machine (a bare chroot or a container may not have it).
    if ! mountpoint -q /sys/fs/cgroup 2>/dev/null; then
        say "hint: /sys/fs/cgroup is not mounted here; slurmd needs it"
    fi
    if [ -n "$dir" ]; then
        for log in "$dir"/log/*; do
            [ -f "$log" ] && { echo "---- $log (tail)"; tail -n 20 "$log"; }
        done
    fi
    if [ "$(id -u)" -eq 0 ] || [ -n "${CI:-}" ]; then
        say "FAILED (as root or with CI set, Slurm must start)"
        exit 1
    fi
    say "SKIPPED (not root and not CI; as root or with CI set this is a failure)"
    exit 77
}

for program in munged munge unmunge slurmctld slurmd sbatch scontrol squeue sinfo scancel python3; do
    command -v "$program" >/dev/null || cannot_start "no $program (scripts/install-deps.sh installs munge and slurm-wlm)"
done
[ -x "$auvplan" ] || fail "$auvplan is not an executable"

dir=$(mktemp -d /tmp/auvplan-slurm-test.XXXXXX)
chmod 755 "$dir" # munged wants its socket's directories executable by all
marker="AUVPLAN_SLURM_TEST=$dir"
export SLURM_CONF="$dir/slurm.conf"

# The processes started for this test: those whose environment has the marker.
our_processes() {
    local p
    for p in /proc/[0-9]*; do
        p=${p#/proc/}
        [ "$p" = "$$" ] && continue
        grep -qzx -- "$marker" "/proc/$p/environ" 2>/dev/null && echo "$p"
    done
    return 0
}

cleanup() {
    local status=$? pids i
    set +e
    trap - EXIT INT TERM
    [ -n "$local_pid" ] && kill -TERM "$local_pid" 2>/dev/null
    if [ -f "$dir/run/slurmctld.pid" ]; then
        # The jobs first, so that their steps and runs end while slurmd is still there.
        timeout 10 scancel --quiet --user="$(id -un)" 2>/dev/null
        for ((i = 0; i < 20; ++i)); do
            [ -z "$(timeout 5 squeue --noheader 2>/dev/null)" ] && break
            sleep 0.5
        done
    fi
    # TERM (again, for what started meanwhile), KILL after 5 s.
    for ((i = 0; i < 40; ++i)); do
        pids=$(our_processes)
        [ -z "$pids" ] && break
        ((i == 20)) && say "killing what did not stop: $pids"
        # shellcheck disable=SC2086 # a list of process ids
        kill "$( ((i < 20)) && echo -TERM || echo -KILL)" $pids 2>/dev/null
        sleep 0.25
    done
    pids=$(our_processes)
    if [ -n "$pids" ]; then
        say "FAILED: processes left running: $pids"
        status=1
    fi
    if [ "$status" -ne 0 ] && [ "$status" -ne 77 ] && [ -d "$dir/log" ]; then
        for log in "$dir"/log/* "$dir"/slurm/logs/*; do
            [ -f "$log" ] && { echo "---- $log (tail)"; tail -n 30 "$log"; }
        done
    fi
    if [ "${AUVPLAN_SLURM_TEST_KEEP:-0}" = 1 ]; then
        say "kept $dir"
    else
        rm -rf "$dir"
    fi
    say "$( ((status == 0)) && echo passed || echo "exit status $status") in $(elapsed) s"
    exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# ---- munge: its own key, socket, pid, log and seed files ----------------------------------
mkdir -p "$dir/munge" "$dir/run" "$dir/log" "$dir/state" "$dir/spool"
chmod 700 "$dir/munge"
chmod 755 "$dir/run"
head -c 1024 /dev/urandom >"$dir/munge/munge.key"
chmod 400 "$dir/munge/munge.key"
socket="$dir/run/munge.socket"
env "$marker" munged --foreground --force --key-file="$dir/munge/munge.key" --socket="$socket" \
    --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed" \
    >"$dir/log/munged.out" 2>&1 &
munged_pid=$!
for ((i = 0; i < 40; ++i)); do
    [ -S "$socket" ] && break
    kill -0 "$munged_pid" 2>/dev/null || cannot_start "munged exited"
    sleep 0.25
done
munge -n -S "$socket" | unmunge -S "$socket" >/dev/null 2>&1 || cannot_start "munge cannot encode and decode a credential"

# ---- slurm.conf: this host as controller and the only node ---------------------------------
host=$(hostname -s)
cpus=$(slurmd -C 2>/dev/null | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' | head -n 1)
cpus=${cpus:-1}
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s:
    x.bind(("", 0))
print(*[x.getsockname()[1] for x in s])')
cat >"$SLURM_CONF" <<EOF
# Written by tests/slurm/slurm_campaign_test.sh: a single-node cluster in $dir.
ClusterName=auvplantest
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
MailProg=/bin/true
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=auvplantest Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
env "$marker" slurmctld -D -f "$SLURM_CONF" >"$dir/log/slurmctld.out" 2>&1 &
slurmctld_pid=$!
env "$marker" slurmd -D -f "$SLURM_CONF" >"$dir/log/slurmd.out" 2>&1 &
slurmd_pid=$!
state=""
for ((i = 0; i < 120; ++i)); do
    kill -0 "$slurmctld_pid" 2>/dev/null || cannot_start "slurmctld exited"
    kill -0 "$slurmd_pid" 2>/dev/null || cannot_start "slurmd exited"
    state=$(timeout 5 sinfo --noheader --nodes="$host" --format=%t 2>/dev/null || true)
    [ "$state" = idle ] && break
    sleep 0.25
done
[ "$state" = idle ] || cannot_start "node $host is not idle after 30 s (state: \"${state:-no answer}\")"
say "Slurm is up in $(elapsed) s: node $host ($cpus CPUs) idle, slurmctld port $ctld_port, slurmd port $slurmd_port"

# ---- the campaign through Slurm ------------------------------------------------------------
merge_job=$(env "$marker" "$source_dir/scripts/slurm-campaign.sh" --tasks "$tasks" --out "$dir/slurm" \
    --auvplan "$auvplan" -- --count "$count" --seed "$seed") || fail "scripts/slurm-campaign.sh failed"
[[ $merge_job =~ ^[0-9]+$ ]] || fail "scripts/slurm-campaign.sh printed \"$merge_job\", not a job id"

# ---- the same campaign here, while Slurm runs its shards -----------------------------------------------------
# In the background with the marker, so that an interrupt stops it at once (in `wait`) and
# cleanup() stops it and its runs.
env "$marker" "$auvplan" campaign --count "$count" --seed "$seed" --jobs 2 --quiet --out "$dir/local" &
local_pid=$!
local_status=0
wait "$local_pid" || local_status=$?
local_pid=""
[ "$local_status" -le 1 ] || fail "the local campaign exited $local_status"
say "local campaign done at $(elapsed) s (exit status $local_status)"

job_state=""
while :; do
    job=$(timeout 5 scontrol --oneliner show job "$merge_job" 2>/dev/null || true)
    job_state=$(sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' <<<"$job")
    case $job_state in
    COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE | PREEMPTED) break ;;
    esac
    (($(elapsed) < deadline)) || { timeout 5 squeue; fail "the merge job $merge_job is not done after $deadline s (state ${job_state:-unknown})"; }
    kill -0 "$slurmctld_pid" 2>/dev/null || fail "slurmctld exited during the campaign"
    kill -0 "$slurmd_pid" 2>/dev/null || fail "slurmd exited during the campaign"
    sleep 0.5
done
merge_exit=$(sed -n 's/.* ExitCode=\([0-9]*\):.*/\1/p' <<<"$job")
say "merge job $merge_job $job_state (exit status ${merge_exit:-?}) at $(elapsed) s"
[ "$job_state" = COMPLETED ] || [ "$merge_exit" = 1 ] || fail "the merge job ended $job_state"
[ "$merge_exit" = "$local_status" ] ||
    fail "the merge exited ${merge_exit:-?}, the local campaign $local_status (targets met differ)"

# ---- what ran where ------------------------------------------------------------------------
for ((t = 0; t < tasks; ++t)); do
    logs=("$dir"/slurm/logs/*_"$t".out)
    log=${logs[0]}
    [ -f "$log" ] || fail "no log of task $t"
    grep -q "auvplan campaign: shard $((t + 1))/$tasks from the Slurm job array (SLURM_ARRAY_TASK_ID=$t of SLURM_ARRAY_TASK_COUNT=$tasks" "$log" ||
        { cat "$log"; fail "task $t did not say it ran shard $((t + 1))/$tasks from the array"; }
    seeds=$(python3 -c 'import json,sys; print(" ".join(str(json.loads(l)["seed"]) for l in open(sys.argv[1]) if l.strip()))' \
        "$dir/slurm/shards/$t/results.jsonl")
    expected=$(for ((i = t; i < count; i += tasks)); do printf '%s ' $((seed + i)); done)
    [ "$seeds" = "${expected% }" ] || fail "shard $t ran the seeds \"$seeds\", not \"${expected% }\""
done
shards=$(python3 -c 'import json,sys; print(" ".join(json.load(open(sys.argv[1]))["shards"]))' "$dir/slurm/summary.json")
[ "$shards" = "1/4 2/4 3/4 4/4" ] || fail "the merged summary's shards are \"$shards\""

# ---- the merged campaign is the local one --------------------------------------------------
python3 "$source_dir/tests/slurm/compare_campaigns.py" "$dir/local" "$dir/slurm" ||
    fail "the campaign merged from Slurm's shards differs from the local one"
# The comparison can fail: a shard is not the whole campaign.
if python3 "$source_dir/tests/slurm/compare_campaigns.py" "$dir/local" "$dir/slurm/shards/0" >/dev/null; then
    fail "compare_campaigns.py finds no difference between the campaign and its first shard"
fi
exit 0
