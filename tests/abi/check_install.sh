#!/bin/sh
# ABI gate: install into a scratch DESTDIR, build a program with
# `pkg-config --cflags --libs porient` against that install, and run it; then import the
# installed Python package, which must load the installed library by its SONAME; and link
# the README's first example fully static with `pkg-config --static`.
# usage: check_install.sh BUILDDIR SRCDIR CC
set -eu
build=$1 src=$2 cc=$3
dest=$(mktemp -d)
trap 'rm -rf "$dest"' EXIT
meson install -C "$build" --destdir "$dest" --no-rebuild --quiet >/dev/null
pcdir=$(dirname "$(find "$dest" -name porient.pc | head -n 1)")
export PKG_CONFIG_PATH="$pcdir" PKG_CONFIG_SYSROOT_DIR="$dest"
flags=$(pkg-config --cflags --libs porient)
# shellcheck disable=SC2086
$cc -std=c99 -pedantic -Werror "$src/tests/abi/consumer.c" -o "$dest/consumer" $flags
libdir=$(pkg-config --variable=libdir porient)
soname=$(objdump -p "$libdir/libporient.so" | awk '/SONAME/ {print $2}')
case "$soname" in
  libporient.so.[0-9]*) ;;
  *) echo "FAIL: SONAME is '$soname'" >&2; exit 1 ;;
esac
test -f "$(pkg-config --variable=includedir porient)/porient.h"
# the man pages (docs/meson.build): the overview, a function's page, the tool's
for page in man3/porient.3 man3/po_dlt.3 man1/porient.1; do
  [ -n "$(find "$dest" -path "*/man/$page" | head -n 1)" ] ||
    { echo "FAIL: meson install did not install $page" >&2; exit 1; }
done
LD_LIBRARY_PATH="$libdir" "$dest/consumer"
# the README's first example linked fully static with `pkg-config --static` alone (its
# Libs.private must list LAPACK, BLAS, the Fortran runtime and libm in link order); skipped
# where the toolchain has no static C library
if printf 'int main(void){return 0;}\n' | $cc -static -x c - -o "$dest/probe" 2>/dev/null; then
  sflags=$(pkg-config --static --cflags --libs porient)
  # shellcheck disable=SC2086
  $cc -std=c99 -static "$src/examples/first.c" -o "$dest/first-static" $sflags
  if objdump -p "$dest/first-static" | grep -q NEEDED; then
    echo "FAIL: first-static needs shared libraries" >&2; exit 1
  fi
  "$dest/first-static" | grep -q '^c = 800.000000' ||
    { echo "FAIL: the static first example printed something else" >&2; exit 1; }
  echo "static link OK: examples/first.c with pkg-config --static: $sflags"
fi
# the Python package of the install (meson install puts it into site-packages), with the
# venv's numpy when there is one; it must find the installed library, not the build's
py=python3
[ -x "$src/.venv/bin/python3" ] && py=$src/.venv/bin/python3
pkg=$(find "$dest" -path '*/porient/__init__.py' | head -n 1)
# PEP 561: the package's type hints are installed with it
if [ -n "$pkg" ] && ! [ -f "$(dirname "$pkg")/py.typed" ]; then
  echo "FAIL: no py.typed beside $pkg" >&2; exit 1
fi
if [ -n "$pkg" ] && "$py" -c 'import numpy' 2>/dev/null; then
  got=$(cd "$dest" && env -u PORIENT_LIBRARY PYTHONPATH="$(dirname "$(dirname "$pkg")")" \
    LD_LIBRARY_PATH="$libdir" "$py" -c 'import porient; print(porient._lib.lib._name, porient.__file__)')
  case "$got" in
    "$soname $dest"/*) ;;
    *) echo "FAIL: the installed Python package loaded: $got" >&2; exit 1 ;;
  esac
  echo "installed Python package OK: $got"
fi
echo "install OK: SONAME $soname, pkg-config: $flags"
