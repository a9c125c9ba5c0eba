#!/bin/bash
# The RTK alignment alone (`rtk-align --json`) on every survey of the proving ground's cache
# (~/.cache/uav-mapfusion/robustness, filled by `robustness --seed S`), one JSON array on stdout:
#   scripts/clock-offsets.sh build/ci/app/uav-mapfusion-cli [SEED] > offsets.json
#   scripts/benchmarks_table.py clock-offsets offsets.json
# About two minutes for 40 surveys: the estimator's figures without the rest of the pipeline.
set -euo pipefail
cli=$(realpath "${1:?usage: clock-offsets.sh CLI [SEED]}")
seed="${2:-2026}"
cache="${XDG_CACHE_HOME:-$HOME/.cache}/uav-mapfusion/robustness"
[ -d "$cache" ] || { echo "no proving-ground cache at $cache: run robustness first" >&2; exit 1; }
echo "["
first=1
for survey in "$cache"/random-"$seed"-*/; do
  [ -f "$survey/complete" ] || continue
  sessions=$(cd "$survey" && "$cli" rtk-align flight-* --json 2>/dev/null | sed -n '/^\[/,$p')
  [ -n "$sessions" ] || { echo "rtk-align failed on $survey" >&2; exit 1; }
  [ $first = 1 ] || echo ","
  first=0
  echo "{\"survey\": \"$(basename "$survey")\", \"sessions\": $sessions}"
done
echo "]"
