#!/usr/bin/env bash
# The batch workflow's steps measured one by one, each in a process of its own as a cluster
# runs them: wall time, CPU time and peak RSS (the CLI's own timing line), the bytes each step
# reads (its inputs' sizes) and writes (its output's size). Prints a Markdown table for
# docs/scale-out.md.
#
#   bash scripts/bench-workflow.sh [--cli PATH] [--project FILE.json] [--loop-parts N]
#                                  [--tiles N] [--tile-size M] [--work DIR]
#
# Without --project the demo project is simulated into the work folder (default
# ~/.cache/uav-mapfusion/bench-workflow) and reused. The cache is emptied first, so every step
# runs.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=build/release/app/uav-mapfusion-cli
[ -x "$cli" ] || cli=build/ci/app/uav-mapfusion-cli
work="${HOME}/.cache/uav-mapfusion/bench-workflow"
project=
tiles=4
loop_parts=2
cell=100
while [ $# -gt 0 ]; do
  case "$1" in
    --cli) cli="$2"; shift 2 ;;
    --project) project="$2"; shift 2 ;;
    --tiles) tiles="$2"; shift 2 ;;
    --loop-parts) loop_parts="$2"; shift 2 ;;
    --tile-size) cell="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    *) echo "bench-workflow: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -x "$cli" ] || { echo "bench-workflow: no CLI at $cli (build first, or pass --cli)" >&2; exit 2; }
mkdir -p "$work"
[ -n "$project" ] || project=$("$cli" demo-project --out "$work/demo" --quiet)
cache=$work/cache out=$work/out
rm -rf "$cache" "$out"
common=(--out "$out" --cache "$cache" --loop-parts "$loop_parts" --tiles "$tiles"
  --tile-size "$cell" --quiet)
# The whole process (reading the project and its sessions included), as a job sees it.
timed() { /usr/bin/time -f "%e %M" -o "$work/time.txt" "$cli" "$@"; }

size_of() { du -sb "$@" 2>/dev/null | awk '{ s += $1 } END { printf "%.0f", s / 1e6 }'; }
scans_mb=$(python3 - "$project" <<'PY'
import json, os, sys
p = json.load(open(sys.argv[1]))
base = os.path.dirname(os.path.abspath(sys.argv[1]))
total = 0
for s in p["sessions"]:
    folder = s["path"] if os.path.isabs(s["path"]) else os.path.join(base, s["path"])
    for root, _, files in os.walk(folder):
        total += sum(os.path.getsize(os.path.join(root, f)) for f in files)
print(round(total / 1e6))
PY
)
ids=$(python3 -c 'import json,sys; print(" ".join(str(s["id"]) for s in json.load(open(sys.argv[1]))["sessions"]))' "$project")

echo "| step | step wall s | step CPU s | process wall s | peak RSS MB | reads MB | writes MB |"
echo "|---|---:|---:|---:|---:|---:|---:|"
row() {  # name, reads MB, writes MB, the CLI's line
  local line=$4
  local wall cpu process rss
  wall=$(sed -n 's/.*(\([0-9.]*\) s wall.*/\1/p' <<< "$line")
  cpu=$(sed -n 's/.* \([0-9.]*\) s CPU.*/\1/p' <<< "$line")
  read -r process rss < "$work/time.txt"
  echo "| $1 | $wall | $cpu | $process | $((rss / 1024)) | $2 | $3 |"
}
session_mb() {  # the scans of session $1
  python3 - "$project" "$1" <<'PY'
import json, os, sys
p = json.load(open(sys.argv[1]))
base = os.path.dirname(os.path.abspath(sys.argv[1]))
s = next(x for x in p["sessions"] if str(x["id"]) == sys.argv[2])
folder = s["path"] if os.path.isabs(s["path"]) else os.path.join(base, s["path"])
print(round(sum(os.path.getsize(os.path.join(r, f)) for r, _, fs in os.walk(folder) for f in fs) / 1e6))
PY
}
for id in $ids; do
  before=$(size_of "$cache"/keyframes-* "$cache"/rtk_* || echo 0)
  line=$(timed prepare "$project" --session "$id" "${common[@]}")
  after=$(size_of "$cache"/keyframes-* "$cache"/rtk_*)
  row "prepare (session $id)" "$(session_mb "$id")" "$((after - before))" "$line"
done
for part in $(seq 1 "$loop_parts"); do
  before=$(size_of "$cache"/steps/loops-*.bin || echo 0)
  line=$(timed verify-loops "$project" --part "$part/$loop_parts" "${common[@]}")
  after=$(size_of "$cache"/steps/loops-*.bin)
  row "verify-loops $part/$loop_parts" "$(size_of "$cache"/keyframes-*)" "$((after - before))" \
    "$line"
done
line=$(timed solve "$project" "${common[@]}")
row "solve" "$(size_of "$cache"/keyframes-* "$cache"/steps/loops-*.bin)" "$(size_of "$cache"/solve-*)" "$line"
for part in $(seq 1 "$tiles"); do
  before=$(size_of "$cache"/export-* || echo 0)
  line=$(timed export "$project" --tile "$part/$tiles" "${common[@]}")
  after=$(size_of "$cache"/export-*)
  row "export part $part/$tiles" "$scans_mb" "$((after - before))" "$line"
done
line=$(timed merge-tiles "$project" "${common[@]}")
row "merge-tiles" "$(size_of "$cache"/export-*)" "$(size_of "$out")" "$line"
echo
echo "scans: $scans_mb MB; the map: $(size_of "$out"/*.las) MB; project: $project"
