#!/usr/bin/env bash
# Sets ffraster up on a Debian 12 machine: installs the build and test dependencies from
# Debian's archive (apt-get, as root or through sudo), then configures and builds into
# build/ (the tool lands at build/ffraster). Safe to run again; it only rebuilds.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake g++ make pkg-config ca-certificates
  libglm-dev libtbb-dev libhwy-dev nlohmann-json3-dev libcli11-dev nettle-dev libdeflate-dev
  libopenimageio-dev openimageio-tools libopenexr-dev openexr libpng-dev zlib1g-dev
  libjpeg-dev                       # texture images: libjpeg-turbo (io/texture_file.cpp)
  libassimp-dev                     # model files: glTF, GLB, binary STL (io/mesh_file.cpp)
  libgtest-dev libgmock-dev
  assimp-testmodels                 # test-only: real and broken models (/usr/share/assimp/models)
  libosmesa6-dev libglu1-mesa-dev   # test-only: the OpenGL oracle (Mesa llvmpipe)
  python3-dev pybind11-dev python3-pybind11 python3-numpy   # the Python module (python/)
  python3-pytest python3-opengl     # test-only: its pytest suite; bench/pyopengl_osmesa.py
  libembree-dev                     # bench-only: depth + normals against Intel Embree (bench/embree_bench.cpp)
)
source tools/lib/apt.sh
install_missing_packages "${packages[@]}"

build_dir=${FFRASTER_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release ${FFRASTER_CMAKE_ARGS:-}
cmake --build "$build_dir" -j "$(nproc)"
