#!/usr/bin/env bash
# CI step: a real one-node Slurm cluster on this machine, and every script of docs/farm.md.
#  1. munged, slurmctld and slurmd start from a configuration written now into a temporary
#     folder (localhost only, the machine's CPU count, non-default ports); every daemon is
#     stopped by the pid it recorded, by a trap, whatever happens.
#  2. tools/farm/slurm-array.sh renders a 24-frame turntable with AOVs as a 4-task array;
#     every file must be byte-identical to a local run of the whole sequence.
#  3. The same array again into a fresh folder; one task is cancelled (scancel) once it has
#     written its first frame; resubmitted alone with the shard count pinned, it completes the
#     sequence (byte-identical again) and no file finished before the resubmission is
#     rewritten (mtimes).
#  4. tools/farm/render-chunk.sh (OpenCue / Deadline / OpenJD chunks), parallel-shards.sh
#     and parallel-scenes.sh (GNU parallel) each give the local run's files.
#  5. Faults: a running task's ffraster is killed with SIGKILL while it writes a frame (its
#     temporary stays: a SIGKILL cannot be caught); the whole array resubmitted with
#     --skip-existing completes the sequence and removes that temporary. The array writes
#     into a tmpfs that holds about half the sequence: tasks fail with status 3 (disk full)
#     and leave no temporary; the tmpfs is grown and the array resubmitted. Both end
#     byte-identical to the local run with no temporary left.
# Needs build/ffraster (tools/setup.sh). Bounded to 8 minutes; measured 1.5-2.5 minutes on a
# 2-core machine at load 10-14 (before the fault sections, which add well under a minute),
# and 4.9 minutes with a full ctest -j2 running beside it.
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ -z "${FFRASTER_SLURM_STEP_TIMED:-}" ]; then
  FFRASTER_SLURM_STEP_TIMED=1 exec timeout --kill-after=20 480 bash "$0" "$@"
fi

source tools/lib/apt.sh
install_missing_packages slurm-wlm munge parallel

export FFRASTER="$PWD/build/ffraster"
[ -x "$FFRASTER" ] || { echo "50-slurm: $FFRASTER missing; run tools/setup.sh first" >&2; exit 1; }
scene="$PWD/tools/farm/turntable.json"
work=$(mktemp -d /tmp/ffraster-slurm.XXXXXX)
chmod 0755 "$work"
mounted=()  # file systems this step mounted, unmounted by stop_daemons

