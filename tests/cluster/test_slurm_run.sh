#!/usr/bin/env bash
# The demo preset run as a Slurm job on a single-node cluster started here gives the same result
# as the same run on this machine: every session's poses to 1e-6 m, and the same LAS point
# records, count and bounds. Skips (77) when Slurm or munge is not installed.
# Usage: test_slurm_run.sh <uav-mapfusion-cli> <source dir>
set -euo pipefail
cli=$1
src=$2
source "$src/tests/cluster/cluster_test_lib.sh"
require_tools sbatch slurmctld slurmd munged
work=$(mktemp -d)
start_cluster "$src"

"$cli" run --preset demo --out "$work/local" > "$work/local.log" 2>&1
sbatch --wait --job-name=umf-run --cpus-per-task="$(nproc)" --mem=4G \
  --output="$work/slurm.log" --wrap "'$cli' run --preset demo --out '$work/slurm'"
echo "the Slurm job's log:"; tail -3 "$work/slurm.log"

status=0
compare_poses "$work/local" "$work/slurm" || status=1

# LAS 1.4: offset to point data at byte 96 (uint32), point count at 247 (uint64), bounds at
# 179-226 (six doubles). The header's creation date may differ; the rest may not.
las_local=$work/local/map.las las_remote=$work/slurm/map.las
offset=$(od -An -t u4 -j 96 -N 4 "$las_local" | tr -d ' ')
for part in "247 8 point count" "179 48 bounds"; do
  set -- $part
  what="${*:3}"
  if cmp -s <(tail -c +$(($1 + 1)) "$las_local" | head -c "$2") \
            <(tail -c +$(($1 + 1)) "$las_remote" | head -c "$2"); then
    echo "map.las $what: equal"
  else
    echo "FAIL: map.las $what differ"; status=1
  fi
done
if cmp -s -i "$offset:$offset" "$las_local" "$las_remote"; then
  echo "map.las point records: equal ($(od -An -t u8 -j 247 -N 8 "$las_local" | tr -d ' ') points)"
else
  echo "FAIL: map.las point records differ"; status=1
fi
exit $status
