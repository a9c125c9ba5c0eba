#!/usr/bin/env bash
# Builds the .deb with CPack from a configured build folder, installs it, checks that both
# installed executables run, and removes it again.
set -euo pipefail
build=${1:-build/ci}
(cd "$build" && cpack -G DEB > cpack.log)
deb=$(ls -t "$build"/uav-mapfusion_*.deb | head -1)
echo "package: $deb"
dpkg-deb --info "$deb" | grep -E 'Package|Version|Depends' | cut -c1-200
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "./$deb" > /dev/null
/usr/bin/uav-mapfusion --version
/usr/bin/uav-mapfusion-cli --version | head -1
test -f /usr/share/applications/uav-mapfusion.desktop
test -f /usr/share/icons/hicolor/scalable/apps/uav-mapfusion.svg
dpkg -r uav-mapfusion > /dev/null
echo "package: installs, runs and removes cleanly"
