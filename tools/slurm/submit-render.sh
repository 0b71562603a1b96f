#!/usr/bin/env bash
# Renders one image on a Slurm cluster: plans the split once, here, then submits a job array of
# region renders (render-region.sbatch) and an assembly job (assemble.sbatch) that waits for the
# whole array with afterok. Planning on the submit host keeps the tasks simple (each reads its
# line) and makes the split visible before anything runs; everything the jobs share (the plan,
# the parts, the logs) lives in WORK_DIR, which must be on a file system every node sees.
#
#   tools/slurm/submit-render.sh SCENE TASKS OUT [IMAGE_ARGS...] [-- RENDER_ARGS...]
#
# IMAGE_ARGS, the flags that choose the image (--width, --height, --samples, --exposure, ...),
# go to `umbra plan` and to every task, so the plan's costs and the parts are for the same
# image; RENDER_ARGS after `--` (--aov, --encoding, --device, ...) to the tasks only. Prints "ARRAY_JOB ASSEMBLY_JOB"
# on stdout. Environment:
#   UMBRA              the umbra binary (default `umbra` on PATH; it must exist on every node)
#   UMBRA_BACKEND      gpu (default: each task asks for --gres=gpu:1) or cpu (each task gets
#                      UMBRA_CPUS cores, default 1, and renders with that many threads)
#   UMBRA_PART_FORMAT  pfm (default), png or ppm: the parts' format; float parts may be
#                      assembled into any OUT, 8-bit parts only into their own format
#   UMBRA_WORK_DIR     plan, parts and logs (default OUT.slurm next to OUT)
#   SBATCH_PARTITION, SBATCH_ACCOUNT, SBATCH_TIMELIMIT, ... are read by sbatch itself.
set -euo pipefail

die() { echo "submit-render: $*" >&2; exit 2; }

[ $# -ge 3 ] || die "usage: submit-render.sh SCENE TASKS OUT [IMAGE_ARGS...] [-- RENDER_ARGS...]"
scene=$1 tasks=$2 out=$3
shift 3
[[ $tasks =~ ^[1-9][0-9]*$ ]] || die "TASKS must be a positive integer, not '$tasks'"
[ -e "$scene" ] || die "no scene $scene"

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source-path=SCRIPTDIR
source "$here/submit-common.sh"
find_tools
split_render_args "$@"
format=${UMBRA_PART_FORMAT:-pfm}
work=${UMBRA_WORK_DIR:-$out.slurm}

backend_resources
case $format in
  pfm | png | ppm) ;;
  *) die "UMBRA_PART_FORMAT must be pfm, png or ppm, not '$format'" ;;
esac

# The jobs run in other directories and on other hosts: give them absolute paths.
scene=$(absolute "$scene") out=$(absolute "$out") work=$(absolute "$work")

mkdir -p "$work/parts" "$work/logs"
rm -f "$work/parts"/part_*
plan=$work/plan.txt
"$umbra" plan "$scene" --tasks "$tasks" ${image_args[@]+"${image_args[@]}"} >"$plan.tmp" || die "umbra plan failed"
mv "$plan.tmp" "$plan"
lines=$(grep -c . "$plan") || true
[ "$lines" -eq "$tasks" ] || die "umbra plan printed $lines lines for $tasks tasks"

export UMBRA=$umbra UMBRA_BACKEND=$backend UMBRA_PART_FORMAT=$format
array=$(sbatch --parsable --array="0-$((tasks - 1))" "${resources[@]}" \
  --output="$work/logs/region_%A_%a.log" \
  "$here/render-region.sbatch" "$scene" "$plan" "$work/parts" ${image_args[@]+"${image_args[@]}"} ${render_args[@]+"${render_args[@]}"}) || die "sbatch of the region array failed"
array=${array%%;*} # --parsable prints "id;cluster" on a multi-cluster setup
assembly=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$work/logs/assemble_%j.log" \
  "$here/assemble.sbatch" "$out" "$plan" "$work/parts") || die "sbatch of the assembly job failed"
assembly=${assembly%%;*}

echo "submit-render: $tasks region tasks in job $array, assembly in job $assembly -> $out" >&2
echo "$array $assembly"
