#!/usr/bin/env bash
# A real Slurm cluster on this machine, for the test suite (CTest label
# `cluster`): starts munged, slurmctld and slurmd from Debian's munge and
# slurm-wlm packages with their configuration, keys, sockets, state and logs
# in a temporary folder; submits a 6-job library as a job array of 3 tasks
# (scripts/cluster/btftile-batch.sbatch); SIGKILLs one task while it holds a
# step's lease (scancel --batch --signal=KILL, as a node crash would); checks
# that `btftile batch --status` shows the stale lease; requeues the task and
# checks that it took the lease over and that the finished library is
# byte-identical to a one-machine `btftile batch` run. Stops every daemon it
# started and removes the folder, also on failure. It fails, naming the
# reason, when Slurm cannot start; it never skips.
#
# Runs as root (slurmd starts jobs as their users). Needs: slurm-wlm, munge
# (scripts/bootstrap.sh installs them).
# Usage: scripts/cluster/slurm_test.sh [BTFTILE_BINARY]   (default build/bin/btftile)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
btftile=$(readlink -f "${1:-$here/../../build/bin/btftile}")
started=$SECONDS

say() { echo "slurm_test: $*"; }
die() {
  echo "slurm_test: FAILED: $*" >&2
  exit 1
}

for tool in munged mungekey munge unmunge slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
  command -v "$tool" >/dev/null || die "$tool not found: install slurm-wlm and munge (scripts/bootstrap.sh does)"
done
[[ -x $btftile ]] || die "no btftile binary at $btftile (build it first)"
[[ $(id -u) == 0 ]] || die "must run as root: slurmd runs jobs as their users"

work=$(mktemp -d /tmp/btftile-slurm.XXXXXX)
chmod 755 "$work"
mkdir -p "$work"/{munge,state,spool,log,logs,events,shared}
chmod 700 "$work/munge"
export SLURM_CONF=$work/slurm.conf

