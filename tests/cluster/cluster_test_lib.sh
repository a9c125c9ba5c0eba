# Shared by the cluster tests (sourced): the tool check, a single-node cluster for the test's
# lifetime, and the comparison of two runs' poses.

# Exits 77 (ctest: skipped) unless every named tool is installed.
require_tools() {
  for tool in "$@"; do
    command -v "$tool" > /dev/null || { echo "SKIP: $tool not installed (slurm-wlm, munge)"; exit 77; }
  done
}

# Starts the cluster below "$work/cluster" (scripts/slurm-local.sh), stopped and removed with
# "$work" when the test exits; exports SLURM_CONF.
start_cluster() {
  local src=$1
  trap 'bash "'"$src"'/scripts/slurm-local.sh" stop "$work/cluster" || true; rm -rf "$work"' EXIT
  bash "$src/scripts/slurm-local.sh" start "$work/cluster"
  export SLURM_CONF=$work/cluster/slurm.conf
}

# Every poses/*.txt of run folder $1 against the same file of run folder $2: the same
# timestamps, translations within 1e-6 m. Prints the largest difference per file; returns 1
# when a file is missing or differs.
compare_poses() {
  local local_dir=$1 remote_dir=$2 result=0 name worst
  for local in "$local_dir"/poses/*.txt; do
    name=$(basename "$local")
    [ -f "$remote_dir/poses/$name" ] || { echo "FAIL: no poses/$name in $remote_dir"; result=1; continue; }
    # Largest |Δ| over the translations (columns 2-4) of lines with the same timestamp order.
    worst=$(paste -d' ' <(grep -v '^#' "$local") <(grep -v '^#' "$remote_dir/poses/$name") | awk '
      { n = NF / 2; if ($1 != $(n + 1)) { print "time"; exit }
        for (i = 2; i <= 4; ++i) { d = $i - $(n + i); if (d < 0) d = -d; if (d > m) m = d } }
      END { printf "%.3g", m + 0 }')
    echo "poses/$name: largest difference $worst m"
    if [ "$worst" = time ] || ! awk -v w="$worst" 'BEGIN { exit !(w <= 1e-6) }'; then
      echo "FAIL: poses/$name differ"; result=1
    fi
  done
  return $result
}
