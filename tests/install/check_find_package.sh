#!/usr/bin/env bash
# Installs softgpu from a build tree into a temporary prefix, builds examples/hello_triangle
# against it with find_package(softgpu), and runs it.
# Usage: check_find_package.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > /dev/null
cmake -S "$source/examples/hello_triangle" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$work/example" -j2 > /dev/null
"$work/example/hello_triangle" "$work/triangle.ppm"
head -c 2 "$work/triangle.ppm" | grep -q P6
