#!/usr/bin/env bash
# CI test of tools/slurm: starts a one-node Slurm cluster on this machine (its own munged,
# slurmctld and slurmd, everything in a temporary folder, nothing read from or written to
# /etc), runs the scripts through it as a real cluster would, and checks their results against
# umbra run directly on one machine:
#   - a region render on the CPU (float parts into a PNG, 8-bit parts into a PPM), assembled by
#     the afterok job, equals byte for byte a single `umbra render --backend cpu`;
#   - the same through the GPU flavour (--gres=gpu:1 on a fake gres, lavapipe underneath)
#     assembles into an image of the right size;
#   - a parity sweep's summary says what `umbra compare --json` says on each scene directly;
#   - a sweep over a broken scene fails its task and its summary (afterany) visibly, while a
#     disagreement beside it (compare exits 1 under a bound of 0) is reported and fails nothing;
#   - a region task that fails leaves its assembly (afterok) cancelled, never run;
#   - an animation, one frame per task, equals `umbra render --time T` frame by frame.
# The cluster is stopped, every daemon by its pid file, however the test ends.
#
#   tests/slurm/run.sh [UMBRA]     (default build/default/umbra; run as root)
#
# What a container needs (no systemd, no cgroup delegation): proctrack/linuxproc, task/none
# and jobacct_gather/none; no accounting database, so job states come from scontrol (kept for
# MinJobAge) and a jobcomp/filetxt log stands in for sacct. munged refuses a socket folder that
# is not world-executable and a key that others can read, hence the two folders below.
# Slurm 22.05 drops a gpu gres without a File, so the fake GPU is File=/dev/null.
# UMBRA_SLURM_KEEP=1 keeps the temporary folder (it is also kept when the test fails).
set -euo pipefail

started=$SECONDS
die() { echo "slurm test: $*" >&2; exit 1; }

cd "$(dirname "${BASH_SOURCE[0]}")/../.."
repo=$PWD
umbra=${1:-build/default/umbra}
case $umbra in /*) ;; *) umbra=$repo/$umbra ;; esac
[ -x "$umbra" ] || die "no umbra binary at $umbra"
for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel sinfo jq cmp od; do
  command -v "$tool" >/dev/null || die "$tool is missing (cmake/install-deps.sh installs it)"
done
[ "$(id -u)" -eq 0 ] || die "must run as root (slurmd starts every job as its user)"
for command in plan assemble; do
  "$umbra" "$command" --help >/dev/null 2>&1 || die "$umbra has no '$command' command"
done

# A Slurm of an outer job (CI on a cluster) must not leak into this one.
while read -r name; do unset "$name"; done < <(env | sed -n 's/^\(S\(LURM\|BATCH\|RUN\|ALLOC\)_[A-Za-z0-9_]*\)=.*/\1/p')

tmp=$(mktemp -d "${TMPDIR:-/tmp}/umbra-slurm.XXXXXX")
chmod 755 "$tmp" # munged: every folder above its socket must be executable by all
mkdir -m 700 "$tmp/key"
mkdir -p "$tmp/run" "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/work"
export SLURM_CONF=$tmp/slurm.conf
passed=false

pid_of() { [ -s "$tmp/run/$1.pid" ] && cat "$tmp/run/$1.pid"; }
# A stopped daemon can linger as a zombie of this shell (munged's fork), which kill -0 still sees.
alive() { local stat; stat=$(ps -o stat= -p "$1" 2>/dev/null) && [ "${stat:0:1}" != Z ]; }

