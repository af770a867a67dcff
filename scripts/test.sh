#!/usr/bin/env bash
# Builds everything (RelWithDebInfo) and runs every test through CTest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build/test"
"$root/scripts/install-deps.sh"
# -g1 (line tables: file and line in backtraces and sanitizer reports) instead of -g: full
# debug info of the inlined fragment kernels more than doubles their compile time.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" > /dev/null
cmake --build "$build" -j"$(nproc)"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
