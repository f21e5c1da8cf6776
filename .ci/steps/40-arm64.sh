#!/usr/bin/env bash
# CI step: ARM64, for real. Cross-compiles the core (raster/, scene/, FFRASTER_CORE_ONLY=ON)
# for aarch64 with Debian's crossbuild-essential-arm64 and arm64 libraries (multiarch, see
# cmake/aarch64-linux-gnu.cmake), then runs it under qemu-aarch64-static on several CPU
# models and fails unless, for every scene of reference/*.json and of
# tests/conformance/index.json, the colour bytes equal the x86 bytes exactly:
#   - reference scenes: the golden reference/NAME.png (its pixels, decoded on x86);
#   - conformance scenes (no goldens): the x86 build's own render with the same driver;
#   - every scene: the depth buffer equals the x86 render's too.
# The driver is tools/raw/render_raw.cpp (raw RGBA8 / uint32 depth, compared with cmp). It
# prints what the emulated CPU offers (NEON, SVE with its vector length, SVE2) and the
# target Highway's dynamic dispatch picks there (NEON, SVE2, SVE2_128 and SVE on the four
# models below), so the log says which SIMD kernels each CPU model ran. Then the core's
# GoogleTest subset (tests/core, with every per-target kernel test: Targets/*) runs under
# qemu on each CPU model of FFRASTER_ARM64_TEST_CPUS, and the per-target kernel tests alone
# on each of FFRASTER_ARM64_KERNEL_TEST_CPUS, so every target picked above has its kernels
# held to the portable path bit for bit (a target the model lacks reports a skip).
#
# CPU models (qemu 7.2 linux-user; note that its default CPU is `max`, not a NEON-only one):
#   cortex-a72                          ARMv8.0: NEON only
#   max                                 NEON, SVE and SVE2, 512-bit vectors
#   max,sve-default-vector-length=16    NEON, SVE and SVE2, 128-bit vectors
#   a64fx                               NEON and SVE (no SVE2), 512-bit vectors
# Environment: FFRASTER_ARM64_DIR (default build-arm64), FFRASTER_ARM64_CPUS,
# FFRASTER_ARM64_TEST_CPUS (default "cortex-a72 max"; empty skips the unit tests),
# FFRASTER_ARM64_KERNEL_TEST_CPUS (default "max,sve-default-vector-length=16 a64fx"),
# FFRASTER_BUILD_DIR (the native build, default build: tools/setup.sh built it).
# It fails when it should: built with -ffp-contract=fast instead of off (GCC then fuses
# multiply-adds on aarch64), 35 of 36 scenes differed on cortex-a72 (measured when every
# aarch64 CPU ran the portable code); with the Highway kernels it caught a wrong NEON
# reduction in block marking and 512-bit SVE masked stores past a row in the rasterizer.
# Measured on the shared 2-core machine at load ~5: 7 min 14 s with an incremental cross
# build (renders 26-34 s per CPU model, unit tests 51-73 s per model).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
work=${FFRASTER_ARM64_DIR:-$root/build-arm64}
native=${FFRASTER_BUILD_DIR:-$root/build}
cpus=(${FFRASTER_ARM64_CPUS:-cortex-a72 max max,sve-default-vector-length=16 a64fx})
test_cpus=(${FFRASTER_ARM64_TEST_CPUS-cortex-a72 max})
kernel_test_cpus=(${FFRASTER_ARM64_KERNEL_TEST_CPUS-max,sve-default-vector-length=16 a64fx})
threads=2
start=$SECONDS
source tools/lib/apt.sh

install_cross_packages() {
  local sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  # arm64 packages are found only once the architecture is added (install_missing_packages
  # then updates the package lists, since they are missing).
  dpkg --print-foreign-architectures | grep -qx arm64 || "${sudo_cmd[@]}" dpkg --add-architecture arm64
  install_missing_packages qemu-user-static crossbuild-essential-arm64 libtbb-dev:arm64 libgtest-dev:arm64 libhwy-dev:arm64
}

