#!/usr/bin/env bash
# Writes bench/hd_1m_mesh.ply, the mesh bench/hd_1m_mesh.json loads: hd_1m_torus.json's
# 1,048,576-triangle bumped torus exported as binary PLY (--export-mesh), so the two bench
# rows draw the same triangles, one generated and one read from a file.
# Usage: bench/make_1m_mesh.sh [build dir, default build]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build_dir/ffraster" render bench/hd_1m_torus.json -o "$out/unused.png" --export-mesh bench/hd_1m_mesh.ply -q
