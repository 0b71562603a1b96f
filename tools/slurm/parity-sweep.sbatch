#!/usr/bin/env bash
#SBATCH --job-name=umbra-parity
#SBATCH --ntasks=1
# One task of a parity sweep: `umbra compare --json` (the GPU shader against the CPU reference)
# over a list of scenes, split over the array's tasks; task I of N takes scenes I, I+N, I+2N, ...
# of the list, so the split needs no planning and a rerun of task I redoes the same scenes.
# N is an argument, not SLURM_ARRAY_TASK_COUNT, so that rerunning one task (--array=I) keeps it.
#
# Exit status is the point of this script. compare exits 1 when the backends disagree: that is
# a finding, stored with its figures like an agreement, and the task still succeeds. Anything
# else (2 bad scene, 3 no Vulkan device, a crash) is a failure of the sweep itself: its stderr is
# kept in an .error file for the summary, the task goes on with its other scenes and then exits
# non-zero, so Slurm shows it FAILED. parity-summary.sbatch runs afterany and reports both.
#
#   sbatch --array=0-$((N-1)) [--gres=gpu:1] parity-sweep.sbatch SCENE_LIST N RESULTS_DIR \
#       [COMPARE_ARGS...]
#
# SCENE_LIST has one scene path a line; result I is RESULTS_DIR/scene_I.json (or .error).
# Environment: UMBRA (the binary, default `umbra` on PATH).
set -euo pipefail

die() { echo "parity-sweep: $*" >&2; exit 2; }

[ $# -ge 3 ] || die "usage: parity-sweep.sbatch SCENE_LIST N RESULTS_DIR [COMPARE_ARGS...]"
list=$1 stride=$2 results=$3
shift 3
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "SLURM_ARRAY_TASK_ID is not set: submit this with sbatch --array"
[[ $stride =~ ^[1-9][0-9]*$ ]] || die "N must be a positive integer, not '$stride'"
[ -r "$list" ] || die "cannot read the scene list $list"
command -v jq >/dev/null || die "no jq on PATH"

umbra=${UMBRA:-umbra}
task=$SLURM_ARRAY_TASK_ID
mkdir -p "$results"
mapfile -t scenes <"$list"

failures=0
for ((index = task; index < ${#scenes[@]}; index += stride)); do
  scene=${scenes[index]}
  name=$(printf '%s/scene_%04d' "$results" "$index")
  rm -f "$name.json" "$name.error"
  status=0
  "$umbra" compare "$scene" --json "$@" >"$name.json.tmp" 2>"$name.stderr" || status=$?
  if { [ "$status" -eq 0 ] || [ "$status" -eq 1 ]; } && jq -e 'has("agree")' "$name.json.tmp" >/dev/null 2>&1; then
    mv "$name.json.tmp" "$name.json"
    echo "parity-sweep: $scene: $(jq -r 'if .agree then "agree" else "DISAGREE" end' "$name.json")" >&2
  else
    failures=$((failures + 1))
    reason=$(tail -n 1 "$name.stderr")
    printf '%s\n' "exit $status: ${reason:-no message}" >"$name.error"
    rm -f "$name.json.tmp"
    echo "parity-sweep: $scene: FAILED, exit $status: ${reason:-no message}" >&2
  fi
  rm -f "$name.stderr"
done

[ "$failures" -eq 0 ] || die "$failures scene(s) of task $task could not be compared"
