#!/usr/bin/env bash
# The demo project as a Slurm workflow (`batch --engine slurm --submit`: prepare per session,
# verify-loops in two slices, solve, three export parts, merge) on a single-node cluster
# started here gives what `run` gives on this machine: every session's poses to 1e-6 m and a
# map with the same point count, bounds and points per session. One export task is
# killed while it runs; the workflow then stops (the merge is cancelled), and submitting it
# again runs only that task and the merge. Skips (77) when Slurm or munge is not installed.
# Usage: test_slurm_batch.sh <uav-mapfusion-cli> <source dir>
set -euo pipefail
cli=$1
src=$2
source "$src/tests/cluster/cluster_test_lib.sh"
require_tools sbatch squeue scancel slurmctld slurmd munged
work=$(mktemp -d)
start_cluster "$src"
status=0
fail() { echo "FAIL: $*"; status=1; }

project=$("$cli" demo-project --out "$work/demo" --quiet)
"$cli" run "$project" --out "$work/local" --quiet > "$work/local.log" 2>&1
batch=("$cli" batch "$project" --out "$work/batch" --cache "$work/cache" --loop-parts 2 --tiles 3)

# Queue empty: every job of the submission has ended one way or another.
wait_for_queue() {
  for _ in $(seq 1 3000); do
    [ -z "$(squeue -h -o %i 2>/dev/null)" ] && return 0
    sleep 0.2
  done
  echo "FAIL: the queue did not drain"; squeue; exit 1
}

"${batch[@]}" --engine slurm --submit | tee "$work/submit1.log"
export_job=$(awk '$2 == "export" { print $3 }' "$work/submit1.log")
[ -n "$export_job" ] || { echo "FAIL: no export job submitted"; exit 1; }
# Kill export part 1 as soon as it runs (parts read every scan: seconds of work).
killed=no
for _ in $(seq 1 3000); do
  if squeue -h -j "$export_job" -o '%i %T' 2>/dev/null | grep -q "^${export_job}_1 RUNNING"; then
    sleep 1
    scancel "${export_job}_1" && killed=yes
    break
  fi
  [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
  sleep 0.2
done
wait_for_queue
echo "killed export part 1 mid-way: $killed"
[ "$killed" = yes ] || fail "export part 1 was never seen running"
set +e
"${batch[@]}" --status > "$work/status1.log"
code=$?
set -e
cat "$work/status1.log"
[ "$code" = 3 ] || fail "the status after the kill says complete (exit $code)"
step_is() { awk -v k="$1" -v i="$2" -v s="$3" '$1 == k && $2 == i && $3 == s { f = 1 } END { exit !f }' "$work/status1.log"; }
step_is export 0 missing || fail "export part 1 is not missing"
step_is solve 0 done || fail "the solve step is not done"
step_is verify-loops 0 done && step_is verify-loops 1 done || fail "a loop slice is not done"
[ "$(awk '$1 == "prepare" && $3 == "done"' "$work/status1.log" | wc -l)" = 4 ] ||
  fail "not every prepare is done"

# Submitted again: only the killed part and the merge.
"${batch[@]}" --engine slurm --submit | tee "$work/submit2.log"
grep -q 'export.sbatch: export, 1 task' "$work/submit2.log" || fail "resubmission redoes more parts"
grep -q 'merge.sbatch' "$work/submit2.log" || fail "no merge resubmitted"
if grep -q 'prepare.sbatch\|verify-loops.sbatch\|solve.sbatch' "$work/submit2.log"; then
  fail "resubmission redoes a finished step"
fi
grep -q -- '--array=1$' "$work/batch/workflow/export.sbatch" || fail "the array is not just part 1"
wait_for_queue
"${batch[@]}" --status > "$work/status2.log" || fail "not complete after the resubmission"
tail -1 "$work/status2.log"

compare_poses "$work/local" "$work/batch" || status=1
# Count, bounds and points per session (point source id), as the readers see them.
summary() { "$cli" check "$1" | sed 's/^ok: [^(]*//'; }
summary "$work/local/map.las" > "$work/local.las.txt"
summary "$work/batch/map.las" > "$work/batch.las.txt"
echo "run:   $(cat "$work/local.las.txt")"
echo "batch: $(cat "$work/batch.las.txt")"
cmp -s "$work/local.las.txt" "$work/batch.las.txt" || fail "the maps differ"
[ -f "$work/batch/report.json" ] || fail "no report.json"
exit $status
