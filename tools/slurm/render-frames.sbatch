#!/usr/bin/env bash
#SBATCH --job-name=umbra-frames
#SBATCH --ntasks=1
# One task of a job array that renders an animation, one frame per task: task K renders at the
# time on line K+1 of a plan written by `umbra plan SCENE --frames F [--fps R] [--time START]`
# (submit-frames.sh writes it and submits this). Frames are independent, so there is nothing to
# assemble: frame_0000.png, frame_0001.png, ... are the result, ready for an encoder, and a
# failed frame is rerun alone with sbatch --array=K.
#
#   sbatch --array=0-$((F-1)) [--gres=gpu:1 | --cpus-per-task=C] render-frames.sbatch \
#       SCENE PLAN FRAMES_DIR [RENDER_ARGS...]
#
# Environment: UMBRA (the binary, default `umbra` on PATH), UMBRA_BACKEND=gpu|cpu,
# UMBRA_FRAME_FORMAT=png|ppm|pfm (png by default).
set -euo pipefail

die() { echo "render-frames: $*" >&2; exit 2; }

[ $# -ge 3 ] || die "usage: render-frames.sbatch SCENE PLAN FRAMES_DIR [RENDER_ARGS...]"
scene=$1 plan=$2 frames=$3
shift 3
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "SLURM_ARRAY_TASK_ID is not set: submit this with sbatch --array"
[ -r "$plan" ] || die "cannot read the plan $plan"

umbra=${UMBRA:-umbra}
backend=${UMBRA_BACKEND:-gpu}
format=${UMBRA_FRAME_FORMAT:-png}
task=$SLURM_ARRAY_TASK_ID

# Line K+1 is this frame's arguments, "--time T" (its tokens have no spaces).
line=$(sed -n "$((task + 1))p" "$plan")
[ -n "$line" ] || die "the plan $plan has no line $((task + 1)) for array task $task"
read -r -a task_args <<<"$line"

case $backend in
  gpu) backend_args=(--backend gpu) ;;
  cpu) backend_args=(--backend cpu --threads "${SLURM_CPUS_PER_TASK:-1}") ;;
  *) die "UMBRA_BACKEND must be gpu or cpu, not '$backend'" ;;
esac

mkdir -p "$frames"
frame=$(printf '%s/frame_%04d.%s' "$frames" "$task" "$format")
# Which GPU Slurm handed out (SLURM_JOB_GPUS is unset without --gres), for the log.
echo "render-frames: task $task on $(hostname)${SLURM_JOB_GPUS:+ (GPU $SLURM_JOB_GPUS)}: $scene ${task_args[*]} -> $frame" >&2
exec "$umbra" render "$scene" "$@" "${task_args[@]}" "${backend_args[@]}" -q -o "$frame"
