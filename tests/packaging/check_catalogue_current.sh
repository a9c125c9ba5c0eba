#!/usr/bin/env bash
# The committed zh_CN catalogue holds exactly the strings the sources translate: lupdate, run
# on the same sources as the update_translations target into a copy of it, adds no string
# (nothing unfinished) and drops none. Extra source files (for the test that this check fails)
# are given after the first two arguments.
# Usage: check_catalogue_current.sh <source dir> <lupdate> [extra source...]
set -euo pipefail
src=$1
lupdate=$2
shift 2
committed="$src/translations/uav-mapfusion_zh_CN.ts"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$committed" "$tmp/catalogue.ts"
# Headers first: lupdate resolves a .cpp's namespaces from the headers it has parsed.
"$lupdate" -silent -no-obsolete -locations none -I "$src" \
  "$src"/widgets/*.h "$src"/ui/*.h "$src"/widgets/*.cpp "$src"/ui/*.cpp "$src/app/main_gui.cpp" \
  "$@" -ts "$tmp/catalogue.ts" 2>"$tmp/lupdate.log" || { cat "$tmp/lupdate.log"; exit 1; }
# "context | source" per message, sorted (lupdate may order them differently).
sources() {
  awk '/<name>/ { gsub(/.*<name>|<\/name>.*/, ""); context = $0 }
       /<source>/ { line = $0; gsub(/.*<source>|<\/source>.*/, "", line); print context " | " line }' \
    "$1" | sort
}
missing=$(diff <(sources "$committed") <(sources "$tmp/catalogue.ts") | grep '^>' || true)
gone=$(diff <(sources "$committed") <(sources "$tmp/catalogue.ts") | grep '^<' || true)
unfinished=$(grep -c 'type="unfinished"' "$tmp/catalogue.ts" || true)
status=0
if [ -n "$missing" ] || [ "$unfinished" -gt 0 ]; then
  echo "strings in the sources that the catalogue lacks ($unfinished untranslated):"
  echo "$missing" | sed 's/^> /  /'
  status=1
fi
if [ -n "$gone" ]; then
  echo "strings in the catalogue that no source uses any more:"
  echo "$gone" | sed 's/^< /  /'
  status=1
fi
if [ "$status" -ne 0 ]; then
  echo "run: cmake --build <build dir> --target update_translations, then translate"
  exit 1
fi
echo "catalogue current: $(sources "$committed" | wc -l) strings"
