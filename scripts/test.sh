#!/usr/bin/env bash
# Installs what is missing, builds (warnings as errors) and runs the whole test suite under one
# Xvfb, then the core tests again under AddressSanitizer + UBSan, then builds and installs the
# Debian package and runs the installed executables. Between the two, every reader's fuzz target
# runs for a fixed budget on its seed corpus. Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh

export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d)}
chmod 700 "$XDG_RUNTIME_DIR"
export QT_QPA_PLATFORM=xcb
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-8G}

echo "== build (release, warnings as errors)"
cmake --preset ci
cmake --build --preset ci
echo "== tests (all labels, under Xvfb)"
xvfb-run -a -s "-screen 0 1280x1024x24" ctest --preset ci -j2
echo "== core tests under AddressSanitizer + UndefinedBehaviorSanitizer"
cmake --preset asan-ubsan
cmake --build --preset asan-ubsan
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --preset asan-ubsan -j2
echo "== fuzz targets of the readers (libFuzzer, ASan + UBSan), ${UMF_FUZZ_SECONDS:-30} s each"
bash scripts/fuzz.sh "${UMF_FUZZ_SECONDS:-30}"
echo "== Debian package"
bash scripts/package.sh build/ci
