#!/usr/bin/env bash
# The demo project as a Slurm workflow (`batch --engine slurm --submit`) on a single-node
# cluster started here gives what `run` gives on this machine: every session's poses to 1e-6 m
# and a map with the same point count, bounds and points per session. One export task is
# killed while it runs; the workflow then stops (the merge is cancelled), and submitting it
# again runs only that task and the merge. Skips (77) when Slurm or munge is not installed.
# Usage: test_slurm_batch.sh <uav-mapfusion-cli> <source dir>
set -euo pipefail
cli=$1
src=$2
for tool in sbatch squeue scancel slurmctld slurmd munged; do
  command -v "$tool" > /dev/null || { echo "SKIP: $tool not installed (slurm-wlm, munge)"; exit 77; }
done
work=$(mktemp -d)
trap 'bash "$src/scripts/slurm-local.sh" stop "$work/cluster" || true; rm -rf "$work"' EXIT
bash "$src/scripts/slurm-local.sh" start "$work/cluster"
export SLURM_CONF=$work/cluster/slurm.conf
status=0
fail() { echo "FAIL: $*"; status=1; }

project=$("$cli" demo-project --out "$work/demo" --quiet)
"$cli" run "$project" --out "$work/local" --quiet > "$work/local.log" 2>&1
batch=("$cli" batch "$project" --out "$work/batch" --cache "$work/cache" --tiles 3)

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
grep -q '^export      0  missing' "$work/status1.log" || fail "export part 1 is not missing"
grep -q '^solve       0  done' "$work/status1.log" || fail "the solve step is not done"
[ "$(grep -c '^prepare .* done' "$work/status1.log")" = 4 ] || fail "not every prepare is done"

# Submitted again: only the killed part and the merge.
"${batch[@]}" --engine slurm --submit | tee "$work/submit2.log"
grep -q 'export.sbatch: export, 1 task' "$work/submit2.log" || fail "resubmission redoes more parts"
grep -q 'merge.sbatch' "$work/submit2.log" || fail "no merge resubmitted"
if grep -q 'prepare.sbatch\|solve.sbatch' "$work/submit2.log"; then
  fail "resubmission redoes a finished step"
fi
grep -q -- '--array=1$' "$work/batch/workflow/export.sbatch" || fail "the array is not just part 1"
wait_for_queue
"${batch[@]}" --status > "$work/status2.log" || fail "not complete after the resubmission"
tail -1 "$work/status2.log"

for local in "$work"/local/poses/*.txt; do
  name=$(basename "$local")
  remote=$work/batch/poses/$name
  [ -f "$remote" ] || { fail "the workflow wrote no poses/$name"; continue; }
  worst=$(paste -d' ' <(grep -v '^#' "$local") <(grep -v '^#' "$remote") | awk '
    { n = NF / 2; if ($1 != $(n + 1)) { print "time"; exit }
      for (i = 2; i <= 4; ++i) { d = $i - $(n + i); if (d < 0) d = -d; if (d > m) m = d } }
    END { printf "%.3g", m + 0 }')
  echo "poses/$name: largest difference $worst m"
  [ "$worst" != time ] && awk -v w="$worst" 'BEGIN { exit !(w <= 1e-6) }' ||
    fail "poses/$name differ"
done
# Count, bounds and points per session (point source id), as the readers see them.
summary() { "$cli" check "$1" | sed 's/^ok: [^(]*//'; }
summary "$work/local/map.las" > "$work/local.las.txt"
summary "$work/batch/map.las" > "$work/batch.las.txt"
echo "run:   $(cat "$work/local.las.txt")"
echo "batch: $(cat "$work/batch.las.txt")"
cmp -s "$work/local.las.txt" "$work/batch.las.txt" || fail "the maps differ"
[ -f "$work/batch/report.json" ] || fail "no report.json"
exit $status
