#!/usr/bin/env bash
# Submits a parity sweep: `umbra compare --json` over every scene in a folder, spread over a job
# array (parity-sweep.sbatch), and one summary job (parity-summary.sbatch) after it with
# afterany, so it also runs, and reports, when a task failed. The scene list is fixed here, at
# submit time, so the tasks and the summary agree on it even if the folder changes meanwhile.
# OUT_DIR must be on a file system every node sees.
#
#   tools/slurm/submit-parity.sh SCENE_DIR TASKS OUT_DIR [COMPARE_ARGS...]
#
# Takes SCENE_DIR's *.json, *.gltf, *.glb and *.obj (not its subfolders). Prints
# "SWEEP_JOB SUMMARY_JOB"; the summary is OUT_DIR/summary.json. Environment:
#   UMBRA       the umbra binary (default `umbra` on PATH)
#   UMBRA_GRES  what each task asks for to have a Vulkan device (default gpu:1; empty on nodes
#               whose Vulkan device is lavapipe on the CPU)
set -euo pipefail

die() { echo "submit-parity: $*" >&2; exit 2; }

[ $# -ge 3 ] || die "usage: submit-parity.sh SCENE_DIR TASKS OUT_DIR [COMPARE_ARGS...]"
scene_dir=$1 tasks=$2 out=$3
shift 3
[[ $tasks =~ ^[1-9][0-9]*$ ]] || die "TASKS must be a positive integer, not '$tasks'"
[ -d "$scene_dir" ] || die "no folder $scene_dir"

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source-path=SCRIPTDIR
source "$here/submit-common.sh"
find_tools
gres=${UMBRA_GRES-gpu:1}

scene_dir=$(absolute "$scene_dir") out=$(absolute "$out")

mkdir -p "$out/results" "$out/logs"
rm -f "$out/results"/scene_* "$out/summary.json"
list=$out/scenes.txt
find "$scene_dir" -maxdepth 1 -type f \( -name '*.json' -o -name '*.gltf' -o -name '*.glb' -o -name '*.obj' \) |
  LC_ALL=C sort >"$list"
count=$(grep -c . "$list") || die "no scenes in $scene_dir"
# No task without a scene: it would only wait for a node to do nothing.
[ "$tasks" -le "$count" ] || tasks=$count

resources=()
[ -z "$gres" ] || resources=(--gres="$gres")

export UMBRA=$umbra
sweep=$(sbatch --parsable --array="0-$((tasks - 1))" "${resources[@]}" \
  --output="$out/logs/sweep_%A_%a.log" \
  "$here/parity-sweep.sbatch" "$list" "$tasks" "$out/results" "$@") || die "sbatch of the sweep failed"
sweep=${sweep%%;*}
summary=$(sbatch --parsable --dependency="afterany:$sweep" \
  --output="$out/logs/summary_%j.log" \
  "$here/parity-summary.sbatch" "$list" "$out/results" "$out/summary.json") || die "sbatch of the summary failed"
summary=${summary%%;*}

echo "submit-parity: $count scenes over $tasks tasks in job $sweep, summary in job $summary -> $out/summary.json" >&2
echo "$sweep $summary"
