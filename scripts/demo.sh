#!/usr/bin/env bash
# Installs what is missing, builds the two executables of the release preset (not the tests)
# and opens the GUI on the built-in demo project. Without a display it starts one (Xvfb) and
# saves a screenshot instead.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release --target uav-mapfusion uav-mapfusion-cli
gui=build/release/app/uav-mapfusion
if [ -n "${DISPLAY:-}" ]; then
  exec "$gui" --demo "$@"
fi
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d)}
chmod 700 "$XDG_RUNTIME_DIR"
echo "no DISPLAY: running under Xvfb and saving build/release/demo.png"
xvfb-run -a -s "-screen 0 1400x900x24" "$gui" --demo --screenshot build/release/demo.png "$@"
