#!/usr/bin/env bash
# Renders an animation on a Slurm cluster, one frame per array task (render-frames.sbatch).
# The frame times come from one `umbra plan --frames` here, so the times are umbra's (its
# --fps and --time arithmetic), not re-derived in shell.
# FRAMES_DIR must be on a file system every node sees.
#
#   tools/slurm/submit-frames.sh SCENE FRAMES FRAMES_DIR [IMAGE_ARGS...] [-- RENDER_ARGS...]
#
# IMAGE_ARGS (--width, --height, --samples, --animation K, ...) go to `umbra plan` and to every
# frame (not --time: the plan gives each frame its own); RENDER_ARGS after `--` (--aov,
# --encoding, --device, ...) to the frames only. Prints the array's job id on stdout.
# Environment: UMBRA, UMBRA_BACKEND, UMBRA_CPUS as for submit-render.sh; UMBRA_START (the first
# frame's time, plan's --time, default 0) and UMBRA_FPS (plan's --fps, default 24);
# UMBRA_FRAME_FORMAT=png|ppm|pfm.
set -euo pipefail

die() { echo "submit-frames: $*" >&2; exit 2; }

[ $# -ge 3 ] || die "usage: submit-frames.sh SCENE FRAMES FRAMES_DIR [IMAGE_ARGS...] [-- RENDER_ARGS...]"
scene=$1 count=$2 frames=$3
shift 3
[[ $count =~ ^[1-9][0-9]*$ ]] || die "FRAMES must be a positive integer, not '$count'"
[ -e "$scene" ] || die "no scene $scene"

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source-path=SCRIPTDIR
source "$here/submit-common.sh"
find_tools
split_render_args "$@"

backend_resources
# plan's frames start at --time (0 without it).
plan_args=()
[ -z "${UMBRA_START:-}" ] || plan_args+=(--time "$UMBRA_START")
[ -z "${UMBRA_FPS:-}" ] || plan_args+=(--fps "$UMBRA_FPS")

scene=$(absolute "$scene") frames=$(absolute "$frames")

mkdir -p "$frames/logs"
plan=$frames/plan.txt
"$umbra" plan "$scene" --frames "$count" ${plan_args[@]+"${plan_args[@]}"} ${image_args[@]+"${image_args[@]}"} >"$plan.tmp" || die "umbra plan failed"
mv "$plan.tmp" "$plan"
lines=$(grep -c . "$plan") || true
[ "$lines" -eq "$count" ] || die "umbra plan printed $lines lines for $count frames"

export UMBRA=$umbra UMBRA_BACKEND=$backend
array=$(sbatch --parsable --array="0-$((count - 1))" "${resources[@]}" \
  --output="$frames/logs/frame_%A_%a.log" \
  "$here/render-frames.sbatch" "$scene" "$plan" "$frames" ${image_args[@]+"${image_args[@]}"} ${render_args[@]+"${render_args[@]}"}) || die "sbatch of the frame array failed"
array=${array%%;*}

echo "submit-frames: $count frames in job $array -> $frames" >&2
echo "$array"
