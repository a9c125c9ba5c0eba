#!/usr/bin/env bash
# Installs every build, test and packaging dependency from Debian 12's own archive.
# Idempotent: packages already present are skipped, nothing is downloaded from elsewhere.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git clang-format
  # Qt 6 (Widgets, OpenGLWidgets, Charts, Svg, Concurrent, Test, LinguistTools)
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev qt6-charts-dev qt6-svg-dev
  qt6-tools-dev qt6-tools-dev-tools qt6-l10n-tools libgl-dev
  # Engine
  libeigen3-dev libpcl-dev libceres-dev libgeographiclib-dev nlohmann-json3-dev
  libexpected-dev libtbb-dev liblz4-dev libbz2-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  # VTK 9 (only its non-Qt modules are linked); fontconfig finds fonts for its non-Latin text
  libvtk9-dev libfontconfig-dev
  # Fuzz targets (libFuzzer via clang: scripts/fuzz.sh)
  clang libclang-rt-14-dev
  # Tests, benchmarks, packaging
  xvfb xauth libgl1-mesa-dri mesa-utils libbenchmark-dev dpkg-dev file
  # The accuracy report's PDF text and pages are checked with pdftotext / pdftoppm
  poppler-utils
  # A CJK font, so that the zh_CN screenshots (and a Chinese desktop) show glyphs, not boxes
  fonts-wqy-microhei
  # The `cluster` tests start a single-node Slurm cluster (scripts/slurm-local.sh)
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all Debian packages present"
fi

# Node.js runs the independent LAS validator (npm package copc); Debian's nodejs when absent.
if ! command -v node >/dev/null 2>&1; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -qq --no-install-recommends nodejs npm
fi
here=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -d "$here/tests/validators/node_modules/copc" ]; then
  (cd "$here/tests/validators" && npm install --no-audit --no-fund --silent)
fi
