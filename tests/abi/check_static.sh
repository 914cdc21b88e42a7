#!/bin/sh
# ABI gate: the static library defines no global symbol outside the po_ (public) and poi_
# (internal) prefixes, so linking it into a program cannot clash with the program's names.
# usage: check_static.sh LIB.a
set -eu
bad=$(nm -g --defined-only "$1" | awk 'NF == 3 {print $3}' | grep -vE '^(po_|poi_)' || true)
if [ -n "$bad" ]; then
  echo "FAIL: global symbols without the po_/poi_ prefix in $1:" >&2
  echo "$bad" >&2
  exit 1
fi
echo "static OK: $(nm -g --defined-only "$1" | awk 'NF == 3' | wc -l) global symbols, all po_/poi_"
