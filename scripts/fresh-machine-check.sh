#!/usr/bin/env bash
# fresh-machine-check.sh: the README's "Two commands" on a fresh Debian 12 machine.
#
# Makes a minimal Debian 12 (bookworm) chroot with debootstrap (--variant=minbase, plus git,
# sudo and ca-certificates; the sources bookworm, bookworm-updates and bookworm-security, as a
# real install has), clones the committed HEAD of this repository into it (or --rev REV; with
# --worktree the uncommitted changes of tracked files are applied on top) and runs, in the
# clone, as root (or --user: as an unprivileged user with passwordless sudo), in a clean
# environment (env -i: HOME, PATH, LANG=C.UTF-8, TERM=dumb; no CI variable):
#
#     scripts/bootstrap run
#     scripts/bootstrap test
#
# one after the other, and prints each one's exit status and wall time and ctest's summary.
# Exit status: 0 when both exit 0, 1 otherwise (also when the chroot cannot be made), 2 for
# a usage error.
#
# The chroot has proc, sysfs (with the host's cgroup file systems bound in), its own /dev (a tmpfs with the usual device nodes, a new devpts
# instance and a tmpfs /dev/shm, which headless Chromium needs), the host's resolv.conf and
# the host's locally added CA certificates (/usr/local/share/ca-certificates: on a network
# whose HTTPS goes through an intercepting proxy, npm cannot reach the registry without its CA;
# --no-host-ca leaves them out);
# every mount is undone on exit, also on failure or Ctrl-C (the chroot's processes are killed
# first), and nothing is ever deleted under a directory that still has a mount in it.
#
# Cache: the pristine base is a tarball, ${AUVPLAN_FRESH_CACHE:-/var/cache/auvplan-fresh-machine}/
# bookworm-minbase.tar.gz, made once (--rebuild makes it again). Every run unpacks a fresh copy
# into ${AUVPLAN_FRESH_WORK:-/var/tmp/auvplan-fresh-machine}/chroot, so nothing an earlier run
# installed leaks into the next; that copy is deleted after a run where both commands passed
# and kept for inspection otherwise (or with --keep; the next run deletes it). Logs:
# ${AUVPLAN_FRESH_WORK}/logs/<timestamp>/ (setup.log, run.log, test.log, summary.txt).
#
# Time (2 cores): the base, about 2.5 minutes, once (debootstrap; a 90 MB tarball); then each
# run 15-25 minutes, longer when the machine is busy: `run` installs the Debian packages
# (4-10 minutes) and builds the whole project (8-16 minutes), `test` finds it built and
# runs the tests (about 4 minutes). Disk: about 3 GB under AUVPLAN_FRESH_WORK during a run.
# Needs root (it runs itself again with sudo when not root) and access to deb.debian.org and
# the npm registry.
set -euo pipefail
umask 022
# One brace group, closed at the end of the file: bash reads all of it before it runs any of
# it, so editing this file during a run (which takes half an hour) cannot change that run.
{

usage() {
  cat <<'EOF'
Usage: scripts/fresh-machine-check.sh [OPTIONS]

Runs `scripts/bootstrap run` and `scripts/bootstrap test` in a fresh clone of this repository
inside a fresh minimal Debian 12 chroot, and reports each one's exit status and wall time and
ctest's summary. Exit status 0 when both exit 0, otherwise 1 (2: usage error).

Options:
  --rev REV      test commit REV instead of the committed HEAD
  --worktree     apply the uncommitted changes of tracked files (git diff HEAD) to the clone
                 (untracked files are not taken); not with --rev
  --worktree-path PATH
                 only the uncommitted changes under PATH (repeatable; implies --worktree),
                 e.g. --worktree-path scripts/ while other work is in progress in the tree
  --user         run the two commands as an unprivileged user "user" with passwordless sudo
                 (clone in /home/user/auvplan) instead of as root (clone in /root/auvplan)
  --rebuild      make the pristine base chroot again (debootstrap) even when it is cached
  --keep         keep the chroot after the run even when both commands passed
  --no-host-ca   do not trust the host's /usr/local/share/ca-certificates in the chroot
  --jobs N       JOBS=N for scripts/bootstrap inside (default: its own default, nproc)
  -v, --verbose  also show the two commands' output (it always goes to the log files)
  -h, --help     this text

Environment:
  AUVPLAN_FRESH_CACHE  pristine base tarball (default /var/cache/auvplan-fresh-machine)
  AUVPLAN_FRESH_WORK   the chroot and the logs (default /var/tmp/auvplan-fresh-machine)
EOF
}

die_usage() {
  echo "fresh-machine-check: $*" >&2
  echo "(see --help)" >&2
  exit 2
}

rev=""
worktree=0
worktree_paths=()
as_user=0
rebuild=0
keep=0
host_ca=1
jobs=""
verbose=0
orig_args=("$@")
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rev) [[ $# -ge 2 ]] || die_usage "--rev needs a revision"; rev=$2; shift 2 ;;
    --rev=*) rev=${1#--rev=}; shift ;;
    --worktree) worktree=1; shift ;;
    --worktree-path) [[ $# -ge 2 ]] || die_usage "--worktree-path needs a path"
                     worktree=1; worktree_paths+=("$2"); shift 2 ;;
    --worktree-path=*) worktree=1; worktree_paths+=("${1#--worktree-path=}"); shift ;;
    --user) as_user=1; shift ;;
    --rebuild) rebuild=1; shift ;;
    --keep) keep=1; shift ;;
    --no-host-ca) host_ca=0; shift ;;
    --jobs) [[ $# -ge 2 ]] || die_usage "--jobs needs a number"; jobs=$2; shift 2 ;;
    --jobs=*) jobs=${1#--jobs=}; shift ;;
    -v|--verbose) verbose=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die_usage "unknown argument '$1'" ;;
  esac
done
[[ -n "$rev" && $worktree -eq 1 ]] && die_usage "--worktree applies the changes against HEAD: not with --rev"
[[ -z "$jobs" || "$jobs" =~ ^[1-9][0-9]*$ ]] || die_usage "--jobs needs a positive number, not '$jobs'"

CACHE=${AUVPLAN_FRESH_CACHE:-/var/cache/auvplan-fresh-machine}
WORK=${AUVPLAN_FRESH_WORK:-/var/tmp/auvplan-fresh-machine}

# Root is needed for debootstrap, mount and chroot: like install-deps.sh, sudo when not root.
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null 2>&1 || { echo "fresh-machine-check: needs root, and sudo is not available" >&2; exit 1; }
  exec sudo -- env AUVPLAN_FRESH_CACHE="$CACHE" AUVPLAN_FRESH_WORK="$WORK" \
    bash "$(readlink -f "${BASH_SOURCE[0]}")" "${orig_args[@]}"
fi

REPO=$(git -C "$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")" rev-parse --show-toplevel)
GIT=(git -c safe.directory="$REPO" -C "$REPO" --no-optional-locks)
SUITE=bookworm
MIRROR=http://deb.debian.org/debian
BASE_TARBALL=$CACHE/$SUITE-minbase.tar.gz
ROOTFS=$WORK/chroot
STAMP=$(date +%Y%m%d-%H%M%S)
LOGS=$WORK/logs/$STAMP
CHROOT_PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
USER_PATH=/usr/local/bin:/usr/bin:/bin:/usr/local/games:/usr/games

mkdir -p "$CACHE" "$WORK" "$LOGS"
SETUP_LOG=$LOGS/setup.log
SUMMARY=$LOGS/summary.txt
: >"$SETUP_LOG"
: >"$SUMMARY"

say() { echo "$*" | tee -a "$SUMMARY"; }
log() { echo "== $*" >>"$SETUP_LOG"; }
fail() {
  echo "fresh-machine-check: $*" | tee -a "$SUMMARY" >&2
  exit 1
}
now() { date +%s.%N; }
# Seconds since START (a now() value) as "12m34s".
elapsed() {
  local s
  s=$(awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%d", b - a + 0.5 }')
  printf '%dm%02ds' $((s / 60)) $((s % 60))
}

# One run at a time: both use the same chroot directory.
exec 9>"$WORK/lock"
flock -n 9 || fail "another run holds $WORK/lock"

# --- Mounts and cleanup ----------------------------------------------------------------------

# Mount points at or under DIR, deepest first.
mounts_under() {
  local dir
  dir=$(readlink -m "$1")
  awk -v d="$dir" '$5 == d || index($5, d "/") == 1 { print length($5) "\t" $5 }' /proc/self/mountinfo \
    | sort -rn | cut -f2-
}

# Processes whose root directory is DIR (they run inside the chroot).
procs_in() {
  local dir p r
  dir=$(readlink -m "$1")
  for p in /proc/[0-9]*; do
    r=$(readlink "$p/root" 2>/dev/null) || continue
    [[ "$r" == "$dir" ]] && echo "${p#/proc/}"
  done
  return 0
}

kill_procs_in() {
  local dir=$1 pids i
  for i in 1 2 3 4 5 6 7 8 9 10; do
    mapfile -t pids < <(procs_in "$dir")
    [[ ${#pids[@]} -eq 0 ]] && return 0
    if [[ $i -le 5 ]]; then
      kill -TERM "${pids[@]}" 2>/dev/null || true
    else
      kill -KILL "${pids[@]}" 2>/dev/null || true
    fi
    sleep 1
  done
  mapfile -t pids < <(procs_in "$dir")
  [[ ${#pids[@]} -eq 0 ]] || echo "fresh-machine-check: processes still in $dir: ${pids[*]}" >&2
}

unmount_under() {
  local dir=$1 mp left
  [[ -e "$dir" ]] || return 0
  kill_procs_in "$dir"
  while read -r mp; do
    [[ -n "$mp" ]] || continue
    umount "$mp" 2>/dev/null || umount -l "$mp" || true
  done < <(mounts_under "$dir")
  left=$(mounts_under "$dir")
  if [[ -n "$left" ]]; then
    echo "fresh-machine-check: still mounted under $dir:" >&2
    echo "$left" >&2
    return 1
  fi
}

# rm -rf DIR, only when nothing is mounted at or under it (and never across file systems).
safe_rm() {
  local dir=$1
  [[ -e "$dir" ]] || return 0
  [[ "$(readlink -m "$dir")" == "$(readlink -m "$WORK")"/* || "$(readlink -m "$dir")" == "$(readlink -m "$CACHE")"/* ]] \
    || { echo "fresh-machine-check: refusing to delete $dir (not under $WORK or $CACHE)" >&2; return 1; }
  unmount_under "$dir" || { echo "fresh-machine-check: not deleting $dir: mounts left" >&2; return 1; }
  rm -rf --one-file-system -- "$dir"
}

MOUNTED=()
mount_in() {  # mount_in TARGET mount-args...
  local target=$1
  shift
  mkdir -p "$target"
  mount "$@" "$target"
  MOUNTED+=("$target")
}

BUILDING_BASE=""
REMOVE_ROOTFS=0
CHILD=""
# shellcheck disable=SC2317  # cleanup and on_signal run from the traps
cleanup() {
  local rc=$?
  set +e
  trap - EXIT INT TERM HUP
  [[ -n "$CHILD" ]] && kill -TERM "$CHILD" 2>/dev/null
  if [[ -d "$ROOTFS" ]]; then
    unmount_under "$ROOTFS" || rc=1
    if [[ $REMOVE_ROOTFS -eq 1 ]]; then
      safe_rm "$ROOTFS" || rc=1
    fi
  fi
  if [[ -n "$BUILDING_BASE" ]]; then
    safe_rm "$BUILDING_BASE"
    rm -f "$BASE_TARBALL.tmp"
  fi
  [[ $rc -eq 0 ]] || rc=1
  exit "$rc"
}
# shellcheck disable=SC2317
on_signal() {
  echo "fresh-machine-check: interrupted ($1): cleaning up" >&2
  exit 1
}
trap cleanup EXIT
trap 'on_signal INT' INT
trap 'on_signal TERM' TERM
trap 'on_signal HUP' HUP

# Leftovers of a run that was killed without cleanup (kill -9, power loss).
if [[ -e "$ROOTFS" ]]; then
  echo "fresh-machine-check: removing the previous chroot $ROOTFS"
  log "removing the previous chroot $ROOTFS"
  safe_rm "$ROOTFS" || fail "cannot remove the previous chroot $ROOTFS"
fi
for stale in "$CACHE"/base.build.*; do
  [[ -e "$stale" ]] && { safe_rm "$stale" || fail "cannot remove $stale"; }
done

avail_gb=$(df -P -BG "$WORK" | awk 'NR == 2 { sub("G", "", $4); print $4 }')
[[ "$avail_gb" -ge 8 ]] || echo "fresh-machine-check: warning: only ${avail_gb} GB free under $WORK (about 5 GB needed)" >&2

say "fresh-machine-check: logs in $LOGS"

# --- The revision to test --------------------------------------------------------------------

rev_spec=${rev:-HEAD}
commit=$("${GIT[@]}" rev-parse --verify --quiet "$rev_spec^{commit}") || fail "no commit '$rev_spec' in $REPO"
say "commit:   $commit ($("${GIT[@]}" log -1 --format=%s "$commit" | cut -c1-90))"
patch=""
if [[ $worktree -eq 1 ]]; then
  patch=$LOGS/worktree.patch
  pathspec=(--)
  [[ ${#worktree_paths[@]} -eq 0 ]] || pathspec+=("${worktree_paths[@]}")
  "${GIT[@]}" diff --binary --no-color --no-ext-diff HEAD "${pathspec[@]}" >"$patch"
  if [[ -s "$patch" ]]; then
    changed=$("${GIT[@]}" diff --name-only HEAD "${pathspec[@]}")
    say "worktree: the uncommitted changes of $(wc -l <<<"$changed") tracked file(s): $(tr '\n' ' ' <<<"$changed")"
    if [[ ${#worktree_paths[@]} -gt 0 ]]; then
      others=$("${GIT[@]}" diff --name-only HEAD | grep -cvxF "$changed" || true)
      [[ $others -eq 0 ]] || say "worktree: $others other changed tracked file(s) not taken (not under ${worktree_paths[*]})"
    fi
  else
    say "worktree: no uncommitted changes of tracked files"
    patch=""
  fi
  untracked=$("${GIT[@]}" ls-files --others --exclude-standard | wc -l)
  [[ $untracked -eq 0 ]] || say "worktree: $untracked untracked file(s) not taken"
fi

# --- The pristine base -----------------------------------------------------------------------

make_base() {
  local t0 dir
  t0=$(now)
  if ! command -v debootstrap >/dev/null 2>&1; then
    say "base:     installing debootstrap on the host"
    log "apt-get install debootstrap"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q >>"$SETUP_LOG" 2>&1 || echo "fresh-machine-check: warning: apt-get update failed (see $SETUP_LOG)" >&2
    apt-get install -y -q --no-install-recommends debootstrap >>"$SETUP_LOG" 2>&1 \
      || fail "cannot install debootstrap (see $SETUP_LOG)"
  fi
  dir=$CACHE/base.build.$$
  BUILDING_BASE=$dir
  say "base:     debootstrap --variant=minbase $SUITE into $dir"
  log "debootstrap --variant=minbase --include=git,sudo,ca-certificates $SUITE $dir $MIRROR"
  debootstrap --variant=minbase --include=git,sudo,ca-certificates "$SUITE" "$dir" "$MIRROR" >>"$SETUP_LOG" 2>&1 \
    || { tail -n 20 "$SETUP_LOG" >&2; fail "debootstrap failed (see $SETUP_LOG)"; }
  unmount_under "$dir" || fail "debootstrap left mounts under $dir"
  # The APT sources of a real Debian 12 install.
  cat >"$dir/etc/apt/sources.list" <<EOF
deb $MIRROR $SUITE main
deb $MIRROR $SUITE-updates main
deb http://deb.debian.org/debian-security $SUITE-security main
EOF
  # No daemon started by a package's maintainer script (there is no init in a chroot); the
  # Debian container images do the same.
  printf '#!/bin/sh\nexit 101\n' >"$dir/usr/sbin/policy-rc.d"
  chmod 755 "$dir/usr/sbin/policy-rc.d"
  rm -f "$dir"/var/cache/apt/archives/*.deb
  rm -rf "$dir"/var/lib/apt/lists/*
  mkdir -p "$dir/var/lib/apt/lists/partial"
  log "tar of $dir"
  tar -C "$dir" --numeric-owner --xattrs --xattrs-include='*' -czpf "$BASE_TARBALL.tmp" . \
    || fail "cannot write $BASE_TARBALL"
  mv -f "$BASE_TARBALL.tmp" "$BASE_TARBALL"
  {
    echo "made: $(date -Is)"
    echo "debootstrap --variant=minbase --include=git,sudo,ca-certificates $SUITE $MIRROR"
    echo "debootstrap: $(dpkg-query -W -f='${Version}' debootstrap 2>/dev/null || echo '?')"
  } >"$BASE_TARBALL.info"
  safe_rm "$dir" || fail "cannot remove $dir"
  BUILDING_BASE=""
  say "base:     made in $(elapsed "$t0"): $BASE_TARBALL ($(du -h "$BASE_TARBALL" | cut -f1))"
}

if [[ $rebuild -eq 1 || ! -s "$BASE_TARBALL" ]]; then
  make_base
else
  say "base:     cached $BASE_TARBALL ($(sed -n 's/^made: //p' "$BASE_TARBALL.info" 2>/dev/null || echo '?'); --rebuild makes it again)"
fi

# --- A fresh copy with the clone -------------------------------------------------------------

t_setup=$(now)
mkdir -p "$ROOTFS"
log "tar -x $BASE_TARBALL into $ROOTFS"
tar -C "$ROOTFS" --numeric-owner --xattrs --xattrs-include='*' -xzpf "$BASE_TARBALL" || fail "cannot unpack $BASE_TARBALL"

cp -L /etc/resolv.conf "$ROOTFS/etc/resolv.conf"
host=$(hostname)
echo "$host" >"$ROOTFS/etc/hostname"
cat >"$ROOTFS/etc/hosts" <<EOF
127.0.0.1	localhost
127.0.1.1	$host
::1		localhost ip6-localhost ip6-loopback
ff02::1		ip6-allnodes
ff02::2		ip6-allrouters
EOF

in_chroot() { env -i PATH="$CHROOT_PATH" /usr/sbin/chroot "$ROOTFS" "$@"; }

if [[ $as_user -eq 1 ]]; then
  run_as=user
  home=/home/user
  in_chroot useradd --create-home --shell /bin/bash user >>"$SETUP_LOG" 2>&1 || fail "useradd failed (see $SETUP_LOG)"
  echo "user ALL=(ALL) NOPASSWD:ALL" >"$ROOTFS/etc/sudoers.d/user"
  chmod 0440 "$ROOTFS/etc/sudoers.d/user"
  env_path=$USER_PATH
else
  run_as=root
  home=/root
  env_path=$CHROOT_PATH
fi
clone=$home/auvplan

log "git clone --no-local $REPO $ROOTFS$clone"
"${GIT[@]}" clone -q --no-local "$REPO" "$ROOTFS$clone" >>"$SETUP_LOG" 2>&1 || fail "git clone failed (see $SETUP_LOG)"
CLONE_GIT=(git -c safe.directory="$ROOTFS$clone" -C "$ROOTFS$clone")
if [[ "$("${CLONE_GIT[@]}" rev-parse HEAD)" != "$commit" ]]; then
  "${CLONE_GIT[@]}" checkout -q --detach "$commit" >>"$SETUP_LOG" 2>&1 \
    || fail "cannot check out $commit in the clone (not reachable from a branch or tag of $REPO?)"
fi
if [[ -n "$patch" ]]; then
  "${CLONE_GIT[@]}" apply --binary "$patch" >>"$SETUP_LOG" 2>&1 || fail "the uncommitted changes do not apply (see $SETUP_LOG)"
fi
if [[ $as_user -eq 1 ]]; then
  in_chroot chown -R user:user "$clone"
fi

# What a real machine has mounted.
mount_in "$ROOTFS/proc" -t proc -o nosuid,nodev,noexec proc
mount_in "$ROOTFS/sys" -t sysfs -o nosuid,nodev,noexec sysfs
# The cgroup file systems, which systemd mounts on a real machine (Slurm's slurmd needs them:
# 22.05 always loads its cgroup plugin). A recursive bind of the host's, made a slave at once so
# that unmounting them here never unmounts the host's.
if mountpoint -q /sys/fs/cgroup; then
  mount_in "$ROOTFS/sys/fs/cgroup" --rbind /sys/fs/cgroup
  mount --make-rslave "$ROOTFS/sys/fs/cgroup"
fi
mount_in "$ROOTFS/dev" -t tmpfs -o nosuid,mode=0755,size=64m dev
for node in "null c 1 3" "zero c 1 5" "full c 1 7" "random c 1 8" "urandom c 1 9" "tty c 5 0"; do
  read -r name type major minor <<<"$node"
  mknod -m 0666 "$ROOTFS/dev/$name" "$type" "$major" "$minor"
done
ln -s /proc/self/fd "$ROOTFS/dev/fd"
ln -s /proc/self/fd/0 "$ROOTFS/dev/stdin"
ln -s /proc/self/fd/1 "$ROOTFS/dev/stdout"
ln -s /proc/self/fd/2 "$ROOTFS/dev/stderr"
ln -s pts/ptmx "$ROOTFS/dev/ptmx"
mount_in "$ROOTFS/dev/pts" -t devpts -o newinstance,ptmxmode=0666,mode=0620,gid=5,nosuid,noexec devpts
mount_in "$ROOTFS/dev/shm" -t tmpfs -o nosuid,nodev,mode=1777 shm

# The host's own CAs (not Debian's), e.g. a TLS-intercepting proxy's: part of the host's
# network like resolv.conf, not of the fresh install.
if [[ $host_ca -eq 1 && -d /usr/local/share/ca-certificates ]]; then
  mapfile -t host_cas < <(cd /usr/local/share/ca-certificates && find . -name '*.crt' \( -type f -o -type l \))
  if [[ ${#host_cas[@]} -gt 0 ]]; then
    for ca in "${host_cas[@]}"; do
      install -D -m 0644 "/usr/local/share/ca-certificates/$ca" "$ROOTFS/usr/local/share/ca-certificates/$ca"
    done
    in_chroot update-ca-certificates >>"$SETUP_LOG" 2>&1 || fail "update-ca-certificates failed (see $SETUP_LOG)"
    say "chroot:   trusts the host's ${#host_cas[@]} local CA certificate(s): $(printf '%s ' "${host_cas[@]#./}")(--no-host-ca: not)"
  fi
fi
say "chroot:   $ROOTFS, clone $clone, as $run_as (ready in $(elapsed "$t_setup"))"

# --- The two commands ------------------------------------------------------------------------

env_vars=(HOME="$home" PATH="$env_path" LANG=C.UTF-8 TERM=dumb)
[[ -n "$jobs" ]] && env_vars+=(JOBS="$jobs")

# run_command ACTION: scripts/bootstrap ACTION in the clone; sets cmd_rc and cmd_time.
run_command() {
  local action=$1 log_file=$LOGS/$1.log t0 cmd
  if [[ $as_user -eq 1 ]]; then
    cmd=(env -i /usr/sbin/chroot "$ROOTFS" /usr/sbin/runuser -u user --
         /usr/bin/env -i "${env_vars[@]}" /bin/bash -c "cd $clone && exec scripts/bootstrap $action")
  else
    cmd=(env -i /usr/sbin/chroot "$ROOTFS"
         /usr/bin/env -i "${env_vars[@]}" /bin/bash -c "cd $clone && exec scripts/bootstrap $action")
  fi
  {
    echo "# fresh-machine-check $STAMP: scripts/bootstrap $action in $clone as $run_as"
    echo "# environment: ${env_vars[*]}"
    echo "# started $(date -Is)"
  } >"$log_file"
  say "$(printf '%-9s' "$action:") scripts/bootstrap $action ... (log: $log_file)"
  t0=$(now)
  # In the background, so that a signal interrupts the wait at once (the trap then kills
  # everything in the chroot).
  if [[ $verbose -eq 1 ]]; then
    ("${cmd[@]}" </dev/null 2>&1 9>&- | tee -a "$log_file") 9>&- &
  else
    "${cmd[@]}" </dev/null >>"$log_file" 2>&1 9>&- &
  fi
  CHILD=$!
  cmd_rc=0
  wait "$CHILD" || cmd_rc=$?
  CHILD=""
  cmd_time=$(elapsed "$t0")
  echo "# finished $(date -Is): exit $cmd_rc after $cmd_time" >>"$log_file"
  # Anything it left running (a daemon, a stray browser) goes before the next command.
  kill_procs_in "$ROOTFS"
}

run_command run
run_rc=$cmd_rc
run_time=$cmd_time
say "run:      exit $run_rc, $run_time"
if [[ $run_rc -ne 0 ]]; then
  say "run:      last lines of $LOGS/run.log:"
  tail -n 25 "$LOGS/run.log" | sed 's/^/    /' | tee -a "$SUMMARY"
fi

run_command test
test_rc=$cmd_rc
test_time=$cmd_time
say "test:     exit $test_rc, $test_time"
summary_line=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$LOGS/test.log" | tail -n 1 || true)
if [[ -n "$summary_line" ]]; then
  say "test:     $summary_line"
  for block in "The following tests FAILED:" "The following tests did not run:"; do
    if grep -qF "$block" "$LOGS/test.log"; then
      say "test:     $block"
      awk -v b="$block" 'index($0, b) == 1 { on = 1; next }
                         on && !/^[[:space:]]*[0-9]+ - / { exit }
                         on { sub(/^[[:space:]]+/, ""); print "    " $0 }' \
        "$LOGS/test.log" | tee -a "$SUMMARY"
    fi
  done
else
  say "test:     no ctest summary (the build or the install failed?); last lines of $LOGS/test.log:"
  tail -n 25 "$LOGS/test.log" | sed 's/^/    /' | tee -a "$SUMMARY"
fi

if [[ $run_rc -eq 0 && $test_rc -eq 0 ]]; then
  [[ $keep -eq 1 ]] || REMOVE_ROOTFS=1
  verdict="PASSED"
else
  verdict="FAILED"
fi
if [[ $REMOVE_ROOTFS -eq 1 ]]; then
  say "chroot:   removed on exit (--keep keeps it)"
else
  say "chroot:   kept for inspection: $ROOTFS (unmounted; the next run deletes it)"
fi
say "result:   $verdict (run exit $run_rc, test exit $test_rc); logs in $LOGS"
if [[ $verdict == PASSED ]]; then exit 0; fi
exit 1
}