build_cross() {
  echo "--- cross-compile the core for aarch64 into $work"
  cmake -S "$root" -B "$work" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/aarch64-linux-gnu.cmake" \
    -DFFRASTER_CORE_ONLY=ON -DCMAKE_BUILD_TYPE=Release >"$work/configure.log" ||
    { cat "$work/configure.log"; exit 2; }
  local targets=(ffraster_render_raw)
  [ $((${#test_cpus[@]} + ${#kernel_test_cpus[@]})) -eq 0 ] || targets+=(ffraster_core_tests)
  cmake --build "$work" -j "$(nproc)" --target "${targets[@]}" >"$work/build.log" 2>&1 ||
    { tail -40 "$work/build.log"; exit 2; }
  ! command -v file >/dev/null || file -b "$work/tools/raw/ffraster_render_raw" | sed "s/^/    /"
}

# The native (x86-64) driver: from the README's build (tools/setup.sh), configured if absent.
build_native() {
  if [ ! -f "$native/CMakeCache.txt" ]; then
    cmake -S "$root" -B "$native" -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$native" -j "$(nproc)" --target ffraster_render_raw >"$work/native-build.log" 2>&1 ||
    { tail -40 "$work/native-build.log"; exit 2; }
}

# Every scene the step checks: reference/*.json, then the conformance index's files. A
# conformance scene missing from the index fails the step (nothing is skipped unnoticed).
# Scenes with a "mesh" object or a "texture" are left out, by name on stderr: model files
# and texture images are read by io/ (Assimp, libpng, libjpeg), which the core build does
# not have. The textured path itself runs under qemu in the core tests (the sampler's
# fingerprint, every layout's textured draw per target: raster/texture_sampling_test.cpp,
# raster/textured_draw_test.cpp).
list_scenes() {
  local index=$root/tests/conformance/index.json listed file
  listed=$(grep -o '"file": *"[^"]*"' "$index" | sed 's/.*"\([^"]*\)"$/\1/')
  for file in "$root"/reference/*.json $(for f in $listed; do echo "$root/tests/conformance/$f"; done); do
    if grep -q '"shape": *"mesh"' "$file"; then
      echo "40-arm64: left out (reads a model file, io/ is not in the core): ${file#"$root"/}" >&2
    elif grep -q '"texture"' "$file"; then
      echo "40-arm64: left out (reads a texture image, io/ is not in the core): ${file#"$root"/}" >&2
    else
      echo "$file"
    fi
  done
  for file in "$root"/tests/conformance/*.json; do
    [ "$(basename "$file")" = index.json ] && continue
    grep -qx "$(basename "$file")" <<<"$listed" ||
      { echo "40-arm64: $file is not listed in $index" >&2; return 2; }
  done
}

key_of() {
  local rel=${1#"$root"/}
  rel=${rel%.json}
  echo "${rel//\//__}"
}

# The x86 bytes each aarch64 render must equal: the golden's pixels for a reference scene
# (and the native render must equal them too), the native render for a conformance scene.
expected_bytes() {
  local scene key golden
  mkdir -p "$work/out/x86"
  for scene in "${scenes[@]}"; do
    key=$(key_of "$scene")
    "$native/tools/raw/ffraster_render_raw" "$scene" "$work/out/x86/$key.rgba" "$work/out/x86/$key.depth" \
      --threads "$threads" >/dev/null
    golden=${scene%.json}.png
    if [[ $scene == "$root"/reference/* ]]; then
      "$native/tools/raw/ffraster_render_raw" --image "$golden" "$work/out/x86/$key.golden.rgba" >/dev/null
      cmp -s "$work/out/x86/$key.golden.rgba" "$work/out/x86/$key.rgba" ||
        { echo "40-arm64: the x86 render of $key differs from $golden" >&2; exit 1; }
      mv "$work/out/x86/$key.golden.rgba" "$work/out/x86/$key.rgba"  # compare with the golden's own bytes
    fi
  done
}

# Renders every scene on one emulated CPU model; prints mismatches, returns their count.
check_cpu() {
  local cpu=$1 dir=$work/out/${1//[,=]/_} scene key mismatches=0 line differs
  mkdir -p "$dir"
  for scene in "${scenes[@]}"; do
    key=$(key_of "$scene")
    line=$(timeout 600 qemu-aarch64-static -cpu "$cpu" "$work/tools/raw/ffraster_render_raw" \
      "$scene" "$dir/$key.rgba" "$dir/$key.depth" --threads "$threads") ||
      { echo "40-arm64: -cpu $cpu failed to render $scene" >&2; exit 2; }
    differs=""
    cmp -s "$dir/$key.rgba" "$work/out/x86/$key.rgba" || differs="colour"
    cmp -s "$dir/$key.depth" "$work/out/x86/$key.depth" || differs="${differs:+$differs and }depth"
    [ -z "$differs" ] || { echo "DIFFERS ($differs): $key on -cpu $cpu"; mismatches=$((mismatches + 1)); }
  done
  echo "    -cpu $cpu: ${line#*(}" | sed 's/)$//'
  echo "    -cpu $cpu: $(( ${#scenes[@]} - mismatches )) of ${#scenes[@]} scenes byte-identical to x86 ($((SECONDS - cpu_start)) s)"
  [ "$mismatches" -eq 0 ]
}

# The core tests matching a filter on one CPU model; the log is kept in $work. The time
# limit is generous: -cpu max emulates 512-bit SVE slowly, and the texture tests (every
# layout's textured draw per target) made the run over 1,200 s on a loaded 2-core machine.
run_core_tests() {
  local cpu=$1 log=$work/$2.${1//[,=]/_}.log filter=$3 status=0 cpu_start=$SECONDS
  timeout 2700 qemu-aarch64-static -cpu "$cpu" "$work/tests/core/ffraster_core_tests" --gtest_brief=1 \
    --gtest_filter="$filter" >"$log" 2>&1 || { tail -40 "$log"; status=1; }
  grep -E '^\[  (PASSED|FAILED|SKIPPED) ' "$log" | sed "s/^/    /"
  echo "    ($((SECONDS - cpu_start)) s)"
  return $status
}

main() {
  install_cross_packages
  mkdir -p "$work"
  rm -rf "$work/out"
  build_cross
  build_native
  mapfile -t scenes < <(list_scenes)
  echo "--- x86 bytes: ${#scenes[@]} scenes (goldens for reference/, native renders for conformance/)"
  expected_bytes
  local failed=0 cpu cpu_start
  for cpu in "${cpus[@]}"; do
    echo "--- aarch64 under qemu -cpu $cpu: ${#scenes[@]} scenes, --threads $threads"
    cpu_start=$SECONDS
    check_cpu "$cpu" || failed=1
  done
  for cpu in "${test_cpus[@]}"; do
    echo "--- core unit tests (tests/core) under qemu -cpu $cpu"
    run_core_tests "$cpu" core-tests '*' || failed=1
  done
  for cpu in "${kernel_test_cpus[@]}"; do
    echo "--- per-target kernel tests (tests/core, Targets/*) under qemu -cpu $cpu"
    run_core_tests "$cpu" kernel-tests 'Targets/*' || failed=1
  done
  if [ "$failed" -ne 0 ]; then
    echo "40-arm64: FAIL ($((SECONDS - start)) s)"
    exit 1
  fi
  echo "40-arm64: PASS: ${#scenes[@]} scenes x ${#cpus[@]} CPU models (${cpus[*]}) equal x86 byte for byte; core tests on ${test_cpus[*]:-none}; kernel tests on ${kernel_test_cpus[*]:-none} ($((SECONDS - start)) s)"
}

main "$@"