stop() {
  local name pid i
  # Jobs first, while slurmctld can still cancel them, so no slurmstepd outlives the cluster.
  if pid=$(pid_of slurmctld) && alive "$pid"; then
    mapfile -t jobs < <(squeue -h -o %A 2>/dev/null | sort -u)
    [ ${#jobs[@]} -eq 0 ] || scancel --quiet "${jobs[@]}" 2>/dev/null || true
    for ((i = 0; i < 20; i++)); do
      [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  for name in slurmd slurmctld munged; do
    pid=$(pid_of "$name") || continue
    kill "$pid" 2>/dev/null || continue
    for ((i = 0; i < 40; i++)); do
      alive "$pid" || break
      sleep 0.25
    done
    if alive "$pid"; then
      echo "slurm test: $name (pid $pid) did not stop, killing it" >&2
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
  # A slurmstepd of this cluster that is still there carries our SLURM_CONF in its environment.
  for pid in $(pgrep -x slurmstepd || true); do
    if tr '\0' '\n' <"/proc/$pid/environ" 2>/dev/null | grep -qxF "SLURM_CONF=$SLURM_CONF"; then
      echo "slurm test: killing a left-over slurmstepd (pid $pid)" >&2
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
  if [ "$passed" = true ] && [ "${UMBRA_SLURM_KEEP:-0}" != 1 ]; then
    rm -rf "$tmp"
  else
    echo "slurm test: kept $tmp" >&2
  fi
  echo "slurm test: wall time $((SECONDS - started)) s" >&2
}
trap stop EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Two free ports, away from a system Slurm's 6817/6818.
port_free() { ! (: <"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
for ((try = 0; ; try++)); do
  [ "$try" -lt 50 ] || die "found no two free ports"
  ctld_port=$((20000 + RANDOM % 40000))
  slurmd_port=$((ctld_port + 1))
  port_free "$ctld_port" && port_free "$slurmd_port" && break
done

# --- munge --------------------------------------------------------------------------------
mungekey --create --keyfile="$tmp/key/munge.key" 2>"$tmp/log/mungekey.log" ||
  die "mungekey failed: $(tail -n 1 "$tmp/log/mungekey.log")"
munge_socket=$tmp/run/munge.socket
munged --socket="$munge_socket" --key-file="$tmp/key/munge.key" --pid-file="$tmp/run/munged.pid" \
  --log-file="$tmp/log/munged.log" --seed-file="$tmp/key/munged.seed" ||
  die "munged did not start: $(tail -n 1 "$tmp/log/munged.log")"
munge --socket="$munge_socket" --no-input | unmunge --socket="$munge_socket" >/dev/null ||
  die "munge cannot decode its own credential"

# --- Slurm --------------------------------------------------------------------------------
node=$(hostname -s)
cat >"$tmp/slurm.conf" <<CONF
ClusterName=umbra-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$munge_socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups in a container: track a job's processes by their parents, bind nothing.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$tmp/log/jobcomp.log
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
# Finished jobs stay known to scontrol (there is no sacct) until the test has read them.
MinJobAge=3600
KillWait=5
ReturnToService=2
GresTypes=gpu
# The jobs are tiny and mostly wait on Slurm, so the node claims more CPUs than it has
# (config_overrides: slurmd takes the CPUs and memory below as given) and runs them side by side.
SlurmdParameters=config_overrides
NodeName=$node NodeAddr=127.0.0.1 CPUs=8 RealMemory=500 Gres=gpu:1 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=30 State=UP
CONF
# The fake GPU that the GPU flavour asks for; Vulkan finds lavapipe whatever Slurm hands out.
echo "Name=gpu File=/dev/null" >"$tmp/gres.conf"

slurmctld -f "$tmp/slurm.conf" || die "slurmctld did not start: $(tail -n 1 "$tmp/log/slurmctld.log" 2>/dev/null)"
slurmd -f "$tmp/slurm.conf" -N "$node" || die "slurmd did not start: $(tail -n 1 "$tmp/log/slurmd.log" 2>/dev/null)"

diagnose() {
  echo "--- squeue" >&2; squeue >&2 || true
  echo "--- scontrol show job" >&2; scontrol show job -o >&2 || true
  echo "--- jobcomp (sacct has no database here)" >&2; cat "$tmp/log/jobcomp.log" >&2 2>/dev/null || true
  echo "--- sinfo" >&2; sinfo -R >&2 || true
  echo "--- slurmctld.log" >&2; tail -n 30 "$tmp/log/slurmctld.log" >&2 || true
  echo "--- slurmd.log" >&2; tail -n 30 "$tmp/log/slurmd.log" >&2 || true
  local log
  while IFS= read -r log; do
    echo "--- $log" >&2; cat "$log" >&2
  done < <(find "$tmp/work" -name '*.log' 2>/dev/null)
}
fail() { echo "slurm test: $*" >&2; diagnose; exit 1; }

for ((i = 0; ; i++)); do
  state=$(sinfo -h -n "$node" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  [ "$i" -lt 60 ] || fail "the node is '$state', not idle, after 30 s"
  sleep 0.5
done
echo "slurm test: cluster up on $node (ports $ctld_port, $slurmd_port) after $((SECONDS - started)) s" >&2

# --- submit everything at once, then wait -------------------------------------------------
export UMBRA=$umbra
tools=$repo/tools/slurm
work=$tmp/work
size=(--width 96 --height 64)
region_scene=scenes/cornell-box.json
region_args=("${size[@]}" --samples 4)

read -r png_array png_assembly < <(UMBRA_BACKEND=cpu UMBRA_CPUS=1 UMBRA_PART_FORMAT=pfm \
  "$tools/submit-render.sh" "$region_scene" 3 "$work/cpu/image.png" "${region_args[@]}")
read -r ppm_array ppm_assembly < <(UMBRA_BACKEND=cpu UMBRA_CPUS=1 UMBRA_PART_FORMAT=ppm \
  "$tools/submit-render.sh" "$region_scene" 2 "$work/cpu/image.ppm" "${region_args[@]}" \
  -- --encoding linear)
read -r gpu_array gpu_assembly < <(UMBRA_BACKEND=gpu \
  "$tools/submit-render.sh" scenes/whitted.json 2 "$work/gpu/image.png" "${size[@]}" --samples 1)

compare_args=(--width 32 --height 24 --samples 1)
# No gres for the sweeps: compare's GPU here is lavapipe, and the one fake GPU would run the
# sweep's tasks one after another (the GPU flavour is the region render's above).
read -r sweep_array sweep_summary < <(UMBRA_GRES='' \
  "$tools/submit-parity.sh" scenes 3 "$work/parity" "${compare_args[@]}")

mkdir -p "$tmp/broken-scenes"
echo '{"camera": "not a camera"}' >"$tmp/broken-scenes/broken.json"
cp scenes/sphere-shadow.json "$tmp/broken-scenes/good.json"
# A mean difference below 0 levels is never met: the good scene disagrees, even at 0.
broken_args=("${compare_args[@]}" --max-mad 0)
read -r broken_array broken_summary < <(UMBRA_GRES='' \
  "$tools/submit-parity.sh" "$tmp/broken-scenes" 2 "$work/broken" "${broken_args[@]}")

# An umbra whose second region task fails, as a node going bad would.
cat >"$tmp/flaky-umbra" <<FLAKY
#!/usr/bin/env bash
[ "\${SLURM_ARRAY_TASK_ID:-}" != 1 ] || { echo "umbra: flaky task" >&2; exit 1; }
exec "$umbra" "\$@"
FLAKY
chmod +x "$tmp/flaky-umbra"
read -r flaky_array flaky_assembly < <(UMBRA="$tmp/flaky-umbra" UMBRA_BACKEND=cpu \
  "$tools/submit-render.sh" "$region_scene" 2 "$work/flaky/image.png" "${region_args[@]}")

frames_scene=scenes/models/gltf/Fox/glTF/Fox.gltf
frames_args=(--width 48 --height 32 --samples 1)
frames_array=$(UMBRA_BACKEND=cpu UMBRA_CPUS=1 UMBRA_FPS=2 \
  "$tools/submit-frames.sh" "$frames_scene" 3 "$work/frames" "${frames_args[@]}")

for job in "$png_array" "$png_assembly" "$ppm_array" "$ppm_assembly" "$gpu_array" "$gpu_assembly" \
  "$sweep_array" "$sweep_summary" "$broken_array" "$broken_summary" "$flaky_array" "$flaky_assembly" \
  "$frames_array"; do
  [[ $job =~ ^[0-9]+$ ]] || fail "a submit script printed '$job', not a job id"
done

timeout=${UMBRA_SLURM_TIMEOUT:-300}
for ((i = 0; ; i++)); do
  [ -z "$(squeue -h -o %A)" ] && break
  [ "$i" -lt $((timeout * 2)) ] || fail "jobs still queued or running after $timeout s"
  sleep 0.5
done
echo "slurm test: all jobs done after $((SECONDS - started)) s" >&2

# Every state of a job, its array tasks' included, e.g. "COMPLETED" or "COMPLETED FAILED".
states() { scontrol show job -o "$1" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort -u | xargs; }
expect_state() {
  local got
  got=$(states "$1")
  [ "$got" = "$2" ] || fail "job $1 ($3) ended $got, not $2"
}
expect_state "$png_array" COMPLETED "CPU regions, PFM parts"
expect_state "$png_assembly" COMPLETED "their assembly"
expect_state "$ppm_array" COMPLETED "CPU regions, PPM parts"
expect_state "$ppm_assembly" COMPLETED "their assembly"
expect_state "$gpu_array" COMPLETED "GPU regions"
expect_state "$gpu_assembly" COMPLETED "their assembly"
expect_state "$sweep_array" COMPLETED "parity sweep"
expect_state "$sweep_summary" COMPLETED "its summary"
expect_state "$broken_array" "COMPLETED FAILED" "sweep with a broken scene: one task fails"
expect_state "$broken_summary" FAILED "its summary: runs (afterany) and fails"
expect_state "$flaky_array" "COMPLETED FAILED" "regions with a failing task"
expect_state "$flaky_assembly" CANCELLED "their assembly: never run"
[ ! -e "$work/flaky/image.png" ] || fail "an image was assembled from a failed region render"
expect_state "$frames_array" COMPLETED "animation frames"

# --- the results against one machine ------------------------------------------------------
reference=$tmp/reference
mkdir -p "$reference"
# The PPM's tasks were given a flag after `--` that only render takes (plan refuses it).
for format in png ppm; do
  encoding=()
  [ "$format" = png ] || encoding=(--encoding linear)
  "$umbra" render "$region_scene" "${region_args[@]}" "${encoding[@]}" --backend cpu --threads 1 \
    -q -o "$reference/image.$format"
  cmp "$work/cpu/image.$format" "$reference/image.$format" ||
    fail "the assembled $format differs from a single render"
done

for log in "$work/gpu/image.png.slurm/logs"/region_*.log; do
  grep -q '(GPU 0)' "$log" || fail "the GPU region task of $log was given no GPU by Slurm"
done
# PNG: width and height are the big-endian words at bytes 16 and 20 (IHDR).
png_size=$(od -An -tu1 -j16 -N8 "$work/gpu/image.png" | xargs)
[ "$png_size" = "0 0 0 96 0 0 0 64" ] || fail "the GPU image's IHDR size bytes are '$png_size', not 96x64"

# A sweep's summary against `umbra compare --json` run here on each of its scenes: the agree
# count, every disagreement with compare's own figures, and the scenes compare cannot do.
check_summary() {
  local out=$1 summary=$1/summary.json scene status direct agree=0 disagree='[]' failed='[]' ours
  shift
  [ -f "$summary" ] || fail "no summary $summary"
  mapfile -t scenes <"$out/scenes.txt"
  [ "$(jq .scenes "$summary")" -eq "${#scenes[@]}" ] ||
    fail "$summary counts $(jq .scenes "$summary") scenes, not ${#scenes[@]}"
  for scene in "${scenes[@]}"; do
    status=0
    direct=$("$umbra" compare "$scene" --json "$@" 2>/dev/null) || status=$?
    case $status in
      0) agree=$((agree + 1)) ;;
      1) disagree=$(jq -c --argjson r "$direct" '. + [$r | {scene, largestDifference,
           meanAbsoluteDifference, pixelsOverTwo, shareOverTwo, psnr}]' <<<"$disagree") ;;
      *) failed=$(jq -c --arg s "$scene" --arg e "exit $status" '. + [{scene: $s, error: $e}]' <<<"$failed") ;;
    esac
  done
  [ "$(jq .agree "$summary")" -eq "$agree" ] || fail "$summary says $(jq .agree "$summary") agree, compare says $agree"
  ours=$(jq -c '[.disagree[] | {scene, largestDifference, meanAbsoluteDifference, pixelsOverTwo, shareOverTwo, psnr}]' "$summary")
  [ "$ours" = "$disagree" ] || fail "$summary's disagreements $ours are not compare's $disagree"
  # The sweep's error line is "exit N: umbra's last line"; compare here gives the "exit N".
  ours=$(jq -c '[.failed[] | {scene, error: (.error | split(":")[0])}]' "$summary")
  [ "$ours" = "$failed" ] || fail "$summary's failures $ours are not compare's $failed"
  echo "slurm test: $out: $agree agree, $(jq length <<<"$disagree") disagree, $(jq length <<<"$failed") failed, as compare says" >&2
}
check_summary "$work/parity" "${compare_args[@]}"
check_summary "$work/broken" "${broken_args[@]}"
jq -e '.disagree | length == 1' "$work/broken/summary.json" >/dev/null ||
  fail "the broken sweep should have one disagreement: $(jq -c . "$work/broken/summary.json")"
jq -e '.failed | length == 1' "$work/broken/summary.json" >/dev/null ||
  fail "the broken sweep should have one failure: $(jq -c . "$work/broken/summary.json")"

mapfile -t times < "$work/frames/plan.txt"
[ "${#times[@]}" -eq 3 ] || fail "the frame plan has ${#times[@]} lines, not 3"
for ((k = 0; k < 3; k++)); do
  read -r -a time_args <<<"${times[k]}"
  frame=$(printf '%s/frame_%04d.png' "$work/frames" "$k")
  "$umbra" render "$frames_scene" "${frames_args[@]}" "${time_args[@]}" --backend cpu --threads 1 -q -o "$reference/frame.png"
  cmp "$frame" "$reference/frame.png" || fail "frame $k (${times[k]}) differs from a single render"
done

passed=true
echo "slurm test: passed (regions on CPU and GPU, a failed region never assembled, two parity sweeps, 3 frames)" >&2
