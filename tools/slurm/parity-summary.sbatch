#!/usr/bin/env bash
#SBATCH --job-name=umbra-parity-summary
#SBATCH --ntasks=1
# Sums up a parity sweep (parity-sweep.sbatch) into one JSON file and a few lines of text:
# which scenes disagree, with compare's figures, how many agree, and which could not be
# compared at all. It is submitted with --dependency=afterany, not afterok: a failed sweep task
# is exactly what the summary must report, and with afterok it would never run. It therefore
# checks for itself that every scene has a result, and exits non-zero when one is missing or
# failed (a crash, a bad scene, no Vulkan device), so the sweep's health is this job's state.
# Disagreements are findings, not failures: they are listed and the job still succeeds.
#
#   sbatch --dependency=afterany:SWEEP_JOB parity-summary.sbatch SCENE_LIST RESULTS_DIR SUMMARY
#
# SUMMARY is written atomically: {"scenes", "agree", "disagree": [...], "failed": [...]}.
set -euo pipefail

die() { echo "parity-summary: $*" >&2; exit 2; }

[ $# -eq 3 ] || die "usage: parity-summary.sbatch SCENE_LIST RESULTS_DIR SUMMARY"
list=$1 results=$2 summary=$3
[ -r "$list" ] || die "cannot read the scene list $list"
command -v jq >/dev/null || die "no jq on PATH"
mapfile -t scenes <"$list"

records=$(mktemp)
trap 'rm -f "$records"' EXIT
for ((index = 0; index < ${#scenes[@]}; index++)); do
  name=$(printf '%s/scene_%04d' "$results" "$index")
  if [ -f "$name.json" ]; then
    jq -c '{result: .}' "$name.json" >>"$records"
  elif [ -f "$name.error" ]; then
    jq -cn --arg scene "${scenes[index]}" --arg error "$(cat "$name.error")" \
      '{failed: {scene: $scene, error: $error}}' >>"$records"
  else
    jq -cn --arg scene "${scenes[index]}" \
      '{failed: {scene: $scene, error: "no result: its task did not finish (see its log)"}}' >>"$records"
  fi
done

jq -s '{
    scenes: length,
    agree: [.[] | select(.result.agree == true)] | length,
    disagree: [.[] | select(.result.agree == false) | .result
      | {scene, width, height, samples, largestDifference, meanAbsoluteDifference,
         pixelsOverTwo, shareOverTwo, psnr}],
    failed: [.[] | select(.failed) | .failed]
  }' "$records" >"$summary.tmp"
mv "$summary.tmp" "$summary"

jq -r '"parity: \(.agree) of \(.scenes) scenes agree, \(.disagree | length) disagree, \(.failed | length) failed",
  (.disagree[] | "  disagree: \(.scene): largest difference \(.largestDifference), mean \(.meanAbsoluteDifference), \(.pixelsOverTwo) pixels over 2 (\(.shareOverTwo)), PSNR \(.psnr)"),
  (.failed[] | "  failed: \(.scene): \(.error)")' "$summary"

failed=$(jq '.failed | length' "$summary")
[ "$failed" -eq 0 ] || die "$failed scene(s) could not be compared"
