#!/usr/bin/env bash
# bench/compare_llvmpipe.sh: whole-scene frame times of softgpu against Mesa's llvmpipe (through
# lpref, ../shared/anchors/lpref) on the same machine in the same session. Builds both, makes the
# synthetic scenes (bench/make_scenes.py) and the teapot OBJ (`softgpu export teapot`), then runs
# every scene at 1 and 2 threads, softgpu and lpref alternating (A B A B ...) for R rounds, each
# run a separate process under /usr/bin/time -v (peak RSS). Same triangles, camera (lpref's
# --auto-camera, passed to softgpu as explicit arguments), resolution, shading and depth test.
#
#   bench/compare_llvmpipe.sh                 # R=5 rounds of N=20 timed frames per run
#   R=1 N=3 bench/compare_llvmpipe.sh         # smoke test
#   SCENES="bunny layers" THREADS=2 bench/compare_llvmpipe.sh
#
# The helmet scenes (DamagedHelmet glTF at 1920x1080: helmet in pbr shading with the built-in sky,
# helmet_shadows in phong with its base color texture and a 2048-texel directional shadow map
# rendered every frame) run with softgpu alone (lpref has neither a PBR shader nor shadow maps)
# and get their own table with the per-stage breakdown.
#
# Environment: R, N, SCENES (bunny ogre tiny layers teapot textured helmet helmet_shadows), THREADS ("1 2"), MODELS (the
# shared models), LPREF_SRC, BUILD_DIR (softgpu's Release build, default build/bench-release),
# OUT (default build/bench). Prints a Markdown table on stdout; progress goes to stderr, every
# run's JSON line (its --stats / lpref line plus tool, scene, round, max_rss_kib) to
# $OUT/results.jsonl.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
R=${R:-5}
N=${N:-20}
SCENES=${SCENES:-"bunny ogre tiny layers teapot textured helmet helmet_shadows"}
THREADS=${THREADS:-"1 2"}
# shared/ sits next to the main checkout (../shared) or, from a worktree in wt/NAME, two up.
SHARED=$ROOT/../shared
[[ -d $SHARED || ! -d $ROOT/../../shared ]] || SHARED=$ROOT/../../shared
MODELS=${MODELS:-$SHARED/models}
LPREF_SRC=${LPREF_SRC:-$SHARED/anchors/lpref}
BUILD_DIR=${BUILD_DIR:-$ROOT/build/bench-release}
OUT=${OUT:-$ROOT/build/bench}

die() {
  echo "compare_llvmpipe.sh: error: $*" >&2
  exit 1
}
note() { echo "compare_llvmpipe.sh: $*" >&2; }

[[ $R =~ ^[1-9][0-9]*$ ]] || die "R (rounds) must be a positive integer, got '$R'"
[[ $N =~ ^[1-9][0-9]*$ ]] || die "N (timed frames per run) must be a positive integer, got '$N'"
for t in $THREADS; do [[ $t =~ ^[1-9][0-9]*$ ]] || die "THREADS must list positive integers, got '$THREADS'"; done
for s in $SCENES; do
  case $s in bunny | ogre | tiny | layers | teapot | textured | helmet | helmet_shadows) ;;
    *) die "unknown scene '$s' (bunny ogre tiny layers teapot textured helmet helmet_shadows)" ;; esac
done
[[ -d $LPREF_SRC ]] || die "lpref sources not found at $LPREF_SRC (set LPREF_SRC)"
command -v python3 >/dev/null || die "python3 is needed (scene generation and the table)"

# --- dependencies: softgpu's (scripts/install-deps.sh), lpref's and GNU time, only if missing
"$ROOT/scripts/install-deps.sh"
missing=()
for p in libosmesa6-dev libglm-dev libstb-dev time; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  note "installing missing packages: ${missing[*]}"
  sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
fi
[[ -x /usr/bin/time ]] || die "/usr/bin/time is missing (Debian package 'time')"

mkdir -p "$OUT/logs" "$OUT/img" "$OUT/scenes"

# --- builds (logs in $OUT/logs; their tail is shown when one fails)
build_step() {  # build_step NAME COMMAND...
  local log="$OUT/logs/build-$1.log"
  shift
  if ! "$@" >"$log" 2>&1; then
    tail -n 30 "$log" >&2
    die "building failed: $* (full log: $log)"
  fi
}
note "building lpref and softgpu (Release, $BUILD_DIR)"
LPREF_BUILD=$ROOT/build/lpref
build_step lpref make -C "$LPREF_SRC" BUILD="$LPREF_BUILD"
build_step softgpu-configure cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
build_step softgpu cmake --build "$BUILD_DIR" -j"$(nproc)" --target softgpu_cli
LPREF=$LPREF_BUILD/lpref
SOFTGPU=$BUILD_DIR/softgpu
[[ -x $LPREF ]] || die "no lpref binary at $LPREF after the build"
[[ -x $SOFTGPU ]] || die "no softgpu binary at $SOFTGPU after the build"

