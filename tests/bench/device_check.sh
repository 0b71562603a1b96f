#!/usr/bin/env bash
# README "Benchmarks", real hardware: the scenes of scenes/bench/ on whatever Vulkan device
# the machine has, as `umbra bench` tables (device, driver, frame, upload, shader and
# read-back medians, rays per frame, Mrays/s), and the issue's target case: bumpy-1m at
# 1920x1080 with its 2 lights. Needs nothing but bash and what it is given: a machine
# without a compiler gets a prepared folder,
#
#   mkdir -p build/device
#   strip -o build/device/umbra build/default/umbra
#   cp build/default/umbra_bench_meshes build/device/
#   cp /usr/lib/x86_64-linux-gnu/libvulkan.so.1 build/device/   # if it may lack a loader
#
# carried with the working tree, and runs   bash tests/bench/device_check.sh
#
# UMBRA (default: build/device/umbra, else build/default/umbra) and BENCH_MESHES (beside
# it: umbra_bench_meshes) name the programs; FRAMES (10) and WARMUP (2) apply to every
# scene; DEVICE picks `umbra devices`' index (default: umbra's choice, a discrete GPU
# first). The generated meshes are written into scenes/bench/meshes/ if missing.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ -z "${UMBRA:-}" ]; then
  UMBRA="$root/build/device/umbra"
  [ -x "$UMBRA" ] || UMBRA="$root/build/default/umbra"
fi
bench_meshes="${BENCH_MESHES:-$(dirname "$UMBRA")/umbra_bench_meshes}"
frames="${FRAMES:-10}"
warmup="${WARMUP:-2}"
device=()
if [ -n "${DEVICE:-}" ]; then device=(--device "$DEVICE"); fi
# A loader carried beside umbra is used only where the machine has none of its own.
if [ -f "$(dirname "$UMBRA")/libvulkan.so.1" ] && ! ldconfig -p 2>/dev/null | grep -q libvulkan.so.1; then
  export LD_LIBRARY_PATH="$(dirname "$UMBRA")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi

if [ ! -x "$UMBRA" ]; then
  echo "device_check: $UMBRA is not there (see the top of $0)" >&2
  exit 2
fi
meshes="$root/scenes/bench/meshes"
if [ ! -f "$meshes/bumpy-1m.obj" ]; then
  if [ ! -x "$bench_meshes" ]; then
    echo "device_check: no meshes in $meshes and no $bench_meshes to write them" >&2
    exit 2
  fi
  "$bench_meshes" "$meshes"
fi

echo "## umbra devices"
"$UMBRA" devices
echo
echo "## nvidia-smi"
nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.max.sm --format=csv 2>/dev/null ||
  echo "(no nvidia-smi)"

# run TITLE ARGS...: one `umbra bench` table, or the line that says why it failed.
run() {
  local title="$1"
  shift
  echo
  echo "## $title"
  "$UMBRA" bench "$@" "${device[@]}" --backend gpu --frames "$frames" --warmup "$warmup" -q ||
    echo "(failed, exit $?)"
}

for name in spheres bumpy-10k bumpy-100k bumpy-1m toycar whitted; do
  scene="$root/scenes/bench/$name.json"
  [ -f "$scene" ] && run "$name at the scene's 1280x720" "$scene"
done
# The issue's target: at least 1 Grays/s (primary + shadow rays, 2 lights) on an H100.
run "bumpy-1m at 1920x1080 (target: >= 1000 Mrays/s on an H100)" \
  "$root/scenes/bench/bumpy-1m.json" --width 1920 --height 1080
# Workgroup shape matters on a GPU: the same case at 16x16 and 32x8.
run "bumpy-1m at 1920x1080, workgroup variants" "$root/scenes/bench/bumpy-1m.json" \
  --width 1920 --height 1080 --variant "16x16: --workgroup 16x16" --variant "32x8: --workgroup 32x8"
