#!/usr/bin/env bash
# Slurm job array: one turntable (beauty PNG + AOV EXR per frame), shard I of N per array task.
#
#   sbatch --array=0-$((N - 1)) tools/farm/slurm-array.sh SCENE.json OUT_DIR FIRST-LAST [DEGREES]
#
# OUT_DIR must be on a file system every node sees (NFS, Lustre, GPFS, CephFS). Each task
# renders the frames f of FIRST-LAST with (f - FIRST) % N == I and writes each file
# atomically, so tasks share nothing but that directory. --skip-existing makes re-running a
# task, or the whole array, harmless: it renders only frames that are missing, damaged or
# made from another scene. To resubmit some tasks only (`sbatch --array=2,5 ...`), pin N:
# Slurm then counts only the tasks submitted, so pass --export=ALL,FFRASTER_SHARDS=N.
# Exit status (README "Exit status"): 0 done; 2 bad input, do not retry; 3 I/O failure and
# 128 + N signal (143: cancelled, timed out, preempted): resubmit the task.
#SBATCH --job-name=ffraster
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
scene=$1 out=$2 frames=$3 degrees=${4:-360}
shards=${FFRASTER_SHARDS:-$SLURM_ARRAY_TASK_COUNT}
exec "${FFRASTER:-ffraster}" render "$scene" \
  -o "$out/beauty.####.png" --aovs "$out/aovs.####.exr" \
  --frames "$frames" --orbit "$degrees" \
  --shard "$SLURM_ARRAY_TASK_ID/$shards" \
  --threads "${SLURM_CPUS_PER_TASK:-0}" --skip-existing -q
