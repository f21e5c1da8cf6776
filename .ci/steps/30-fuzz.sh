#!/usr/bin/env bash
# CI step: a short libFuzzer run of the scene parser and of the whole render.
#
# Contract: installs clang and libFuzzer's runtime (libclang-rt-14-dev) with apt-get if
# they are missing (Debian 12), builds fuzz/ into build-fuzz/ with clang, ASan and UBSan,
# and runs each target for FFRASTER_FUZZ_SECONDS (default 60) seconds, seeded with
# fuzz/corpus/scene/, reference/*.json and tests/conformance/*.json. New inputs go to a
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

run_fuzzer() {
  local name=$1
  local work="$build_dir/fuzz/corpus-$name"
  mkdir -p "$work" "$build_dir/fuzz/artifacts"
  echo "--- $name: ${seconds} s"
  "$build_dir/fuzz/$name" "$work" "$build_dir/fuzz/seeds" -max_total_time="$seconds" \
    -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$build_dir/fuzz/artifacts/$name-" 2>&1 | tail -n 15
  return "${PIPESTATUS[0]}"
}

install_missing_packages clang libclang-rt-14-dev
start=$(date +%s)
cmake -S . -B "$build_dir" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFFRASTER_BUILD_FUZZERS=ON -DFFRASTER_SANITIZE=ON -DFFRASTER_BUILD_TESTS=OFF -DFFRASTER_BUILD_ORACLE=OFF
cmake --build "$build_dir" -j "$(nproc)" --target scene_parser_fuzzer render_fuzzer
make_seed_dir "$build_dir/fuzz/seeds"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
run_fuzzer scene_parser_fuzzer
run_fuzzer render_fuzzer
echo "fuzz: clean in $(( $(date +%s) - start )) s"
