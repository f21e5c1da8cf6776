#!/usr/bin/env bash
# One contiguous chunk of a turntable, as a render-farm task runs it:
#
#   tools/farm/render-chunk.sh SCENE.json OUT_DIR SEQUENCE_FIRST-SEQUENCE_LAST CHUNK_FIRST CHUNK_LAST
#
#   OpenCue:  ... render-chunk.sh scene.json /shared/out 1-240 #FRAME_START# #FRAME_END#
#   Deadline (CommandLine plugin): ... 1-240 <STARTFRAME> <ENDFRAME>
#   OpenJD / Deadline Cloud, a CHUNK[INT] parameter with rangeConstraint CONTIGUOUS:
#     {{Task.Param.Frame}} expands to "A-B"; pass A and B (or call ffraster with --frames {{Task.Param.Frame}}).
#
# The whole sequence is the orbit's range, so a chunk's cameras are the ones the whole
# turntable has (--orbit-range); --skip-existing makes a retried chunk finish the job.
set -euo pipefail
scene=$1 out=$2 sequence=$3 first=$4 last=$5
exec "${FFRASTER:-ffraster}" render "$scene" \
  -o "$out/beauty.####.png" --aovs "$out/aovs.####.exr" \
  --frames "$first-$last" --orbit-range "$sequence" --orbit "${FFRASTER_ORBIT:-360}" \
  --threads "${FFRASTER_THREADS:-0}" --skip-existing -q
