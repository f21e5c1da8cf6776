#!/usr/bin/env bash
# CI step: a short libFuzzer run of the scene parser, of the whole render, of the mesh
# file readers and of the texture decoder.
#
# Contract: installs clang and libFuzzer's runtime (libclang-rt-14-dev) with apt-get if
# they are missing (Debian 12), builds fuzz/ into build-fuzz/ with clang, ASan and UBSan,
# and runs each target for FFRASTER_FUZZ_SECONDS (default 60) seconds, seeded with
# fuzz/corpus/scene/, reference/*.json and tests/conformance/*.json (the mesh file fuzzer:
# assimp-testmodels' PLY, OBJ, STL, glTF and GLB files and its invalid/ files, each with
# the byte that picks its extension in front, made here, not kept in git; the texture
# decoder: assimp-testmodels' PNG and JPEG images under 64 KiB). New inputs go to a
# scratch corpus under the build dir (the seed corpus in git is never modified). Any
# crash, sanitizer report, leak or timeout fails the step and leaves the reproducer
# (crash-*, timeout-*, ...) in build-fuzz/fuzz/artifacts/. Long runs: docs/bad-input.md.
set -euo pipefail
cd "$(dirname "$0")/../.."

seconds=${FFRASTER_FUZZ_SECONDS:-60}
build_dir=${FFRASTER_FUZZ_BUILD_DIR:-build-fuzz}

source tools/lib/apt.sh

# Seeds: the checked-in corpus plus every scene the project ships.
make_seed_dir() {
  local seeds=$1
  rm -rf "$seeds" && mkdir -p "$seeds"
  cp fuzz/corpus/scene/* "$seeds"/
  for f in reference/*.json tests/conformance/*.json; do cp "$f" "$seeds/$(echo "$f" | tr / _)"; done
}

# mesh_file_fuzzer's first byte picks the extension: 0 .ply, 1 .obj, 2 .stl, 3 .gltf, 4 .glb.
make_mesh_seed_dir() {
  local seeds=$1 models=/usr/share/assimp/models
  rm -rf "$seeds" && mkdir -p "$seeds"
  local byte=0
  for ext in ply obj stl gltf glb; do
    find "$models" -type f -size -256k -iname "*.$ext" | sort | while read -r f; do
      { printf "\\$(printf %o "$byte")"; cat "$f"; } > "$seeds/$ext-$(echo "${f#"$models"/}" | tr / _)"
    done
    byte=$((byte + 1))
  done
  for f in "$models"/invalid/*; do  # whatever their extension, offered to each reader
    for byte in 0 1 2 3 4; do { printf "\\$(printf %o "$byte")"; cat "$f"; } > "$seeds/invalid$byte-$(basename "$f")"; done
  done
}

# texture_file_fuzzer: the models' PNG and JPEG images, as they are.
make_texture_seed_dir() {
  local seeds=$1 models=/usr/share/assimp/models
  rm -rf "$seeds" && mkdir -p "$seeds"
  find "$models" -type f -size -64k \( -iname '*.png' -o -iname '*.jpg' -o -iname '*.jpeg' \) | sort |
    while read -r f; do cp "$f" "$seeds/$(echo "${f#"$models"/}" | tr '/ ' '__')"; done
}

run_fuzzer() {
  local name=$1 seeds=${2:-$build_dir/fuzz/seeds}
  local work="$build_dir/fuzz/corpus-$name"
  mkdir -p "$work" "$build_dir/fuzz/artifacts"
  echo "--- $name: ${seconds} s"
  "$build_dir/fuzz/$name" "$work" "$seeds" -max_total_time="$seconds" \
    -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$build_dir/fuzz/artifacts/$name-" 2>&1 | tail -n 15
  return "${PIPESTATUS[0]}"
}

install_missing_packages clang libclang-rt-14-dev assimp-testmodels
start=$(date +%s)
cmake -S . -B "$build_dir" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFFRASTER_BUILD_FUZZERS=ON -DFFRASTER_SANITIZE=ON -DFFRASTER_BUILD_TESTS=OFF -DFFRASTER_BUILD_ORACLE=OFF
cmake --build "$build_dir" -j "$(nproc)" --target scene_parser_fuzzer render_fuzzer mesh_file_fuzzer \
  texture_file_fuzzer
make_seed_dir "$build_dir/fuzz/seeds"
make_mesh_seed_dir "$build_dir/fuzz/mesh-seeds"
make_texture_seed_dir "$build_dir/fuzz/texture-seeds"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
run_fuzzer scene_parser_fuzzer
run_fuzzer render_fuzzer
# The formats ffraster reads itself, and binary STL: Assimp 5.2.5's glTF importers crash
# within minutes of fuzzing in ways no check before it catches yet (docs/bad-input.md).
FFRASTER_FUZZ_MESH_FORMATS=${FFRASTER_FUZZ_MESH_FORMATS:-ply,obj,stl} \
  LSAN_OPTIONS=suppressions=$PWD/fuzz/assimp-leaks.supp run_fuzzer mesh_file_fuzzer "$build_dir/fuzz/mesh-seeds"
run_fuzzer texture_file_fuzzer "$build_dir/fuzz/texture-seeds"
echo "fuzz: clean in $(( $(date +%s) - start )) s"