stop_daemons() {
  local status=$?
  for name in slurmd slurmctld munged; do
    local pidfile="$work/$name.pid"
    [ -s "$pidfile" ] || continue
    local pid
    pid=$(cat "$pidfile")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if [ "$status" -ne 0 ]; then
    for log in "$work"/*.log "$work"/logs/*; do [ -f "$log" ] && { echo "--- $log"; tail -n 20 "$log"; }; done
  fi
  local i
  for (( i=${#mounted[@]}-1; i>=0; i-- )); do umount "${mounted[i]}" 2>/dev/null || true; done
  rm -rf "$work"
  exit "$status"
}
trap stop_daemons EXIT

# slurmd reads the cgroup hierarchy at start even with proctrack/linuxproc and task/none;
# a bare chroot (such as ../shared/tools/fresh-debian-run's) has no /sys. Only then, and
# only as root, mount sysfs and the hierarchies this process is in (/proc/self/cgroup: the
# unified cgroup2 one, or each cgroup v1 controller on a tmpfs, as the host has them; a
# mixture makes slurmd refuse "hybrid mode") for the step's life; stop_daemons unmounts
# them. A machine whose /sys/fs/cgroup has anything in it is left exactly as it is.
mount_fs() {  # TYPE OPTIONS DIR
  if mkdir -p "$3" && mount -t "$1" -o "$2" "$1" "$3"; then mounted+=("$3")
  else echo "50-slurm: could not mount $1 ($2) on $3; slurmd may fail" >&2; fi
}
mount_cgroups_if_absent() {
  [ "$(id -u)" -eq 0 ] || return 0
  [ -e /sys/kernel ] || mount_fs sysfs rw /sys
  [ -z "$(ls -A /sys/fs/cgroup 2>/dev/null)" ] || return 0
  if ! grep -qv '^0::' /proc/self/cgroup; then
    mount_fs cgroup2 rw /sys/fs/cgroup
    return 0
  fi
  mount_fs tmpfs mode=755 /sys/fs/cgroup
  local id controllers path name
  while IFS=: read -r id controllers path; do
    [ -n "$controllers" ] || continue
    name=${controllers#name=}
    case $controllers in name=*) controllers="none,$controllers" ;; esac
    mount_fs cgroup "$controllers" "/sys/fs/cgroup/$name"
  done < /proc/self/cgroup
}
mount_cgroups_if_absent
trap 'exit 143' TERM
trap 'exit 130' INT

# --- 1. the cluster ---------------------------------------------------------------------
host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$work/spool" "$work/state" "$work/logs"
dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
chmod 0400 "$work/munge.key"
munged --key-file="$work/munge.key" --socket="$work/munge.socket" --pid-file="$work/munged.pid" \
  --log-file="$work/munged.log" --seed-file="$work/munge.seed"
cat > "$work/slurm.conf" <<CONF
ClusterName=ffraster-ci
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=26817
SlurmdPort=26818
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge.socket
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MinJobAge=600
KillWait=5
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -i
slurmd
for _ in $(seq 100); do
  sinfo -h -N -o '%T' 2>/dev/null | grep -Eq '^(idle|mixed|allocated)' && break
  sleep 0.2
done
sinfo -h -N -o '%N %T %c' | grep -Eq 'idle|mixed|allocated' || { echo "50-slurm: the node never came up" >&2; exit 1; }
echo "50-slurm: cluster up: $(sinfo -h -N -o '%N %T, %c CPUs')"

# --- helpers ----------------------------------------------------------------------------
submit() {  # submit OUT_DIR SBATCH_ARGS...: prints the job id
  local out=$1; shift
  sbatch --parsable --chdir="$out" --output="$work/logs/%A_%a.out" "$@" \
    "$PWD/tools/farm/slurm-array.sh" "$scene" "$out" 1-24
}
wait_for_job() {  # wait_for_job JOB_ID
  while [ -n "$(squeue -h -j "$1" -o '%i' 2>/dev/null)" ]; do sleep 0.3; done
}
task_exit_codes() {  # one "TaskId ExitCode State" line per array task
  scontrol show job "$1" -o | sed -E 's/.*ArrayTaskId=([0-9]+).* JobState=([A-Z_]+).* ExitCode=([0-9:]+).*/\1 \3 \2/' | sort -n
}
frames_of() { (cd "$1" && ls -1 beauty.*.png aovs.*.exr 2>/dev/null | sort); }
same_files() {  # same_files EXPECTED ACTUAL WHAT
  diff <(frames_of "$1") <(frames_of "$2") >/dev/null || { echo "50-slurm: $3: different file lists" >&2; diff <(frames_of "$1") <(frames_of "$2") >&2 || true; exit 1; }
  local n=0
  for f in $(frames_of "$1"); do cmp -s "$1/$f" "$2/$f" || { echo "50-slurm: $3: $f differs" >&2; exit 1; }; n=$((n + 1)); done
  [ "$n" -eq 48 ] || { echo "50-slurm: $3: $n files, expected 48" >&2; exit 1; }
  echo "50-slurm: $3: 48 files byte-identical to the local run"
}
no_temporaries() {
  local left
  left=$(find "$1" -name '.*.tmp*' | wc -l)
  [ "$left" -eq 0 ] || { echo "50-slurm: $2: $left temporary file(s) left behind" >&2; find "$1" -name '.*.tmp*' >&2; exit 1; }
}

# --- 2. the array, against a local run -----------------------------------------------------
mkdir -p "$work/local" "$work/array" "$work/resume"
start=$(date +%s)
"$FFRASTER" render "$scene" -o "$work/local/beauty.####.png" --aovs "$work/local/aovs.####.exr" \
  --frames 1-24 --orbit 360 -q
echo "50-slurm: local run: $(( $(date +%s) - start )) s"
start=$(date +%s)
job=$(submit "$work/array" --array=0-3)
wait_for_job "$job"
echo "50-slurm: array job $job: $(( $(date +%s) - start )) s"
task_exit_codes "$job"
[ "$(task_exit_codes "$job" | awk '$2 != "0:0"' | wc -l)" -eq 0 ] || { echo "50-slurm: a task failed" >&2; exit 1; }
same_files "$work/local" "$work/array" "4-task array"

# --- 3. cancel one task mid-way, resubmit it ----------------------------------------------------
# Task 1 renders frames 2, 6, 10, 14, 18, 22. Only $cpus tasks run at once, so it starts at once.
job=$(submit "$work/resume" --array=0-3)
for _ in $(seq 1200); do
  [ -e "$work/resume/aovs.0002.exr" ] && break
  sleep 0.05
done
[ -e "$work/resume/aovs.0002.exr" ] || { echo "50-slurm: task 1 wrote no frame in 60 s" >&2; exit 1; }
scancel "${job}_1"
wait_for_job "$job"
task_exit_codes "$job"
task_exit_codes "$job" | grep -q '^1 .* CANCELLED' || { echo "50-slurm: task 1 was not cancelled" >&2; exit 1; }
missing=$(( 48 - $(frames_of "$work/resume" | wc -l) ))
[ "$missing" -gt 0 ] || { echo "50-slurm: task 1 finished before scancel reached it" >&2; exit 1; }
echo "50-slurm: task 1 cancelled with $missing of 48 files missing"
no_temporaries "$work/resume" "after scancel"
(cd "$work/resume" && find . -name '*.png' -o -name '*.exr' | sort | xargs stat -c '%n %.9Y') > "$work/before.txt"
job=$(submit "$work/resume" --array=1 --export=ALL,FFRASTER_SHARDS=4)
wait_for_job "$job"
task_exit_codes "$job"
[ "$(task_exit_codes "$job" | awk '$2 != "0:0"' | wc -l)" -eq 0 ] || { echo "50-slurm: the resubmitted task failed" >&2; exit 1; }
(cd "$work/resume" && xargs stat -c '%n %.9Y' < <(cut -d' ' -f1 "$work/before.txt")) > "$work/after.txt"
diff "$work/before.txt" "$work/after.txt" >&2 || { echo "50-slurm: finished frames were rewritten" >&2; exit 1; }
echo "50-slurm: resubmitted task 1 rewrote none of the $(wc -l < "$work/before.txt") finished files"
same_files "$work/local" "$work/resume" "cancelled and resumed array"
no_temporaries "$work/resume" "after the resume"

