#!/usr/bin/env bash
# CI step: the whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer.
#
# Contract: configures build-asan/ with -DFFRASTER_SANITIZE=ON (-fsanitize=address,undefined
# -fno-sanitize-recover=all, cmake/ffrasterSanitizers.cmake) and without the Mesa oracle
# (its leaks would drown ASan's report), builds, and runs ctest there; any sanitizer report
# aborts the test that hit it, so the step fails. Assumes tools/setup.sh has installed the
# dependencies (.ci/run runs it first). Override the directory with FFRASTER_ASAN_BUILD_DIR.
set -euo pipefail
cd "$(dirname "$0")/../.."

build_dir=${FFRASTER_ASAN_BUILD_DIR:-build-asan}
start=$(date +%s)
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFFRASTER_SANITIZE=ON -DFFRASTER_BUILD_ORACLE=OFF
cmake --build "$build_dir" -j "$(nproc)"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
echo "sanitizers: clean in $(( $(date +%s) - start )) s"
