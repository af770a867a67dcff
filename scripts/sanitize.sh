#!/usr/bin/env bash
# Builds the unit tests with sanitizers and runs them:
#   address,undefined: every unit test (softgpu_tests);
#   thread: the tests that render with several worker threads, built alone as
#           softgpu_thread_tests: PipelineApi.Thread* (compares 1, 2, 3 and 8 threads),
#           PipelineAllocation (renders with 2), PipelineHiddenSurface (1 to 3),
#           BinFlush (mid-pass backend runs, 1 and 3 threads) and RuntimeThreadPool (the
#           workers' spin and sleep).
# The llvmpipe oracle and CLI tests run in scripts/test.sh only: OSMesa's own allocations
# are not ours to check, and the CLI tests exercise the same library code.
# Usage: scripts/sanitize.sh [address|thread]...   (default: both)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
kinds=("$@")
((${#kinds[@]})) || kinds=(address thread)
for kind in "${kinds[@]}"; do
  case "$kind" in
    address) flags="address,undefined"; target=softgpu_tests; filter="*" ;;
    thread) flags="thread"; target=softgpu_thread_tests
            filter="PipelineApi.Thread*:PipelineAllocation.*:PipelineHiddenSurface.*:BinFlush.*:RuntimeThreadPool.*" ;;
    *) echo "sanitize.sh: unknown sanitizer '$kind' (address or thread)" >&2; exit 2 ;;
  esac
  build="$root/build/sanitize-$kind"
  # -g1: line tables are all the reports need (see scripts/test.sh).
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
        -DSOFTGPU_SANITIZE="$flags" \
        -DSOFTGPU_BUILD_BENCH=OFF > /dev/null
  cmake --build "$build" -j"$(nproc)" --target "$target"
  echo "== $target under -fsanitize=$flags (filter $filter)"
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 TSAN_OPTIONS=halt_on_error=1 \
    "$build/tests/$target" --gtest_filter="$filter" --gtest_brief=1
done
