#!/usr/bin/env bash
# Determinism matrix (docs/determinism.md): builds the ffraster tool with GCC (Release,
# -O3), Clang (Release, -O3) and GCC (Debug, -O0), renders every reference/*.json and
# tests/conformance/*.json scene (plus tests/conformance/probes/*.json) with each build at
# --threads 1, 2 and 3, and with the first build (GCC Release) at --threads 4 and 8 too, and
# fails unless every PNG is byte-identical (cmp) to the GCC Release, 1-thread render of the
# same scene. For the first few mismatches it prints the pixel statistics (`ffraster diff`).
#
# Usage: tools/determinism-check.sh            (from anywhere; needs gcc, clang, cmake)
#   FFRASTER_DET_DIR     work directory, default build-det/ (builds and renders go there)
#   FFRASTER_DET_BUILDS  which builds, default "gcc-release clang-release gcc-debug gcc-portable"
#                        (gcc-portable: -DFFRASTER_PORTABLE=ON, no FMA clones, no AVX2 loop)
#   FFRASTER_DET_THREADS thread counts, default "1 2 3"
#   FFRASTER_DET_EXTRA_THREADS more thread counts for the first build only, default "4 8"
#                        (more threads than this 2-core machine has: only the first build, so
#                        the step's time grows by about a tenth, not by two thirds)
# drawTriangles raises oneTBB's thread limit to --threads (tbb::global_control), so
# --threads 8 runs eight threads in the draw even on two cores (12 threads in the process
# during hd_4m's frames, checked with /proc/PID/task); a TBB warning on stderr would say
# otherwise and is shown once per build.
# Exit status: 0 all identical, 1 some render differs, 2 a build or render failed.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
work=${FFRASTER_DET_DIR:-$root/build-det}
builds=(${FFRASTER_DET_BUILDS:-gcc-release clang-release gcc-debug gcc-portable})
threads=(${FFRASTER_DET_THREADS:-1 2 3})
extra_threads=(${FFRASTER_DET_EXTRA_THREADS-4 8})
jobs=$(nproc)

# name -> "CC CXX CMAKE_BUILD_TYPE"
build_settings() {
  case "$1" in
    gcc-release) echo "gcc g++ Release OFF" ;;
    gcc-portable) echo "gcc g++ Release ON" ;;
    clang-release) echo "clang clang++ Release OFF" ;;
    gcc-debug) echo "gcc g++ Debug OFF" ;;
    clang-debug) echo "clang clang++ Debug OFF" ;;
    *) echo "determinism-check: unknown build '$1'" >&2; return 2 ;;
  esac
}

# Configures and builds only the tool (no tests, no oracle) into $work/<name>.
build_tool() {
  local name=$1 cc cxx type portable
  read -r cc cxx type portable <<<"$(build_settings "$name")"
  echo "--- build $name ($cxx, $type, portable paths only: $portable)"
  CC=$cc CXX=$cxx cmake -S "$root" -B "$work/$name" -DCMAKE_BUILD_TYPE="$type" -DFFRASTER_PORTABLE="$portable" \
    -DFFRASTER_BUILD_TESTS=OFF -DFFRASTER_BUILD_ORACLE=OFF >"$work/$name.configure.log" ||
    { cat "$work/$name.configure.log"; return 2; }
  cmake --build "$work/$name" --target ffraster -j "$jobs" >"$work/$name.build.log" 2>&1 ||
    { tail -40 "$work/$name.build.log"; return 2; }
}

scene_files() {
  ls "$root"/reference/*.json "$root"/tests/conformance/*.json "$root"/tests/conformance/probes/*.json 2>/dev/null |
    grep -v '/index\.json$'
}

# A short, unique output name for a scene: reference/x.json -> reference__x.
scene_key() {
  local rel=${1#"$root"/}
  rel=${rel%.json}
  echo "${rel//\//__}"
}

# The thread counts build $1 renders with: the common ones, plus the extra ones for the first.
threads_of() {
  echo "${threads[*]}"
  [ "$1" != "${builds[0]}" ] || echo "${extra_threads[*]}"
}

render_all() {
  local name=$1 scene t
  local -a counts
  read -r -d '' -a counts < <(threads_of "$name") || true
  mkdir -p "$work/out/$name"
  : >"$work/$name.render.log"
  echo "--- render with $name: ${#scenes[@]} scenes x threads ${counts[*]}"
  for scene in "${scenes[@]}"; do
    for t in "${counts[@]}"; do
      "$work/$name/ffraster" render "$scene" -o "$work/out/$name/$(scene_key "$scene").t$t.png" --threads "$t" \
        2>>"$work/$name.render.log" ||
        { cat "$work/$name.render.log" >&2; echo "determinism-check: $name failed to render $scene" >&2; return 2; }
    done
  done
  # TBB caps workers at the core count: on 2 cores --threads 3 runs 2 threads. Say so once.
  sort -u "$work/$name.render.log" | grep -v '^$' | sed 's/^/    stderr: /' || true
}

# Compares every render with the first build's first-thread-count render; prints mismatches.
compare_all() {
  local base_build=${builds[0]} base_t=${threads[0]} mismatches=0 total=0 scene key name t base other
  local -a counts
  for scene in "${scenes[@]}"; do
    key=$(scene_key "$scene")
    base=$work/out/$base_build/$key.t$base_t.png
    for name in "${builds[@]}"; do
      read -r -d '' -a counts < <(threads_of "$name") || true
      for t in "${counts[@]}"; do
        other=$work/out/$name/$key.t$t.png
        [ "$other" = "$base" ] && continue
        total=$((total + 1))
        if ! cmp -s "$base" "$other"; then
          mismatches=$((mismatches + 1))
          echo "DIFFERS: $key: $name --threads $t vs $base_build --threads $base_t"
          [ "$mismatches" -le 5 ] && "$work/$base_build/ffraster" diff "$base" "$other" | sed 's/^/    /' || true
        fi
      done
    done
  done
  echo "--- $((total - mismatches)) of $total renders byte-identical to $base_build --threads $base_t"
  [ "$mismatches" -eq 0 ]
}

main() {
  local start=$SECONDS name
  mkdir -p "$work"
  rm -rf "$work/out"
  mapfile -t scenes < <(scene_files)
  for name in "${builds[@]}"; do build_tool "$name" || exit 2; done
  for name in "${builds[@]}"; do render_all "$name" || exit 2; done
  if compare_all; then
    echo "determinism-check: PASS (${builds[*]}; threads ${threads[*]}; ${builds[0]} also ${extra_threads[*]:-none}; $((SECONDS - start)) s)"
  else
    echo "determinism-check: FAIL ($((SECONDS - start)) s)"
    exit 1
  fi
}

main "$@"
