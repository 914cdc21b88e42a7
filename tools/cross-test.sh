#!/bin/sh
# Cross builds of issue 8, end to end (for .ci/run):
#  1. 32-bit ARM Linux (cross/arm-linux-gnueabihf.txt), no LAPACK, no malloc: builds the
#     library and the C test suite and runs the suites 'c' and 'embedded' under qemu-arm.
#  2. Bare-metal Cortex-M7 and Cortex-M4F (cross/cortex-m*.txt), no LAPACK, no malloc, no
#     stdio: builds the static library, checks with nm that it references neither the
#     allocator nor stdio, links examples/baremetal, runs it on the emulated MPS2 board
#     (qemu-system-arm, semihosting) and reports the code sizes.
# Installs the Debian packages it needs when they are missing (with sudo when not run as
# root, as tools/bootstrap does), then checks that the ARM Linux cross compiler links and
# qemu-arm runs a program before the long builds; libc6-dev-armhf-cross
# is named although gcc-arm-linux-gnueabihf recommends it: --no-install-recommends drops it,
# and without it the cross compiler cannot link a program.
# usage: tools/cross-test.sh [BUILD-PREFIX]   (default: build-cross → build-cross-arm, …)
# ARM_OPTIONS overrides the meson options of the ARM Linux build (default
# "-Dlapack=disabled -Dmalloc=disabled").
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
prefix=${1:-$src/build-cross}
case $prefix in /*) ;; *) prefix=$(pwd)/$prefix ;; esac
jobs=${CROSS_JOBS:-2}

need_pkgs=
have() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'install ok installed'; }
for p in gcc-arm-linux-gnueabihf libc6-dev-armhf-cross qemu-user qemu-system-arm gcc-arm-none-eabi \
         libnewlib-arm-none-eabi libcmocka-dev:armhf; do
  have "$p" || need_pkgs="$need_pkgs $p"
done
sudo=
[ "$(id -u)" = 0 ] || sudo=sudo
if [ -n "$need_pkgs" ]; then
  echo "== installing:$need_pkgs"
  dpkg --print-foreign-architectures | grep -qx armhf || $sudo dpkg --add-architecture armhf
  $sudo apt-get update -q >/dev/null
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends $need_pkgs >/dev/null
fi
# the failure of a fresh machine (issue 17: "arm-linux-gnueabihf-gcc can not compile
# programs"), said at once and plainly rather than by meson after the set-up
probe=$(mktemp -d)
printf '#include <stdio.h>\nint main(void) { puts("ok"); return 0; }\n' >"$probe/probe.c"
if ! arm-linux-gnueabihf-gcc "$probe/probe.c" -o "$probe/probe" ||
   [ "$(qemu-arm -L /usr/arm-linux-gnueabihf "$probe/probe")" != ok ]; then
  rm -rf "$probe"
  echo "cross-test: arm-linux-gnueabihf-gcc cannot link, or qemu-arm cannot run, a program" >&2
  exit 1
fi
rm -rf "$probe"

setup() { # dir, meson options...
  d=$1; shift
  if [ -d "$d" ]; then
    meson setup --reconfigure "$d" "$src" "$@" >/dev/null
  else
    meson setup "$d" "$src" "$@" >/dev/null
  fi
}

arm=$prefix-arm
# shellcheck disable=SC2086
set -- ${ARM_OPTIONS:--Dlapack=disabled -Dmalloc=disabled}
echo "== ARM Linux (armhf), $*, tests under qemu-arm"
setup "$arm" --cross-file "$src/cross/arm-linux-gnueabihf.txt" --werror \
  "$@" -Dtools=false
ninja -C "$arm" -j "$jobs" >"$arm.ninja.log" 2>&1 || { tail -n 30 "$arm.ninja.log"; exit 1; }
failed=
meson test -C "$arm" --suite c --suite embedded --print-errorlogs --num-processes "$jobs" \
  --timeout-multiplier 4 ||
  failed="$failed armhf-tests"

sizes=
for cpu in m7 m4; do
  echo "== bare-metal Cortex-${cpu}, -Dlapack=disabled -Dmalloc=disabled -Dstdio=disabled"
  d=$prefix-$cpu
  setup "$d" --cross-file "$src/cross/cortex-$cpu.txt" --werror \
    -Dlapack=disabled -Dmalloc=disabled -Dstdio=disabled -Dtests=false -Dtools=false
  # the static library only: a shared library means nothing without an OS
  ninja -C "$d" -j "$jobs" src/libporient.a >"$d.ninja.log" 2>&1 || { tail -n 30 "$d.ninja.log"; exit 1; }
  for kind in malloc stdio; do
    sh "$src/tests/embedded/check_symbols.sh" arm-none-eabi-nm "$d/src/libporient.a" "$kind" ||
      failed="$failed cortex-$cpu-no-$kind"
  done
  arch=$(sed -n "s/^arch = \[\(.*\)\]/\1/p" "$src/cross/cortex-$cpu.txt" | tr -d "',")
  # shellcheck disable=SC2086
  arm-none-eabi-gcc $arch -std=c99 -O2 -Wall -Wextra -pedantic -Werror -ffreestanding \
    -ffunction-sections -fdata-sections -I"$src/include" \
    "$src/examples/baremetal/main.c" "$d/src/libporient.a" -lm \
    --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections -o "$d/baremetal.elf"
  # the same example on the emulated MPS2 board of this core, result by semihosting
  board=mps2-an500
  [ "$cpu" = m4 ] && board=mps2-an386
  # shellcheck disable=SC2086
  arm-none-eabi-gcc $arch -std=c99 -O2 -Wall -Wextra -pedantic -Werror -ffreestanding \
    -ffunction-sections -fdata-sections -I"$src/include" -nostartfiles \
    -T "$src/examples/baremetal/mps2.ld" "$src/examples/baremetal/main.c" \
    "$src/examples/baremetal/startup_mps2.c" "$d/src/libporient.a" -lm \
    --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections -o "$d/baremetal-$board.elf"
  if timeout 60 qemu-system-arm -M "$board" -cpu "cortex-$cpu" -nographic -monitor none \
       -serial none -semihosting-config enable=on,target=native \
       -kernel "$d/baremetal-$board.elf"; then
    echo "ran $d/baremetal-$board.elf on qemu-system-arm -M $board"
  else
    failed="$failed cortex-$cpu-run"
  fi
  lib=$(arm-none-eabi-size -t "$d/src/libporient.a" | awk 'END {print $1 + $2}')
  elf=$(arm-none-eabi-size "$d/baremetal.elf" | awk 'NR == 2 {print $1 + $2}')
  echo "linked $d/baremetal.elf"
  sizes="$sizes
cortex-$cpu  libporient.a text+data $lib bytes; example (with newlib-nano, libm) $elf bytes"
done
armlib=$(arm-linux-gnueabihf-size -t "$arm/src/libporient.a" | awk 'END {print $1 + $2}')
echo "== code size"
echo "armhf       libporient.a text+data $armlib bytes (-O2, no LAPACK, no malloc)$sizes"
if [ -n "$failed" ]; then
  echo "cross-test: FAILED:$failed"
  exit 1
fi
echo "cross-test: OK"
