#!/usr/bin/env bash
# Builds the `fuzz` preset (clang-14, libFuzzer, ASan + UBSan) and runs every fuzz target
# for FUZZ_SECONDS each (README "Fuzzing"), FUZZ_JOBS targets at a time, on a copy of its
# seeds and regression inputs: the repository's corpora are never written. Prints a table
# per target; any crash, leak, time-out, out-of-memory or sanitizer report fails the run,
# its input kept under FUZZ_OUT (default: a temporary folder, named on failure).
#
#   FUZZ_SECONDS=60 FUZZ_JOBS=2 bash tests/fuzz/run.sh [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/../.."

seconds=${FUZZ_SECONDS:-60}
jobs=${FUZZ_JOBS:-2}
out=${FUZZ_OUT:-$(mktemp -d /tmp/umbra-fuzz-run.XXXXXX)}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene_json gltf obj image)

# The largest input each target is given: room above its largest seed (48 KiB of model,
# 16 KiB of image), small enough that an input runs in milliseconds.
declare -A max_len=([scene_json]=65536 [gltf]=65536 [obj]=65536 [image]=32768)

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

run_target() {
    local target=$1
    local dir=$out/$target
    mkdir -p "$dir/corpus" "$dir/artifacts"
    cp tests/fuzz/corpus/"$target"/* "$dir/corpus/"
    find tests/fuzz/regressions/"$target" -type f ! -name '.*' -exec cp {} "$dir/corpus/" \;
    local status=0
    /usr/bin/time -f '%U %S' -o "$dir/cpu" \
        build/fuzz/tests/fuzz/fuzz_"$target" "$dir/corpus" \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -max_len="${max_len[$target]}" -dict=tests/fuzz/"$target".dict \
        -artifact_prefix="$dir/artifacts/" -print_final_stats=1 \
        >"$dir/log" 2>&1 || status=$?
    echo "$status" >"$dir/status"
}

running=0
for target in "${targets[@]}"; do
    [ -n "${max_len[$target]:-}" ] || { echo "run.sh: no fuzz target $target" >&2; exit 2; }
    run_target "$target" &
    running=$((running + 1))
    if [ "$running" -ge "$jobs" ]; then
        wait -n
        running=$((running - 1))
    fi
done
wait

failed=0
printf '%-12s %10s %12s %8s %8s\n' target cpu_s executions crashes corpus
for target in "${targets[@]}"; do
    dir=$out/$target
    cpu=$(tail -1 "$dir/cpu" | awk '{printf "%.0f", $1 + $2}')
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log" | tail -1)
    crashes=$(find "$dir/artifacts" -type f | wc -l)
    corpus=$(find "$dir/corpus" -type f | wc -l)
    status=$(cat "$dir/status")
    printf '%-12s %10s %12s %8s %8s\n' "$target" "$cpu" "${execs:-?}" "$crashes" "$corpus"
    if [ "$status" -ne 0 ] || [ "$crashes" -ne 0 ] ||
        grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:' "$dir/log"; then
        failed=1
        echo "run.sh: $target failed (exit $status): $dir/log" >&2
        grep -m3 -E 'ERROR:|SUMMARY:|runtime error:' "$dir/log" >&2 || true
        find "$dir/artifacts" -type f -printf '  kept %p\n' >&2
    fi
done
exit $failed
