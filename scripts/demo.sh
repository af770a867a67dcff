#!/usr/bin/env bash
# Builds softgpu (Release) and renders the built-in default scene, the Utah teapot.
# Usage: scripts/demo.sh [OUTPUT.png]   (default: teapot.png in the current directory)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-teapot.png}
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build/release" -DCMAKE_BUILD_TYPE=Release -DSOFTGPU_BUILD_TESTS=OFF \
      -DSOFTGPU_BUILD_BENCH=OFF > /dev/null
cmake --build "$root/build/release" -j"$(nproc)" --target softgpu_cli
"$root/build/release/softgpu" render -o "$out"
echo "the softgpu program is $root/build/release/softgpu (try: softgpu render --help)"
