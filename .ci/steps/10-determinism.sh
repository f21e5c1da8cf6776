#!/usr/bin/env bash
# CI step: the determinism matrix (tools/determinism-check.sh): GCC Release, Clang Release
# and GCC Debug (-O0) builds render every reference and conformance scene at --threads 1,
# 2 and 3; any byte that differs fails the step. Installs clang on a fresh Debian 12
# machine the way tools/setup.sh installs the rest (apt-get, as root or through sudo).
# Measured: 10 min 23 s wall on a 2-core machine shared with other builds (5 min 50 s CPU),
# so about 3-5 minutes on 2 idle cores; most of it is the three builds.
set -euo pipefail
cd "$(dirname "$0")/../.."

source tools/lib/apt.sh
install_missing_packages clang

bash tools/determinism-check.sh