# --- 4. the other scripts of docs/farm.md -------------------------------------------------------
mkdir -p "$work/chunks" "$work/parallel" "$work/scenes"
for chunk in "1 8" "9 16" "17 24"; do
  # shellcheck disable=SC2086
  tools/farm/render-chunk.sh "$scene" "$work/chunks" 1-24 $chunk
done
same_files "$work/local" "$work/chunks" "render-chunk.sh, chunks 1-8, 9-16, 17-24"
tools/farm/parallel-shards.sh "$scene" "$work/parallel" 1-24 "$cpus"
same_files "$work/local" "$work/parallel" "parallel-shards.sh"
printf '%s\n' reference/0[1-6]_*.json > "$work/scenes.txt"
tools/farm/parallel-scenes.sh "$work/scenes.txt" "$work/scenes" "$cpus" 4
for json in $(cat "$work/scenes.txt"); do
  name=$(basename "$json" .json)
  "$FFRASTER" diff "$work/scenes/$name.png" "reference/$name.png" >/dev/null \
    || { echo "50-slurm: parallel-scenes.sh: $name.png differs from its golden" >&2; exit 1; }
done
echo "50-slurm: parallel-scenes.sh: $(wc -l < "$work/scenes.txt") scenes equal their goldens"

# --- 5. faults: SIGKILL mid-frame, a full disk --------------------------------------------------
resubmit_and_compare() {  # resubmit_and_compare OUT_DIR WHAT: the whole array again, then the checks
  local job
  job=$(submit "$1" --array=0-3)
  wait_for_job "$job"
  task_exit_codes "$job"
  [ "$(task_exit_codes "$job" | awk '$2 != "0:0"' | wc -l)" -eq 0 ] || { echo "50-slurm: $2: a task failed" >&2; exit 1; }
  same_files "$work/local" "$1" "$2"
  no_temporaries "$1" "$2"
}

# SIGKILL: task 1's ffraster is stopped until it is caught with a temporary of its own open
# (every frame writes one; between frames it has none), then killed.
mkdir -p "$work/killed"
job=$(submit "$work/killed" --array=0-3)
pid=""
for _ in $(seq 1200); do
  pid=$(pgrep -f -- "$work/killed/beauty.*--shard 1/4" | head -n 1 || true)
  [ -n "$pid" ] && break
  sleep 0.05
done
[ -n "$pid" ] || { echo "50-slurm: task 1's ffraster never started" >&2; exit 1; }
killed=""
for _ in $(seq 2000); do
  kill -STOP "$pid" 2>/dev/null || break
  if [ -n "$(find "$work/killed" -name ".*.tmp-*-$pid-*" | head -n 1)" ]; then
    kill -9 "$pid"; killed=yes; break
  fi
  kill -CONT "$pid"
  sleep 0.01
done
[ -n "$killed" ] || { echo "50-slurm: task 1 ended before it was caught writing a frame" >&2; exit 1; }
wait_for_job "$job"
task_exit_codes "$job"
left=$(find "$work/killed" -name '.*.tmp*' | wc -l)
echo "50-slurm: task 1's ffraster (pid $pid) killed with SIGKILL mid-frame; $left temporary file(s) left"
[ "$left" -ge 1 ] || { echo "50-slurm: SIGKILL left no temporary: the kill came too late to test anything" >&2; exit 1; }
resubmit_and_compare "$work/killed" "SIGKILL mid-frame, then resubmitted"

# Disk full: a tmpfs with room for about half the sequence's files.
total_kib=$(du -sk "$work/local" | cut -f1)
mkdir -p "$work/full"
mount -t tmpfs -o "size=$((total_kib / 2))k,mode=0755" tmpfs "$work/full"
mounted+=("$work/full")
job=$(submit "$work/full" --array=0-3)
wait_for_job "$job"
task_exit_codes "$job"
task_exit_codes "$job" | grep -q ' 3:0 ' || { echo "50-slurm: no task failed with status 3 on the full disk" >&2; exit 1; }
written=$(frames_of "$work/full" | wc -l)
[ "$written" -lt 48 ] || { echo "50-slurm: the full disk took every file" >&2; exit 1; }
no_temporaries "$work/full" "the full disk"
echo "50-slurm: disk full after $written of 48 files; the failed tasks exited 3 and left no temporary"
mount -o "remount,size=$((total_kib * 2))k" "$work/full"
resubmit_and_compare "$work/full" "disk full, space freed, resubmitted"
echo "50-slurm: passed"