# --- scenes: the synthetic ones are regenerated only when make_scenes.py changed
if [[ ! -s $OUT/scenes/tiny.obj || ! -s $OUT/scenes/layers.obj || $ROOT/bench/make_scenes.py -nt $OUT/scenes/tiny.obj ]]; then
  note "generating tiny.obj and layers.obj"
  python3 "$ROOT/bench/make_scenes.py" "$OUT/scenes"
fi
"$SOFTGPU" export teapot -o "$OUT/scenes/teapot.obj" >/dev/null || die "softgpu export teapot failed"

# scene NAME -> OBJ, SIZE (WxH), SHADING, CLIP (1: clip-space positions, no camera), TEXTURE
# (the texture mode's image: sampled trilinear with repeat by both, mips from each one's generator)
scene() {
  TEXTURE="" SOFTGPU_ONLY=0 EXTRA=()
  case $1 in
    bunny) OBJ=$MODELS/stanford-bunny.obj SIZE=1920x1080 SHADING=phong CLIP=0 ;;
    ogre) OBJ=$MODELS/ogre.obj SIZE=1920x1080 SHADING=phong CLIP=0 ;;  # the largest mesh (124,008 triangles)
    tiny) OBJ=$OUT/scenes/tiny.obj SIZE=1920x1080 SHADING=unlit CLIP=1 ;;
    layers) OBJ=$OUT/scenes/layers.obj SIZE=3840x2160 SHADING=phong CLIP=1 ;;
    teapot) OBJ=$OUT/scenes/teapot.obj SIZE=1280x720 SHADING=phong CLIP=0 ;;
    textured) OBJ=$MODELS/spot.obj SIZE=1920x1080 SHADING=texture CLIP=0 TEXTURE=$MODELS/spot_texture.png ;;
    # glTF, framed by softgpu itself (no lpref camera: lpref reads OBJ only)
    helmet) OBJ=$MODELS/gltf/DamagedHelmet/DamagedHelmet.gltf SIZE=1920x1080 SHADING=pbr CLIP=0 SOFTGPU_ONLY=1 ;;
    helmet_shadows) OBJ=$MODELS/gltf/DamagedHelmet/DamagedHelmet.gltf SIZE=1920x1080 SHADING=phong CLIP=0 SOFTGPU_ONLY=1
      EXTRA=(--shadows on) ;;
  esac
  [[ -z $TEXTURE || -f $TEXTURE ]] || die "scene $1: texture $TEXTURE not found"
  [[ -f $OBJ ]] || die "scene $1: $OBJ not found (set MODELS for the shared models)"
}

# The camera of `lpref --auto-camera`, as the explicit arguments lpref prints for it.
declare -A CAMERA
for s in $SCENES; do
  scene "$s"
  if ((CLIP == 0 && SOFTGPU_ONLY == 0)); then
    CAMERA[$s]=$("$LPREF" camera --obj "$OBJ" 2>/dev/null |
      python3 -c 'import json, sys; print(json.load(sys.stdin)["args"])') || die "lpref camera --obj $OBJ failed"
  fi
done

