#!/usr/bin/env bash
# Fails when the given executable's dynamic dependencies contain a Qt5 library, or lack Qt6.
set -euo pipefail
exe=$1
deps=$(ldd "$exe")
if grep -E 'libQt5' <<<"$deps"; then
  echo "FAIL: $exe links Qt5 libraries (above)"
  exit 1
fi
grep -q 'libQt6Widgets' <<<"$deps" || { echo "FAIL: $exe does not link Qt6 Widgets"; exit 1; }
echo "OK: $exe has $(grep -c 'libQt6' <<<"$deps") Qt6 libraries and no Qt5 library"
