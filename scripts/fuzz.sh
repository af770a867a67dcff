#!/usr/bin/env bash
# Builds the loader fuzzers (tests/fuzz) with clang 14 in build/fuzz and runs each for a bounded
# time, starting from seed corpora the script generates (build/fuzz/corpus/TARGET). Exits
# non-zero when any fuzzer finds a crash, a hang, a leak or a sanitizer report; the input that
# did it is saved in build/fuzz/artifacts/.
#   SOFTGPU_FUZZ_SECONDS   seconds per fuzzer (default 60)
#   SOFTGPU_FUZZ_TARGETS   which fuzzers (default: fuzz_stb_image fuzz_exr fuzz_obj_mtl fuzz_gltf)
#   SOFTGPU_FUZZ_SEED      libFuzzer's random seed (default 1; "random" for a new one each run)
# A fixed seed fixes libFuzzer's choices from the same seed corpus (new inputs go to a fresh
# directory per run), but not where a time-bounded run gets: runs of one build on two machines
# have diverged. Looking further before CI does is a developer's run:
# SOFTGPU_FUZZ_SEED=random SOFTGPU_FUZZ_SECONDS=600 scripts/fuzz.sh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build/fuzz"
seconds=${SOFTGPU_FUZZ_SECONDS:-60}
seed=${SOFTGPU_FUZZ_SEED:-1}
[[ $seed == random ]] && seed=0  # libFuzzer: 0 picks a seed
[[ $seed =~ ^[0-9]+$ ]] || { echo "fuzz.sh: SOFTGPU_FUZZ_SEED must be a number or 'random', got '$seed'" >&2; exit 2; }
targets=(${SOFTGPU_FUZZ_TARGETS:-fuzz_stb_image fuzz_exr fuzz_obj_mtl fuzz_gltf})

# clang and its libFuzzer runtime, only for this script (the main build uses g++).
"$root/scripts/install-deps.sh" clang-14 libclang-rt-14-dev libopenexr-dev libpng-dev libjpeg62-turbo-dev libstb-dev libtinyobjloader-dev libtinygltf-dev cmake

cmake -S "$root/tests/fuzz" -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build "$build" -j2 --target "${targets[@]}" make_fuzz_seeds
"$build/make_fuzz_seeds" "$build/corpus"
mkdir -p "$build/artifacts"
# A private temporary directory (fuzz_obj_mtl writes its files there), removed at the end.
export TMPDIR=$(mktemp -d)
trap 'rm -rf "$TMPDIR"' EXIT

failed=()
for target in "${targets[@]}"; do
  echo "== $target for ${seconds}s (seed $seed)"
  # New inputs go to a directory of this run (the first one given); the seeds stay as generated.
  found="$TMPDIR/found-$target"
  mkdir -p "$found"
  # -timeout: an input taking 10 s is a hang; -rss_limit_mb: the loaders bound their memory well below.
  if ! "$build/$target" -seed="$seed" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$build/artifacts/$target-" "$found" "$build/corpus/$target" 2> "$build/$target.log"; then
    failed+=("$target")
    tail -n 40 "$build/$target.log"
  else
    grep -E "^stat::number_of_executed_units|^#[0-9]+.*DONE" "$build/$target.log" | tail -n 2 || true
  fi
done
if ((${#failed[@]})); then
  echo "fuzzers that failed: ${failed[*]} (inputs in $build/artifacts, logs in $build/*.log)"
  exit 1
fi
echo "all fuzzers ran ${seconds}s without a finding"
