#!/usr/bin/env bash
# A list of scenes (a regression suite): GNU parallel hands each process a batch of scene
# files, which it renders one after the other without paying the start-up again.
#
#   tools/farm/parallel-scenes.sh LIST_OF_SCENE_FILES OUT_DIR JOBS [SCENES_PER_PROCESS]
#
# OUT_DIR/<stem>.png for every scene (stems must differ); the run stops at the first failure.
set -euo pipefail
list=$1 out=$2 jobs=$3 batch=${4:-16}
parallel --jobs "$jobs" -n "$batch" --halt now,fail=1 \
  "${FFRASTER:-ffraster}" render {} -o "'$out/{name}.png'" --threads 1 --skip-existing -q < "$list"
