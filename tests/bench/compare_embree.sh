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
# reference, to Embree and, through LP_NUM_THREADS, to lavapipe.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
umbra="${UMBRA:-$root/build/default/umbra}"
embree_bench="${EMBREE_BENCH:-$root/build/bench/tests/bench/umbra_embree_bench}"
frames="${FRAMES:-5}"
warmup="${WARMUP:-1}"
threads="${THREADS:-$(nproc)}"

for program in "$umbra" "$embree_bench"; do
  if [ ! -x "$program" ]; then
    echo "compare_embree: $program is not built (see the top of $0)" >&2
    exit 2
  fi
done

if [ $# -gt 0 ]; then
  scenes=("$@")
else
  scenes=("$root"/scenes/bench/*.json)
fi

export LP_NUM_THREADS="$threads"
common=(--frames "$frames" --warmup "$warmup")
results="$(mktemp -d)"
trap 'rm -rf "$results"' EXIT

for scene in "${scenes[@]}"; do
  name="$(basename "$scene" .json)"
  echo "compare_embree: $name" >&2
  "$umbra" bench "$scene" --backend gpu --json -q "${common[@]}" >"$results/$name.gpu.json"
  "$umbra" bench "$scene" --backend cpu --json -q --threads "$threads" "${common[@]}" \
    >"$results/$name.cpu.json"
  "$embree_bench" "$scene" --json -q --threads "$threads" "${common[@]}" >"$results/$name.embree.json"
done

python3 - "$results" "$frames" "$warmup" "$threads" "${scenes[@]}" <<'EOF'
import json, os, sys

results, frames, warmup, threads, scenes = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:]

def load(name, kind):
    with open(os.path.join(results, f"{name}.{kind}.json")) as f:
        return json.load(f)

print(f"{frames} frames after {warmup} warm-up, medians; {threads} threads for the CPU reference, "
      "Embree and lavapipe; umbra GPU: shader time; ÷ Embree: Mrays/s over Embree's")
print()
print("| scene | rays/frame | umbra GPU ms | Mrays/s | ÷ Embree | umbra CPU ms | Mrays/s | ÷ Embree "
      "| Embree ms | Mrays/s | Embree build ms |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for scene in scenes:
    name = os.path.splitext(os.path.basename(scene))[0]
    gpu = load(name, "gpu")["variants"][0]
    cpu = load(name, "cpu")["variants"][0]
    embree = load(name, "embree")
    single = embree["single"]
    counts = sorted({gpu["rays"], cpu["rays"], single["rays"]})
    rays = " / ".join(f"{n:,}" for n in counts)  # more than one where float rounding differs
    reference = single["mraysPerSecond"]
    print(f"| {name} | {rays} "
          f"| {gpu['shaderMs']['median']:.1f} | {gpu['mraysPerSecond']:.2f} | {gpu['mraysPerSecond'] / reference:.3f} "
          f"| {cpu['frameMs']['median']:.1f} | {cpu['mraysPerSecond']:.2f} | {cpu['mraysPerSecond'] / reference:.3f} "
          f"| {single['frameMs']['median']:.1f} | {reference:.2f} | {embree['buildMs']:.1f} |")
EOF
