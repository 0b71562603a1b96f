#!/usr/bin/env bash
# README "Embree comparison": umbra bench on the GPU and on the CPU reference, and
# umbra_embree_bench, one after another on each scene of scenes/bench/, as one Markdown
# table. Run from anywhere after
#
#   cmake --preset default && cmake --build build/default --target umbra bench-meshes
#   cmake --preset bench && cmake --build --preset bench
#
# bash tests/bench/compare_embree.sh [SCENE.json ...]   (default: scenes/bench/*.json)
# FRAMES (5) and WARMUP (1) apply to all three; THREADS (default: every core) to the CPU
# reference, to Embree and, through LP_NUM_THREADS, to lavapipe. PACKETS=1 adds a column:
# Embree's 8-wide packets (rtcIntersect8 / rtcOccluded8), a second figure. ROUNDS (1) runs
# the three that many times, one after another, and keeps each one's fastest run: on a
# machine that others share, the least disturbed.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
umbra="${UMBRA:-$root/build/default/umbra}"
embree_bench="${EMBREE_BENCH:-$root/build/bench/tests/bench/umbra_embree_bench}"
frames="${FRAMES:-5}"
warmup="${WARMUP:-1}"
threads="${THREADS:-$(nproc)}"
rounds="${ROUNDS:-1}"
packets=()
if [ "${PACKETS:-0}" = 1 ]; then packets=(--packets); fi

for program in "$umbra" "$embree_bench"; do
  if [ ! -x "$program" ]; then
    echo "compare_embree: $program is not built (see the top of $0)" >&2
    exit 2
  fi
done

if [ $# -gt 0 ]; then
  scenes=("$@")
else
  # The README's order (small to large), then any other scene of the folder.
  scenes=()
  for name in spheres bumpy-10k bumpy-100k bumpy-1m toycar; do
    if [ -f "$root/scenes/bench/$name.json" ]; then scenes+=("$root/scenes/bench/$name.json"); fi
  done
  for scene in "$root"/scenes/bench/*.json; do
    case " ${scenes[*]} " in *" $scene "*) ;; *) scenes+=("$scene") ;; esac
  done
fi

export LP_NUM_THREADS="$threads"
common=(--frames "$frames" --warmup "$warmup")
results="$(mktemp -d)"
trap 'rm -rf "$results"' EXIT

# run OUTPUT COMMAND...: the command's JSON into OUTPUT; its own error line, and a hint, if
# it fails.
run() {
  local output="$1"
  shift
  if ! "$@" >"$output"; then
    echo "compare_embree: failed: $* (a missing mesh? cmake --build build/default" \
         "--target bench-meshes writes those of scenes/bench/)" >&2
    exit 1
  fi
}

for round in $(seq 1 "$rounds"); do
  for scene in "${scenes[@]}"; do
    name="$(basename "$scene" .json)"
    echo "compare_embree: round $round of $rounds: $name" >&2
    run "$results/$name.gpu.$round.json" \
      "$umbra" bench "$scene" --backend gpu --json -q "${common[@]}"
    run "$results/$name.cpu.$round.json" \
      "$umbra" bench "$scene" --backend cpu --json -q --threads "$threads" "${common[@]}"
    run "$results/$name.embree.$round.json" \
      "$embree_bench" "$scene" --json -q --threads "$threads" "${common[@]}" "${packets[@]}"
  done
done

python3 - "$results" "$frames" "$warmup" "$threads" "$rounds" "${scenes[@]}" <<'EOF'
import json, os, sys

results, frames, warmup, threads, rounds = sys.argv[1:6]
scenes = sys.argv[6:]

def mrays(run, kind):
    return run["single"]["mraysPerSecond"] if kind == "embree" else run["variants"][0]["mraysPerSecond"]

def load(name, kind):
    """The fastest of the rounds' runs."""
    runs = []
    for round in range(1, int(rounds) + 1):
        with open(os.path.join(results, f"{name}.{kind}.{round}.json")) as f:
            runs.append(json.load(f))
    return max(runs, key=lambda run: mrays(run, kind))

best = f", the fastest of {rounds} rounds" if int(rounds) > 1 else ""
print(f"{frames} frames after {warmup} warm-up, medians{best}; {threads} threads for the CPU reference, "
      "Embree and lavapipe; umbra GPU: shader time; ÷ Embree: Mrays/s over Embree's single-ray; "
      "build: the BVH, Embree's high quality and umbra's")
print()
packets = "packet8" in load(os.path.splitext(os.path.basename(scenes[0]))[0], "embree")
print("| scene | rays/frame | umbra GPU ms | Mrays/s | ÷ Embree | umbra CPU ms | Mrays/s | ÷ Embree "
      "| Embree ms | Mrays/s | Embree build ms | umbra build ms |" + (" Embree 8-wide ms | Mrays/s |" if packets else ""))
print("|---|---|---|---|---|---|---|---|---|---|---|---|" + ("---|---|" if packets else ""))
for scene in scenes:
    name = os.path.splitext(os.path.basename(scene))[0]
    gpu = load(name, "gpu")["variants"][0]
    cpu_run = load(name, "cpu")
    cpu = cpu_run["variants"][0]
    embree = load(name, "embree")
    single = embree["single"]
    # The CPU reference's count, and how far the others are from it where float rounding
    # flips a hit or a light's L · N > 0 (README "Benchmarks").
    rays = f"{cpu['rays']:,}"
    apart = [f"{who} {n - cpu['rays']:+d}" for who, n in (("GPU", gpu["rays"]), ("Embree", single["rays"]))
             if n != cpu["rays"]]
    if apart:
        rays += " (" + ", ".join(apart) + ")"
    reference = single["mraysPerSecond"]
    print(f"| {name} | {rays} "
          f"| {gpu['shaderMs']['median']:.1f} | {gpu['mraysPerSecond']:.2f} | {gpu['mraysPerSecond'] / reference:.3f} "
          f"| {cpu['frameMs']['median']:.1f} | {cpu['mraysPerSecond']:.2f} | {cpu['mraysPerSecond'] / reference:.3f} "
          f"| {single['frameMs']['median']:.1f} | {reference:.2f} | {embree['buildMs']:.1f} "
          f"| {cpu_run['bvh']['buildMs']:.1f} |"
          + (f" {embree['packet8']['frameMs']['median']:.1f} | {embree['packet8']['mraysPerSecond']:.2f} |"
             if packets else ""))
EOF
