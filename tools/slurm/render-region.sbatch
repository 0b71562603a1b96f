#!/usr/bin/env bash
#SBATCH --job-name=umbra-region
#SBATCH --ntasks=1
# One task of a job array that renders a scene in pieces: task K renders the rectangle on line
# K+1 of a plan written by `umbra plan SCENE --tasks N` (submit-render.sh writes it and submits
# this). The plan, not this script, decides the split, so the regions are balanced by expected
# cost and the submit side and every task agree on them without talking to each other; a task
# is then a plain `umbra render --region`, and a failed one can be rerun alone
# (sbatch --array=K). The part goes to a shared folder that assemble.sbatch reads afterwards.
#
#   sbatch --array=0-$((N-1)) [--gres=gpu:1 | --cpus-per-task=C] render-region.sbatch \
#       SCENE PLAN PARTS_DIR [RENDER_ARGS...]
#
# RENDER_ARGS are the same --width/--height/--samples/... given to `umbra plan`: every task must
# render the same image, or the parts do not fit together (assemble refuses them).
# Environment: UMBRA (the binary, default `umbra` on PATH), UMBRA_BACKEND=gpu|cpu (gpu asks
# the submit side for --gres=gpu:1; cpu renders with the task's --cpus-per-task threads),
# UMBRA_PART_FORMAT=pfm|png|ppm (pfm by default: float parts can be assembled into any format).
set -euo pipefail

die() { echo "render-region: $*" >&2; exit 2; }

[ $# -ge 3 ] || die "usage: render-region.sbatch SCENE PLAN PARTS_DIR [RENDER_ARGS...]"
scene=$1 plan=$2 parts=$3
shift 3
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "SLURM_ARRAY_TASK_ID is not set: submit this with sbatch --array"
[ -r "$plan" ] || die "cannot read the plan $plan"

umbra=${UMBRA:-umbra}
backend=${UMBRA_BACKEND:-gpu}
format=${UMBRA_PART_FORMAT:-pfm}
task=$SLURM_ARRAY_TASK_ID

# Line K+1 of the plan is this task's extra arguments, e.g. "--region 0,0,320,137". The plan's
# tokens have no spaces in them, so plain word splitting is exact.
line=$(sed -n "$((task + 1))p" "$plan")
[ -n "$line" ] || die "the plan $plan has no line $((task + 1)) for array task $task"
read -r -a task_args <<<"$line"

case $backend in
  gpu) backend_args=(--backend gpu) ;;
  # Without --cpus-per-task Slurm sets no SLURM_CPUS_PER_TASK and gives the task one CPU.
  cpu) backend_args=(--backend cpu --threads "${SLURM_CPUS_PER_TASK:-1}") ;;
  *) die "UMBRA_BACKEND must be gpu or cpu, not '$backend'" ;;
esac

mkdir -p "$parts"
part=$(printf '%s/part_%04d.%s' "$parts" "$task" "$format")
# Which GPU Slurm handed out (SLURM_JOB_GPUS is unset without --gres), for the log.
echo "render-region: task $task on $(hostname)${SLURM_JOB_GPUS:+ (GPU $SLURM_JOB_GPUS)}: $scene ${task_args[*]} -> $part" >&2
exec "$umbra" render "$scene" "$@" "${task_args[@]}" "${backend_args[@]}" -q -o "$part"
