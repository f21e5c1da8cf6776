#!/usr/bin/env bash
# One big machine: a turntable in JOBS processes at once with GNU parallel, one shard each.
#
#   tools/farm/parallel-shards.sh SCENE.json OUT_DIR FIRST-LAST JOBS
#
# Each process draws with one thread and writes its own frames; JOBS = the number of cores
# keeps every core busy with encoding as well as drawing. --halt now,fail=1 stops the others
# at the first failure; its exit status is the failed process's.
set -euo pipefail
scene=$1 out=$2 frames=$3 jobs=$4
seq 0 $((jobs - 1)) | parallel --jobs "$jobs" --halt now,fail=1 \
  "${FFRASTER:-ffraster}" render "$scene" -o "'$out/beauty.####.png'" --aovs "'$out/aovs.####.exr'" \
  --frames "$frames" --orbit 360 --shard "{}/$jobs" --threads 1 --skip-existing -q
