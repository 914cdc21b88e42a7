#!/bin/sh
# Reachability gate (issue 13): every function compiled into libporient is reachable from
# the exported po_* symbols. Builds the shared library's objects with -ffunction-sections
# -fdata-sections (one section per function and per variable), links them again as a
# shared library with the version script src/porient.map and --gc-sections: the linker
# keeps only what the exported symbols reach and names every section it drops
# (--print-gc-sections). A dropped .text.NAME section, or a named variable's, is code that
# no public function can run: it fails the check (exit 1) with the list, to be deleted,
# or called, or, if it only serves a test, compiled into that test instead of the library
# (as tests/meson.build does with linalg_builtin.c under LAPACK).
#
# usage: tools/check-reachable.sh [BUILDDIR [MESON-SETUP-OPTIONS...]]
#   default: build-reachable with the default options (LAPACK)
#   e.g.     tools/check-reachable.sh build-reachable-nolapack -Dlapack=disabled
# A new BUILDDIR is set up with -Dtests=false -Dtools=false and the two flags in c_args;
# an existing one is used as it is and must have been set up with -ffunction-sections.
# Needs no network; a few seconds once the objects are built (tools/ci-extra runs it for
# both back ends).
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build-reachable}
[ $# -gt 0 ] && shift
case $build in /*) ;; *) build=$src/$build ;; esac
if [ ! -f "$build/build.ninja" ]; then
  meson setup "$build" "$src" -Dtests=false -Dtools=false \
    "-Dc_args=-ffunction-sections -fdata-sections" "$@" >/dev/null
fi
# the shared library's link target and its objects, as ninja knows them (not a glob:
# a reconfigured tree keeps the objects of sources it no longer builds)
target=$(ninja -C "$build" -t targets all | sed -n 's/^\(src\/libporient\.so[^:]*\): c_LINKER.*/\1/p')
[ -n "$target" ] || { echo "check-reachable: no shared library target in $build" >&2; exit 2; }
ninja -C "$build" "$target" >/dev/null
objs=$(ninja -C "$build" -t query "$target" | sed -n '/^  input:/,/^  outputs:/p' \
  | sed -n 's/^ *\([^ |]*\.o\)$/\1/p')
[ -n "$objs" ] || { echo "check-reachable: no objects for $target" >&2; exit 2; }
# the C compiler of the build (gcc or clang) as the link driver
cc=$(python3 -c '
import json, sys
for t in json.load(open(sys.argv[1])):
    for s in t["target_sources"]:
        if t["type"] == "shared library" and s.get("language") == "c":
            print(" ".join(s["compiler"])); sys.exit()' "$build/meson-info/intro-targets.json" \
  2>/dev/null || true)
[ -n "$cc" ] || cc=cc
cd "$build"
for o in $objs; do
  if ! objdump -h "$o" | grep -q ' \.text\.'; then
    echo "check-reachable: $o has no per-function sections;" \
      "set up $build with -Dc_args='-ffunction-sections -fdata-sections'" >&2
    exit 2
  fi
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# undefined symbols (LAPACKE, libm) may stay undefined in this throw-away link
# shellcheck disable=SC2086
$cc -shared -o "$tmp/libreach.so" $objs "-Wl,--version-script=$src/src/porient.map" \
  -Wl,--gc-sections -Wl,--print-gc-sections 2> "$tmp/gc.log" || { cat "$tmp/gc.log" >&2; exit 2; }
# "removing unused section '.text.NAME' in file 'src/….p/FILE.c.o'": functions, and named
# variables (.data/.rodata/.bss.NAME; .rodata.cst*/.str* are pooled constants of functions)
sed -n "s/.*removing unused section '\([^']*\)' in file '[^']*\/\([^'/]*\)\.o'.*/\2 \1/p" \
  "$tmp/gc.log" | grep -E ' \.(text|data|rodata|bss)\.' \
  | grep -vE ' \.rodata\.(cst[0-9]+|str[0-9.]+)$' | sort > "$tmp/dead" || true
n=$(wc -l < "$tmp/dead")
if [ "$n" -gt 0 ]; then
  echo "FAIL: $n sections of libporient unreachable from the exported symbols (src/porient.map):"
  sed 's/^\([^ ]*\) \.[a-z]*\.\(.*\)/  \1: \2/' "$tmp/dead"
  exit 1
fi
echo "reachable OK: $(echo "$objs" | wc -w) objects, no function or variable unreachable from the exported symbols ($(basename "$build"))"
