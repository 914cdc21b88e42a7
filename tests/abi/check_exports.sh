#!/bin/sh
# ABI gate: the dynamic symbols of libporient.so equal the version script, each carries
# the version node, and both equal the functions the public headers declare.
# usage: check_exports.sh LIB.so MAPFILE INCLUDEDIR
set -eu
lib=$1 map=$2 inc=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# exported (defined) symbols with their versions, without the version node itself
nm -D --defined-only --with-symbol-versions "$lib" | awk '{print $3}' | grep -v '^PORIENT_' \
  | sort > "$tmp/exported_versioned"
sed 's/@.*//' "$tmp/exported_versioned" | sort -u > "$tmp/exported"
# names listed in the map (lines "    po_name;")
grep -oE '^[[:space:]]*po_[a-z0-9_]+;' "$map" | tr -d ' \t;' | sort > "$tmp/map"
# names declared PO_API in the headers
cat "$inc"/porient.h "$inc"/porient/*.h | tr '\n' ' ' | grep -oE 'PO_API[^;(]*\(' \
  | grep -oE 'po_[a-z0-9_]+[[:space:]]*\($' | tr -d ' (' | sort -u > "$tmp/headers"
status=0
if ! diff -u "$tmp/map" "$tmp/exported"; then
  echo "FAIL: exported symbols differ from the version script $map" >&2; status=1
fi
if ! diff -u "$tmp/map" "$tmp/headers"; then
  echo "FAIL: the version script differs from the PO_API declarations in $inc" >&2; status=1
fi
if grep -v '@@PORIENT_[0-9]' "$tmp/exported_versioned" | grep . ; then
  echo "FAIL: symbols above carry no PORIENT_ version node" >&2; status=1
fi
if grep -v '^po_' "$tmp/exported"; then
  echo "FAIL: symbols above do not start with po_" >&2; status=1
fi
n=$(wc -l < "$tmp/exported")
[ "$status" = 0 ] && echo "exports OK: $n symbols, all po_ with a version node"
exit $status
