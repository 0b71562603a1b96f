#!/usr/bin/env bash
#SBATCH --job-name=umbra-assemble
#SBATCH --ntasks=1
# The last step of a region render: puts the parts of render-region.sbatch's array together into
# one image. It is submitted with --dependency=afterok:<array job>, so it only runs once every
# task has succeeded; if one failed, the dependency can never be met and Slurm cancels it
# (submit-render.sh asks for --kill-on-invalid-dep=yes) instead of assembling a hole.
# It takes the part names from the plan's line count rather than a glob, so a missing part is
# named in umbra's error rather than silently left out; `umbra assemble` itself checks that the
# parts tile the image exactly and come from the same render (their .json sidecars).
#
#   sbatch --dependency=afterok:ARRAY_JOB assemble.sbatch OUT PLAN PARTS_DIR
#
# Environment: UMBRA (the binary, default `umbra` on PATH), UMBRA_PART_FORMAT (as the array's).
set -euo pipefail

die() { echo "assemble: $*" >&2; exit 2; }

[ $# -eq 3 ] || die "usage: assemble.sbatch OUT PLAN PARTS_DIR"
out=$1 plan=$2 parts=$3
[ -r "$plan" ] || die "cannot read the plan $plan"

umbra=${UMBRA:-umbra}
format=${UMBRA_PART_FORMAT:-pfm}
count=$(grep -c . "$plan") || die "the plan $plan is empty"

part_files=()
for ((task = 0; task < count; task++)); do
  part_files+=("$(printf '%s/part_%04d.%s' "$parts" "$task" "$format")")
done

mkdir -p "$(dirname "$out")"
echo "assemble: ${#part_files[@]} parts -> $out" >&2
exec "$umbra" assemble "$out" "${part_files[@]}"