# run_one TOOL SCENE ROUND THREADS: one process, its JSON line appended to results.jsonl
RESULTS=$OUT/results.jsonl
: >"$RESULTS"
run_one() {
  local tool=$1 name=$2 round=$3 threads=$4
  scene "$name"
  local w=${SIZE%x*} h=${SIZE#*x} base="$OUT/logs/$tool-$name-t$threads"
  local -a cmd cam
  if [[ $tool == softgpu ]]; then
    cmd=("$SOFTGPU" render "$OBJ" --size "$SIZE" --shading "$SHADING" --depth-test on --repeat "$N" --stats
      --threads "$threads" -o "$OUT/img/softgpu-$name.png" "${EXTRA[@]}")
    if ((CLIP)); then
      cmd+=(--clip-space)
    elif ((SOFTGPU_ONLY == 0)); then
      read -r -a cam <<<"${CAMERA[$name]}" && cmd+=("${cam[@]}")
    fi
  else
    cmd=("$LPREF" mesh --obj "$OBJ" --width "$w" --height "$h" --shading "$SHADING" --depth-test on --frames "$N"
      --threads "$threads" --out "$OUT/img/llvmpipe-$name.png")
    if ((CLIP)); then cmd+=(--clip-space); else cmd+=(--auto-camera); fi
  fi
  if [[ -n $TEXTURE ]]; then cmd+=(--texture "$TEXTURE" --filter trilinear --wrap repeat); fi
  if ! /usr/bin/time -v -o "$base.time" "${cmd[@]}" >"$base.out" 2>"$base.err"; then
    cat "$base.err" >&2
    die "$tool failed on scene $name ($threads threads): ${cmd[*]}"
  fi
  local rss json
  rss=$(awk -F': *' '/Maximum resident set size/ {print $2}' "$base.time")
  json=$(grep '^{' "$base.out" | tail -n 1) || true
  [[ -n $json && -n $rss ]] || die "$tool on scene $name printed no JSON line or no RSS (see $base.out, $base.time)"
  local camera=""
  ((CLIP || SOFTGPU_ONLY)) || camera=",\"camera_args\":\"${CAMERA[$name]}\""
  echo "{\"tool\":\"$tool\",\"scene\":\"$name\",\"round\":$round,\"threads_requested\":$threads,\"max_rss_kib\":$rss$camera,${json#\{}" >>"$RESULTS"
  local median
  median=$(grep -o '"median_ms":[0-9.]*' <<<"$json" | cut -d: -f2)
  note "round $round/$R  $name  threads $threads  $tool  median ${median} ms  (RSS $((rss / 1024)) MiB)"
}

# Each vCPU's speed at a fixed Python loop (ms, lower is faster): on this shared VM a vCPU
# whose host core runs someone else's work as well takes up to 1.8x as long as the other,
# and every run that lands on it with it, which the load average does not show.
probe_cpus() {
  local c out=""
  for ((c = 0; c < $(nproc); ++c)); do
    out+="cpu$c $(taskset -c "$c" python3 -c '
import time
start = time.perf_counter()
x = 0
for i in range(3000000): x += i ^ 7
print(round((time.perf_counter() - start) * 1000))') ms, "
  done
  echo "${out%, }"
}

note "R=$R rounds x N=$N frames; scenes: $SCENES; threads: $THREADS"
# The load average says how much else ran on this shared machine while we measured.
LOAD_BEFORE=$(cut -d' ' -f1-3 /proc/loadavg)
PROBE_BEFORE=$(probe_cpus)
# Which softgpu was measured: the commit, and whether the working tree differed from it.
REVISION=$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)
if [[ $REVISION != unknown && -n $(git -C "$ROOT" status --porcelain --untracked-files=no 2>/dev/null) ]]; then
  REVISION="$REVISION + uncommitted changes"
fi
for round in $(seq "$R"); do
  for s in $SCENES; do
    for t in $THREADS; do
      run_one softgpu "$s" "$round" "$t"
      scene "$s"
      ((SOFTGPU_ONLY)) || run_one llvmpipe "$s" "$round" "$t"
    done
  done
done

# --- the table: medians of the per-run medians; 1 -> 2 thread speedup and Amdahl's serial fraction
LOAD_AFTER=$(cut -d' ' -f1-3 /proc/loadavg)
PROBE_AFTER=$(probe_cpus)
python3 - "$RESULTS" "$R" "$N" "$LOAD_BEFORE" "$LOAD_AFTER" "$REVISION" "$PROBE_BEFORE" "$PROBE_AFTER" <<'PY'
import json, statistics, sys, subprocess
path, rounds, frames, load_before, load_after, revision, probe_before, probe_after = sys.argv[1:9]
rows = [json.loads(line) for line in open(path)]
scenes = list(dict.fromkeys(r["scene"] for r in rows))
threads = sorted({r["threads_requested"] for r in rows})

def runs(tool, scene, t):
    return [r for r in rows if r["tool"] == tool and r["scene"] == scene and r["threads_requested"] == t]

def med(tool, scene, t, field="median_ms"):
    values = [r[field] for r in runs(tool, scene, t) if field in r]
    return statistics.median(values) if values else float("nan")

def spread(tool, scene, t):
    values = [r["median_ms"] for r in runs(tool, scene, t)]
    return f"{min(values):.1f}–{max(values):.1f}"

def round_ratios(scene, t):
    """llvmpipe / softgpu of each round's two runs (they ran next to each other)."""
    by_round = {}
    for r in runs("softgpu", scene, t) + runs("llvmpipe", scene, t):
        by_round.setdefault(r["round"], {})[r["tool"]] = r["median_ms"]
    ratios = [v["llvmpipe"] / v["softgpu"] for v in by_round.values() if len(v) == 2 and v["softgpu"] > 0]
    return f"{min(ratios):.2f}–{max(ratios):.2f}" if ratios else "?"

