#!/usr/bin/env bash
# A tile-set library built by a Slurm job array: one array task per shard,
# all writing into one library folder on a shared file system.
#
#   mkdir -p logs
#   sbatch --array=0-15 scripts/cluster/btftile-batch.sbatch /shared/materials/jobs.json
#
# Each task runs `btftile batch` on the jobs whose name hashes to its shard
# (btftile reads SLURM_ARRAY_TASK_ID/_MIN/_MAX/_STEP/_COUNT itself); the
# array's size is the number of shards. Tasks may run in any order, on any
# nodes, and be preempted, requeued or killed: each step runs under a lease in
# <library>/.leases and finished steps are never redone, so a requeued task
# picks up where its predecessor stopped. `btftile batch JOBS --status` shows
# progress from any machine that mounts the library.
#
# Options below are defaults; sbatch options given on the command line win.
# On a GPU partition: sbatch --partition=gpu --gres=gpu:1 --export=ALL,BTFTILE_DEVICE=gpu ...
#SBATCH --job-name=btftile-batch
#SBATCH --output=logs/btftile-batch-%A_%a.out
#SBATCH --open-mode=append
#SBATCH --requeue
#SBATCH --time=04:00:00
#SBATCH --cpus-per-task=8
#SBATCH --mem=16G
#SBATCH --signal=B:TERM@120
set -euo pipefail

jobs=${1:?usage: sbatch --array=0-N scripts/cluster/btftile-batch.sbatch JOBS.json [btftile batch options]}
shift

# Environment knobs (sbatch passes the submitting shell's environment):
#   BTFTILE          the btftile binary (default: btftile on PATH)
#   BTFTILE_DEVICE   cpu, gpu or auto (default auto)
#   BTFTILE_EVENTS   a folder for per-task lease event logs (default: none)
btftile=${BTFTILE:-btftile}
device=${BTFTILE_DEVICE:-auto}
extra=()
if [[ -n ${BTFTILE_EVENTS:-} ]]; then
  mkdir -p "$BTFTILE_EVENTS"
  extra+=(--events "$BTFTILE_EVENTS/task-${SLURM_ARRAY_JOB_ID:-0}_${SLURM_ARRAY_TASK_ID:-0}.jsonl")
fi
# The steps' OpenMP threads stay within the task's CPUs.
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}

echo "btftile-batch: array task ${SLURM_ARRAY_TASK_ID:-?} of job ${SLURM_ARRAY_JOB_ID:-?}" \
     "on $(hostname), restart ${SLURM_RESTART_COUNT:-0}, $(date -Is)"
# exec: the signals Slurm sends (TERM at the time limit or on preemption)
# reach btftile, which gives back its lease before it exits.
exec "$btftile" batch "$jobs" --device "$device" ${extra[@]+"${extra[@]}"} "$@"
