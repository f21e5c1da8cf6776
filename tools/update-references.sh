#!/usr/bin/env bash
# Re-baselines the golden images: the one explicit command (docs/determinism.md). Builds
# the test binary, runs the golden tests with FFRASTER_UPDATE_REFERENCES=1 so that every
# reference/<name>.png whose render changed is rewritten (unchanged ones are not touched,
# so their bytes and timestamps stay), then lists the images this run rewrote (with
# their pixel statistics) and the uncommitted reference images git status reports.
# Review them (git diff --stat, the images themselves) and commit them deliberately.
#
# Usage: tools/update-references.sh    FFRASTER_BUILD_DIR selects the build (default build/)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${FFRASTER_BUILD_DIR:-build}

[ -f "$build_dir/CMakeCache.txt" ] || cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" --target ffraster_tests -j "$(nproc)"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
FFRASTER_UPDATE_REFERENCES=1 "$build_dir/tests/ffraster_tests" \
  --gtest_filter='Reference/GoldenImage.*' --gtest_brief=1 >"$log" 2>&1 || { cat "$log"; exit 1; }

echo "rewritten by this run:"
grep '^updated reference' "$log" | sed 's/^updated reference /  reference\//' || echo "  none: every golden image already matches"
echo "uncommitted reference images now (git status):"
git status --short --untracked-files=all -- reference/ | grep '\.png$' | sed 's/^/  /' || echo "  none"
