#!/usr/bin/env bash
# The library as another project sees it: cmake --install into a fresh prefix, then a
# separate project finds it with find_package(ffraster), renders the default scene and
# must produce the golden image byte for byte.
set -euo pipefail
cd "$(dirname "$0")/../.."
prefix=$(mktemp -d /tmp/ffraster-prefix.XXXXXX)
consumer=$(mktemp -d /tmp/ffraster-consumer.XXXXXX)
cmake --install build --prefix "$prefix" > /dev/null
cmake -S tests/install_consumer -B "$consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$consumer" -j "$(nproc)" > /dev/null
"$consumer/render_default" reference/default_scene.json "$consumer/out.png"
build/ffraster diff "$consumer/out.png" reference/default_scene.png
echo "install: find_package(ffraster) consumer renders the default scene identically"
