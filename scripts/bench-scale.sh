#!/usr/bin/env bash
# Survey-scale benchmark: the whole pipeline (`uav-mapfusion-cli run`, read to LAS written) on
# the `survey` preset (four 4-minute flights, 24 k points per 5 Hz scan: 115 M points, 1.8 GB of
# PCD) at 1x, 2x and 4x its size (`simulate --scale K`: K x longer flights over a K x larger
# area at the same density). Prints per scale the wall time, peak RSS and every stage's wall,
# CPU and items per second (report.json's stage_timings), and the two floors: reading the
# scans against a plain `cat` of the same files, writing the LAS against a plain sequential
# write of the same bytes (dd, fsync'd like the export).
#
#   bash scripts/bench-scale.sh [--cli PATH] [--scales "1 2 4"] [--work DIR] [--keep]
#
# The simulated surveys are kept in the work folder (default ~/.cache/uav-mapfusion/bench-scale)
# and reused; each scale needs 1.8 GB x K of disk for the scans and 4.2 GB x K for the LAS.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=build/release/app/uav-mapfusion-cli
[ -x "$cli" ] || cli=build/ci/app/uav-mapfusion-cli
scales="1 2 4"
work="${HOME}/.cache/uav-mapfusion/bench-scale"
keep=0
while [ $# -gt 0 ]; do
  case "$1" in
    --cli) cli="$2"; shift 2 ;;
    --scales) scales="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    *) echo "bench-scale: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -x "$cli" ] || { echo "bench-scale: no CLI at $cli (build first, or pass --cli)" >&2; exit 2; }
mkdir -p "$work"
summary="$work/summary.txt"
: > "$summary"

seconds() { date +%s.%N; }

for k in $scales; do
  data="$work/survey-x$k"
  if [ ! -f "$data/complete" ]; then
    rm -rf "$data"
    echo "== simulating survey x$k into $data"
    "$cli" simulate --preset survey --scale "$k" --no-reference-map --quiet --out "$data"
    touch "$data/complete"
  fi
  out="$work/run-x$k"
  rm -rf "$out"
  scan_bytes=$(du -sb "$data"/flight-*/scans 2>/dev/null | awk '{s += $1} END {print s}')
  # Read floor: the same scan files through cat (warm cache, as the run reads them after it).
  t0=$(seconds)
  find "$data" -name '*.pcd' -print0 | xargs -0 cat > /dev/null
  cat_s=$(awk -v a="$(seconds)" -v b="$t0" 'BEGIN {print a - b}')
  echo "== run survey x$k"
  /usr/bin/time -f "%e %M" -o "$work/time-x$k.txt" \
    "$cli" run "$data"/flight-* --out "$out" --quiet > "$work/run-x$k.log"
  read -r wall_s peak_kb < "$work/time-x$k.txt"
  las_bytes=$(stat -c %s "$out/map.las")
  # Write floor: the LAS's bytes written sequentially and fsync'd, as the export commits it.
  t0=$(seconds)
  dd if=/dev/zero of="$out/floor.bin" bs=4M count=$(( (las_bytes + 4194303) / 4194304 )) \
    conv=fsync status=none
  dd_s=$(awk -v a="$(seconds)" -v b="$t0" 'BEGIN {print a - b}')
  rm -f "$out/floor.bin"
  /usr/bin/python3 - "$out/report.json" "$k" "$wall_s" "$peak_kb" "$scan_bytes" "$cat_s" \
    "$las_bytes" "$dd_s" <<'EOF' | tee -a "$summary"
import json, sys
report, k, wall, peak_kb, scan_bytes, cat_s, las_bytes, dd_s = sys.argv[1:]
r = json.load(open(report))
t = {e["name"]: e for e in r["stage_timings"]}
points = t["scene_graph/read_scans"]["items"] if "scene_graph/read_scans" in t else 0
print(f"survey x{k}: {points / 1e6:.1f} M points, run {float(wall):.1f} s wall, "
      f"peak RSS {int(peak_kb) / 1048576:.2f} GiB")
print(f"{'stage':48s} {'wall s':>9s} {'CPU s':>9s} {'CPU/wall':>8s} {'items/s':>12s}")
for e in r["stage_timings"]:
    name = ("  " + e["name"] + " (thread sum)") if e["summed_over_threads"] else e["name"]
    cpu = "" if e["summed_over_threads"] else f"{e['cpu_s']:9.2f}"
    ratio = "" if e["summed_over_threads"] else f"{e['cpu_per_wall']:8.2f}"
    rate = f"{e['items_per_s']:12.1f} {e['unit']}/s" if e["items"] else ""
    print(f"{name:48s} {e['wall_s']:9.2f} {cpu:>9s} {ratio:>8s} {rate}")
read_part = t.get("export/read_scans", {}).get("wall_s", 0.0)
las_part = t.get("export/las", {}).get("wall_s", 0.0)
export_wall = t.get("export", {}).get("wall_s", 0.0)
print(f"floors: cat of the {int(scan_bytes) / 1e9:.2f} GB of scans {float(cat_s):.2f} s "
      f"(the export's read {read_part:.2f} s: {read_part / max(float(cat_s), 1e-9):.1f}x); "
      f"dd of the {int(las_bytes) / 1e9:.2f} GB LAS {float(dd_s):.2f} s "
      f"(the LAS encoding and writes {las_part:.2f} thread-s; the whole export, read to "
      f"fsync, {export_wall:.2f} s wall: {100 * float(dd_s) / max(export_wall, 1e-9):.0f} % "
      f"of the floor's speed)")
print()
EOF
  [ "$keep" = 1 ] || rm -rf "$out/map.las"
done
echo "summary in $summary"