daemons=()  # pids of the daemons this script started
remember_daemon() {  # PIDFILE: waits for the daemon to write it
  local _
  for _ in $(seq 100); do [[ -s $1 ]] && break; sleep 0.1; done
  [[ -s $1 ]] || die "no pid file $1"
  daemons+=("$(cat "$1")")
}
cleanup() {
  local status=$? pid waited
  set +e
  if [[ -n ${array:-} ]]; then
    scancel --full "$array" >/dev/null 2>&1
    for waited in $(seq 50); do [[ -z $(squeue -h -j "$array" -o %i 2>/dev/null) ]] && break; sleep 0.2; done
  fi
  scontrol shutdown >/dev/null 2>&1
  munged --stop --socket="$work/munge/munge.socket" >/dev/null 2>&1
  # What did not stop within 15 s is killed, by the pids the daemons wrote.
  for pid in ${daemons[@]+"${daemons[@]}"}; do
    for waited in $(seq 150); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && { echo "slurm_test: killing daemon $pid" >&2; kill -KILL "$pid"; }
  done
  if [[ $status != 0 ]]; then
    for log in "$work"/log/*.log "$work"/logs/*; do
      [[ -f $log ]] && { echo "---- $log (last 25 lines)" >&2; tail -n 25 "$log" >&2; }
    done
  fi
  rm -rf "$work"
  exit $status
}
trap cleanup EXIT

# Two free TCP ports for slurmctld and slurmd.
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
ctld_port=0 d_port=0
for _ in $(seq 50); do
  p=$((20000 + RANDOM % 30000))
  port_free "$p" && port_free $((p + 1)) && { ctld_port=$p; d_port=$((p + 1)); break; }
done
[[ $ctld_port != 0 ]] || die "no two free TCP ports found"

# munge: a fresh key, a private socket.
mungekey -c -k "$work/munge/munge.key" || die "mungekey could not create a key"
munged --force --socket="$work/munge/munge.socket" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/munged.seed" \
  --log-file="$work/log/munged.log" || die "munged did not start"
remember_daemon "$work/munge/munged.pid"
munge -S "$work/munge/munge.socket" -n | unmunge -S "$work/munge/munge.socket" >/dev/null ||
  die "munge credentials do not round-trip"

host=$(hostname -s)
# As root in a container: no cgroups (proctrack/linuxproc, task/none), no
# accounting daemon, every daemon as root, and the node's 3 CPUs taken from
# this file whatever the machine has (config_overrides), so the 3 tasks run
# at once on a 2-core machine.
cat >"$SLURM_CONF" <<EOF
ClusterName=btftile-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SlurmdParameters=config_overrides
ReturnToService=2
JobRequeue=1
MinJobAge=600
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=3 RealMemory=3000 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=30 State=UP
EOF
slurmctld || die "slurmctld did not start"
remember_daemon "$work/slurmctld.pid"
slurmd || die "slurmd did not start"
remember_daemon "$work/slurmd.pid"
for _ in $(seq 100); do
  state=$(sinfo -h -N -o %T 2>/dev/null | head -n1)
  [[ $state == idle ]] && break
  sleep 0.3
done
[[ ${state:-} == idle ]] || die "the node did not come up (state '${state:-none}')"
say "Slurm $(sinfo -V | awk '{print $2}') up on $host (ports $ctld_port, $d_port) in $((SECONDS - started)) s"

# Six jobs of a few seconds, two per shard of three (FNV-1a of the names).
shared=$work/shared
cat >"$shared/jobs.json" <<'EOF'
{
  "library": "lib",
  "defaults": {"size": 16, "light_bands": 2, "view_bands": 2, "set": "planar16", "tile_size": 8,
               "edge_height": 2, "rank": 4},
  "jobs": [
    {"name": "leather", "preset": "wrinkles", "seed": 1},
    {"name": "holes", "preset": "holes"},
    {"name": "wrinkles", "preset": "wrinkles", "seed": 2},
    {"name": "plaster", "preset": "reactdiffuse"},
    {"name": "floortile", "preset": "floortile"},
    {"name": "stone", "preset": "holes", "seed": 3, "method": "diamond"}
  ]
}
EOF
shard_jobs() { "$btftile" batch "$shared/jobs.json" --dry-run --shard "$1/3" | sed -n 's/^batch: shard .* jobs: //p'; }
for i in 0 1 2; do
  [[ $(shard_jobs $i | tr ',' '\n' | grep -c .) == 2 ]] || die "shard $i/3 does not hold 2 jobs: $(shard_jobs $i)"
done
first_of_task1=$(shard_jobs 1 | cut -d, -f1)

say "one-machine reference library"
"$btftile" -q batch "$shared/jobs.json" --device cpu --library "$work/reference" || die "the reference run failed"

array=$(sbatch --parsable --array=0-2 --chdir="$work" --output="$work/logs/task-%A_%a.out" \
  --cpus-per-task=1 --mem=400 --time=10 \
  --export="ALL,BTFTILE=$btftile,BTFTILE_DEVICE=cpu,BTFTILE_EVENTS=$work/events" \
  "$here/btftile-batch.sbatch" "$shared/jobs.json" --lease-seconds 10) || die "sbatch refused the array"
# Task 1 holds a lease from its first step until its last: kill it while it
# works on its first job, so that it still holds one when the signal lands
# (scancel takes a moment) and has work left for its successor.
say "submitted array job $array (3 tasks); waiting for task 1 to hold a lease of $first_of_task1"
holder=
for _ in $(seq 1200); do
  for lease in "$shared/lib/.leases/$first_of_task1@"*.lease; do
    [[ -s $lease ]] && holder=$(sed -n 's/.*"holder_name":"\([^"]*\)".*/\1/p' "$lease")
  done
  [[ -n $holder ]] && break
  sleep 0.05
done
[[ -n $holder ]] || die "task 1 never took a lease of $first_of_task1"
scancel --batch --signal=KILL "${array}_1" || die "scancel failed"
for _ in $(seq 100); do
  [[ $(squeue -h -j "${array}_1" -o %T 2>/dev/null) == RUNNING ]] || break
  sleep 0.2
done
say "killed task 1 (btftile $holder)"

"$btftile" batch "$shared/jobs.json" --status >"$work/status-killed.txt" || die "--status failed"
cat "$work/status-killed.txt"
read -r stale_job stale_step < <(awk -v h="$holder" '$3 == "stale" && $4 == "lease" && $5 == h {print $1, $2}' \
  "$work/status-killed.txt") || true
[[ -n ${stale_job:-} ]] || die "--status shows no stale lease of $holder"
say "--status shows the stale lease of $stale_job/$stale_step"

scontrol requeue "${array}_1" || die "scontrol requeue failed"
# Slurm holds a requeued job back (BeginTime) for about two minutes; not here.
for _ in $(seq 20); do
  scontrol update JobId="${array}_1" StartTime=now >/dev/null 2>&1 && break
  sleep 0.5
done
say "requeued task 1; waiting for the array to finish"
for _ in $(seq 900); do
  [[ -z $(squeue -h -j "$array" -o %i 2>/dev/null) ]] && break
  sleep 0.2
done
[[ -z $(squeue -h -j "$array" -o %i) ]] || die "the array did not finish in 3 minutes"
for i in 0 1 2; do
  scontrol -o show job "${array}_$i" | grep -q "JobState=COMPLETED" ||
    die "task $i did not complete: $(scontrol -o show job "${array}_$i" | grep -o 'JobState=[A-Z_]*')"
done
scontrol -o show job "${array}_1" | grep -q "Restarts=1" || die "task 1 was not restarted once"

"$btftile" batch "$shared/jobs.json" --status >"$work/status-done.txt" || die "--status failed"
cat "$work/status-done.txt"
grep -q "^6 jobs: 6 done" "$work/status-done.txt" || die "the library is not complete"
grep -E "^ *$stale_job +$stale_step +done .*took over from $holder" "$work/status-done.txt" >/dev/null ||
  die "--status does not show that $stale_job/$stale_step was taken over from $holder"
grep -q "$stale_job: $stale_step — took over the stale lease of $holder" "$work/logs/task-${array}_1.out" ||
  die "task 1's log does not show the takeover"

# The finished library is the one-machine library, byte for byte.
(cd "$work/reference" && ls *.btfraw *.shbtf *.btftiles) >"$work/reference.list"
(cd "$shared/lib" && ls *.btfraw *.shbtf *.btftiles) >"$work/library.list"
cmp -s "$work/reference.list" "$work/library.list" || die "the library holds other files than the reference"
while read -r file; do
  cmp "$work/reference/$file" "$shared/lib/$file" || die "$file differs from the one-machine run"
done <"$work/library.list"
left=$(find "$shared/lib" -name '.*' -type f; find "$shared/lib/.leases" -type f)
[[ -z $left ]] || die "leftovers in the library: $left"
say "PASSED: 6 jobs, 3 array tasks, task 1 killed and requeued, $(wc -l <"$work/library.list") outputs identical" \
    "to the one-machine run, in $((SECONDS - started)) s"
