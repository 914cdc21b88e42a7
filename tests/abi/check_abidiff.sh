#!/bin/sh
# ABI gate: the ABI of the built library equals the reviewed baseline abi/porient.abi.
# Any change, even an addition, fails until the baseline is updated on purpose with
# tools/update-abi.sh (and the change reviewed: additions need a new version node).
# usage: check_abidiff.sh LIB.so SRCDIR
set -eu
lib=$1 src=$2
base="$src/abi/porient.abi"
if ! command -v abidiff >/dev/null 2>&1; then
  echo "FAIL: abidiff not found (Debian package abigail-tools)" >&2
  exit 1
fi
if abidiff --headers-dir2 "$src/include" "$base" "$lib" > /tmp/porient-abidiff.$$ 2>&1; then
  rm -f /tmp/porient-abidiff.$$
  echo "abidiff OK: ABI equals abi/porient.abi"
  exit 0
fi
cat /tmp/porient-abidiff.$$
rm -f /tmp/porient-abidiff.$$
echo "FAIL: the ABI changed; review it, then run tools/update-abi.sh BUILDDIR" >&2
exit 1
