# shellcheck shell=bash disable=SC2034  # the variables are for the wrapper that sources this
# Sourced by the submit-*.sh wrappers (never by the sbatch scripts: Slurm runs those from a
# copy in its spool folder, where nothing beside them is found). Each wrapper defines die()
# first.

# An absolute path: the jobs run in other folders and on other hosts.
absolute() { case $1 in /*) echo "$1" ;; *) echo "$PWD/$1" ;; esac }

# The umbra binary named by UMBRA (default `umbra` on PATH), absolute where it is a path, and
# sbatch: both must be found before anything is submitted.
find_tools() {
  umbra=${UMBRA:-umbra}
  command -v "$umbra" >/dev/null || die "no umbra binary '$umbra' (set UMBRA)"
  command -v sbatch >/dev/null || die "no sbatch on PATH"
  case $umbra in */*) umbra=$(absolute "$umbra") ;; esac
}

# The wrappers' arguments after SCENE, TASKS and OUT: the flags that choose the image
# (--width, --samples, --camera, ...), which `umbra plan` and every task take, then after a
# `--` those that only the tasks' `umbra render` takes (--aov, --encoding, --device, ...).
split_render_args() {
  image_args=() render_args=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do image_args+=("$1"); shift; done
  [ $# -eq 0 ] || shift
  render_args=("$@")
}

# What each render task asks Slurm for, by UMBRA_BACKEND: a GPU as a generic resource, or
# UMBRA_CPUS cores (default 1) that the task renders with.
backend_resources() {
  backend=${UMBRA_BACKEND:-gpu}
  case $backend in
    gpu) resources=(--gres=gpu:1) ;;
    cpu) resources=(--cpus-per-task="${UMBRA_CPUS:-1}") ;;
    *) die "UMBRA_BACKEND must be gpu or cpu, not '$backend'" ;;
  esac
}
