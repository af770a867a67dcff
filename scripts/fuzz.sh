#!/usr/bin/env bash
# Builds the loader fuzzers (tests/fuzz) with clang 14 in build/fuzz and runs each for a fixed
# number of inputs, starting from seed corpora the script generates (build/fuzz/corpus/TARGET).
# Exits non-zero when any fuzzer finds a crash, a hang, a leak or a sanitizer report; the input
# that did it is saved in build/fuzz/artifacts/.
#   SOFTGPU_FUZZ_RUNS      inputs per fuzzer (default: each fuzzer's count below, about a minute
#                          each on a 2-core machine like CI's)
#   SOFTGPU_FUZZ_SECONDS   a time bound per fuzzer instead of a count (for exploring)
#   SOFTGPU_FUZZ_TARGETS   which fuzzers (default: fuzz_stb_image fuzz_exr fuzz_obj_mtl fuzz_gltf)
#   SOFTGPU_FUZZ_SEED      libFuzzer's random seed (default 1; "random" for a new one each run)
# Reproducible by default: libFuzzer's comparison tracing records pointer values, so a run is
# only repeatable where every address is. Hence a fixed seed and count, address randomization
# off, no corpus reloading, a binary that does not depend on the checkout's path (see
# tests/fuzz/CMakeLists.txt), and each fuzzer started in a fixed directory with relative paths
# and a fixed environment (argv and the environment lie on the stack). A run here then tries
# exactly the inputs CI will. Looking further is a developer's run:
#   SOFTGPU_FUZZ_SEED=random SOFTGPU_FUZZ_SECONDS=600 scripts/fuzz.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build/fuzz"
seed=${SOFTGPU_FUZZ_SEED:-1}
[[ $seed == random ]] && seed=0  # libFuzzer: 0 picks a seed
[[ $seed =~ ^[0-9]+$ ]] || { echo "fuzz.sh: SOFTGPU_FUZZ_SEED must be a number or 'random', got '$seed'" >&2; exit 2; }
for v in SOFTGPU_FUZZ_RUNS SOFTGPU_FUZZ_SECONDS; do
  [[ -z ${!v:-} || ${!v} =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: $v must be a positive number, got '${!v}'" >&2; exit 2; }
done
targets=(${SOFTGPU_FUZZ_TARGETS:-fuzz_stb_image fuzz_exr fuzz_obj_mtl fuzz_gltf})
# Inputs per fuzzer: each runs at its own speed (EXR decoding is slow, stb's images fast).
declare -A runs=([fuzz_stb_image]=200000 [fuzz_exr]=5000 [fuzz_obj_mtl]=100000 [fuzz_gltf]=100000)

# clang and its libFuzzer runtime, only for this script (the main build uses g++).
"$root/scripts/install-deps.sh" clang-14 libclang-rt-14-dev libopenexr-dev libpng-dev libjpeg62-turbo-dev libstb-dev libtinyobjloader-dev libtinygltf-dev cmake

cmake -S "$root/tests/fuzz" -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build "$build" -j2 --target "${targets[@]}" make_fuzz_seeds
# The seeds anew each time: nothing of an earlier run may change where this one starts.
rm -rf "$build/corpus"
"$build/make_fuzz_seeds" "$build/corpus"
mkdir -p "$build/artifacts"
# A fixed temporary directory (fuzz_obj_mtl and fuzz_gltf write their files there), emptied
# before and after; runs from other checkouts wait for it.
export TMPDIR=/tmp/softgpu-fuzz
exec 9> "$TMPDIR.lock"
flock 9
rm -rf "$TMPDIR"
mkdir -p "$TMPDIR"
trap 'rm -rf "$TMPDIR"' EXIT
norandom=()
if setarch "$(uname -m)" -R true 2>/dev/null; then
  norandom=("$(command -v setarch)" "$(uname -m)" -R)
else
  echo "fuzz.sh: cannot turn address randomization off (setarch -R); runs may differ from other machines'"
fi

failed=()
for target in "${targets[@]}"; do
  if [[ -n ${SOFTGPU_FUZZ_SECONDS:-} ]]; then
    bound=(-max_total_time="$SOFTGPU_FUZZ_SECONDS") what="${SOFTGPU_FUZZ_SECONDS}s"
  else
    count=${SOFTGPU_FUZZ_RUNS:-${runs[$target]:-100000}}
    bound=(-runs="$count") what="$count inputs"
  fi
  echo "== $target: $what (seed $seed)"
  # The fuzzer, its seeds and a directory for new inputs (the first one given, so the seeds stay
  # as generated) side by side in $TMPDIR, where it runs.
  cp "$build/$target" "$TMPDIR/$target"
  rm -rf "$TMPDIR/seeds-$target" "$TMPDIR/found-$target" "$TMPDIR/artifacts"
  cp -r "$build/corpus/$target" "$TMPDIR/seeds-$target"
  mkdir -p "$TMPDIR/found-$target" "$TMPDIR/artifacts"
  # -timeout: an input taking 10 s is a hang; -rss_limit_mb: the loaders bound their memory well below.
  status=0
  (cd "$TMPDIR" && env -i PATH=/usr/bin:/bin TMPDIR="$TMPDIR" "${norandom[@]}" "./$target" -seed="$seed" "${bound[@]}" \
     -reload=0 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="artifacts/$target-" \
     "found-$target" "seeds-$target") 2> "$build/$target.log" || status=$?
  cp -r "$TMPDIR/artifacts/." "$build/artifacts/"
  if ((status)); then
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
echo "all fuzzers ran without a finding"