def rss(tool, scene, t):
    return max(r["max_rss_kib"] for r in runs(tool, scene, t)) / 1024

cpu = subprocess.run(["sh", "-c", "lscpu | sed -n 's/^Model name: *//p'"], capture_output=True, text=True).stdout.strip()
first = {tool: next((r for r in rows if r["tool"] == tool), {}) for tool in ("softgpu", "llvmpipe")}
print(f"softgpu {revision} vs llvmpipe ({first['llvmpipe'].get('renderer', '?')}, {first['llvmpipe'].get('gl_version', '?')}); "
      f"CPU {cpu}, {first['llvmpipe'].get('cpus', '?')} CPUs; {rounds} rounds x {frames} timed frames per run "
      f"(after 1 warm-up), each run a separate process, the tools alternating. "
      f"Load average (1, 5, 15 min) before: {load_before}, after: {load_after}. "
      f"vCPU probe (a fixed Python loop; a vCPU much slower than another shares its host core): "
      f"before {probe_before}; after {probe_after}.")
print()
print("| scene | size | shading | triangles | threads | softgpu ms | llvmpipe ms | ratio (llvmpipe/softgpu) "
      "| ratio per round (min–max) | softgpu frontend / backend ms | softgpu runs (min–max) | llvmpipe runs (min–max) "
      "| peak RSS softgpu / llvmpipe (MiB) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for s in scenes:
    for t in threads:
        if not runs("softgpu", s, t) or not runs("llvmpipe", s, t):
            continue
        a, b = runs("softgpu", s, t)[0], runs("llvmpipe", s, t)[0]
        if a["triangles"] != b["triangles"]:
            print(f"WARNING: {s}: softgpu has {a['triangles']} triangles, llvmpipe {b['triangles']}", file=sys.stderr)
        sg, lp = med("softgpu", s, t), med("llvmpipe", s, t)
        print(f"| {s} | {a['width']}x{a['height']} | {a['shading']} | {a['triangles']:,} | {t} | {sg:.1f} | {lp:.1f} "
              f"| {lp / sg:.2f} | {round_ratios(s, t)} | {med('softgpu', s, t, 'frontend_ms'):.1f} / {med('softgpu', s, t, 'backend_ms'):.1f} "
              f"| {spread('softgpu', s, t)} | {spread('llvmpipe', s, t)} "
              f"| {rss('softgpu', s, t):.0f} / {rss('llvmpipe', s, t):.0f} |")

alone = [s for s in scenes if not any(r["tool"] == "llvmpipe" and r["scene"] == s for r in rows)]
if alone:
    print()
    print("softgpu alone (no equivalent lpref shader), with the per-stage breakdown (medians):")
    print()
    print("| scene | size | shading | triangles | threads | softgpu ms | frontend ms | backend ms | fragments shaded "
          "| draws | runs (min–max) | peak RSS (MiB) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for s in alone:
        for t in threads:
            if not runs("softgpu", s, t):
                continue
            a = runs("softgpu", s, t)[0]
            print(f"| {s} | {a['width']}x{a['height']} | {a['shading']} | {a['triangles']:,} | {t} "
                  f"| {med('softgpu', s, t):.1f} | {med('softgpu', s, t, 'frontend_ms'):.1f} "
                  f"| {med('softgpu', s, t, 'backend_ms'):.1f} | {a['fragments_shaded']:,} | {a.get('scene_draws', '?')} "
                  f"| {spread('softgpu', s, t)} | {rss('softgpu', s, t):.0f} |")

if 1 in threads and 2 in threads:
    print()
    print("1 -> 2 threads: speedup T1/T2, and the serial fraction s that Amdahl's law "
          "T2 = T1 (s + (1 - s) / 2) fits, s = 2 T2/T1 - 1 clamped to [0, 1].")
    print()
    print("| scene | softgpu speedup | llvmpipe speedup | softgpu serial fraction | llvmpipe serial fraction |")
    print("|---|---|---|---|---|")
    clamp = lambda x: min(1.0, max(0.0, x))
    for s in scenes:
        if s in alone:
            continue
        cells = []
        for tool in ("softgpu", "llvmpipe"):
            t1, t2 = med(tool, s, 1), med(tool, s, 2)
            cells.append((t1 / t2, clamp(2 * t2 / t1 - 1)))
        print(f"| {s} | {cells[0][0]:.2f} | {cells[1][0]:.2f} | {cells[0][1]:.2f} | {cells[1][1]:.2f} |")
print()
print(f"Raw JSON lines: {path}")
PY
