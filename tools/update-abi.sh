#!/bin/sh
# Regenerate the reviewed ABI baseline abi/porient.abi from a build (after reviewing the
# change: new functions need their own version node once 0.1 is released).
# usage: tools/update-abi.sh [BUILDDIR]
set -eu
build=${1:-build}
top=$(cd "$(dirname "$0")/.." && pwd)
abidw --headers-dir "$top/include" --no-corpus-path --no-comp-dir-path \
  --out-file "$top/abi/porient.abi" "$build/src/libporient.so"
echo "wrote $top/abi/porient.abi"
