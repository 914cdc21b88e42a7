#!/bin/sh
# ABI gate: install into a scratch DESTDIR, build a program with
# `pkg-config --cflags --libs porient` against that install, and run it.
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
LD_LIBRARY_PATH="$libdir" "$dest/consumer"
echo "install OK: SONAME $soname, pkg-config: $flags"
