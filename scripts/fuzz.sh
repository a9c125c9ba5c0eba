#!/usr/bin/env bash
# Builds the libFuzzer targets of the readers (clang, ASan + UBSan) and runs each for a fixed
# budget on its checked-in seed corpus (tests/fuzz/corpus/<target>/), two at a time.
#   bash scripts/fuzz.sh [seconds per target, default 30]
# A crash, leak, hang (> 10 s per input) or an input costing over 2 GB fails the run; the input
# is kept in build/fuzz/artifacts/ and belongs in tests/fuzz/corpus/<target>/ (and, with its
# expected message, in tests/data/malformed/) once the reader is fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
artifacts=build/fuzz/artifacts
mkdir -p "$artifacts"
targets=(pcd nmea rtk_csv tum rosbag las project checkpoints step_cache)

run_target() {
  local target=$1 work scratch
  work=$(mktemp -d)     # new inputs land here, the checked-in seeds stay as they are
  scratch=$(mktemp -d)  # the file each input is written to
  if TMPDIR=$scratch build/fuzz/tests/fuzz/fuzz_"$target" -max_total_time="$seconds" -timeout=10 \
       -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix="$artifacts/$target-" "$work" "tests/fuzz/corpus/$target" \
       >"$artifacts/$target.log" 2>&1; then
    echo "fuzz_$target: ok ($(grep -o 'stat::number_of_executed_units: *[0-9]*' \
      "$artifacts/$target.log" | grep -o '[0-9]*$') inputs in ${seconds} s)"
    rm -rf "$work" "$scratch"
  else
    echo "fuzz_$target: FAILED, see $artifacts/$target.log"
    tail -30 "$artifacts/$target.log"
    rm -rf "$work" "$scratch"
    return 1
  fi
}

status=0
for ((i = 0; i < ${#targets[@]}; i += 2)); do
  pids=()
  for target in "${targets[@]:i:2}"; do
    run_target "$target" &
    pids+=($!)
  done
  for pid in "${pids[@]}"; do wait "$pid" || status=1; done
done
exit $status
