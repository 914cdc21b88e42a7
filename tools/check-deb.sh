#!/bin/sh
# The Debian packages as a user installs them (issue 17):
#  1. the packaging tools and debian/control's Build-Depends (tools/bootstrap-deb);
#  2. `dpkg-buildpackage -us -uc -b` in a scratch copy of the source tree (its tracked and
#     new files: never the tree's build*/ or .venv), with nocheck (the test suite runs in
#     CI's other steps; debian/rules configures without the tests then);
#  3. lintian over the .changes: an error fails, warnings are printed;
#  4. the four .debs installed into the system (apt-get install ./x.deb, which pulls their
#     dependencies), then, against the installed packages only: the README's C example
#     compiled and run with `pkg-config --cflags --libs porient`, and linked fully static
#     with `pkg-config --static`; the README's Python example and an import check with the
#     system's /usr/bin/python3 (not the venv), which must load /usr/lib's libporient.so.0;
#     the installed tool on the bundled sample; the man pages found by man;
#  5. the packages removed again (also when a step failed).
# usage: tools/check-deb.sh [SCRATCH]       (default: build-deb in the source tree)
set -eu
t0=$(date +%s)
stamp() { echo "check-deb: [$(( $(date +%s) - t0 )) s] $*"; }
top=$(cd "$(dirname "$0")/.." && pwd)
scratch=${1:-$top/build-deb}
case $scratch in /*) ;; *) scratch=$top/$scratch ;; esac
sudo=
[ "$(id -u)" = 0 ] || sudo=sudo
pkgs="libporient0 libporient-dev porient-tools python3-porient"

"$top/tools/bootstrap-deb"

rm -rf "$scratch"
mkdir -p "$scratch/porient"
# the source as committed or about to be: tracked and untracked-but-not-ignored files
(cd "$top" && git ls-files -z --cached --others --exclude-standard |
  xargs -0 sh -c 'for f; do [ -e "$f" ] && printf "%s\n" "$f"; done' sh |
  tar -cf - -T -) | tar -xf - -C "$scratch/porient"
stamp "dpkg-buildpackage -us -uc -b in $scratch/porient"
(cd "$scratch/porient" && DEB_BUILD_OPTIONS="nocheck noddebs parallel=2" \
  dpkg-buildpackage -us -uc -b >"$scratch/build.log" 2>&1) ||
  { tail -40 "$scratch/build.log"; echo "check-deb: FAIL: dpkg-buildpackage" >&2; exit 1; }
ls "$scratch"/*.deb

stamp "lintian"
lrc=0
lintian --fail-on error "$scratch"/*.changes >"$scratch/lintian.log" 2>&1 || lrc=$?
grep -v '^running with root privileges' "$scratch/lintian.log" || true
[ "$lrc" = 0 ] || { echo "check-deb: FAIL: lintian reports errors" >&2; exit 1; }

cleanup() {
  stamp "removing $pkgs"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get purge -y -qq $pkgs >/dev/null 2>&1 || true
  stamp "removed"
}
trap cleanup EXIT
debs=
for p in $pkgs; do debs="$debs $(ls "$scratch/${p}"_*.deb)"; done
stamp "apt-get install$debs"
# shellcheck disable=SC2086
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends $debs \
  >"$scratch/install.log" 2>&1 || { cat "$scratch/install.log"; exit 1; }

# from now on nothing of the source tree's builds or venv: a clean environment
cd "$scratch"
unset PKG_CONFIG_PATH PYTHONPATH PORIENT_LIBRARY LD_LIBRARY_PATH || true
src=$scratch/porient
# README's C example (README checks that its block is examples/first.c), with its command
cc "$src/examples/first.c" $(pkg-config --cflags --libs porient) -o first && ./first |
  tee first.out
grep -q '^c = 800.000000' first.out
objdump -p first | grep -q 'NEEDED.*libporient.so.0' ||
  { echo "check-deb: FAIL: first does not need libporient.so.0" >&2; exit 1; }
if printf 'int main(void){return 0;}\n' | cc -static -x c - -o probe 2>/dev/null; then
  # shellcheck disable=SC2046
  cc -static "$src/examples/first.c" $(pkg-config --static --cflags --libs porient) \
    -o first-static && ./first-static | grep -q '^c = 800.000000'
  echo "check-deb: static link OK ($(pkg-config --static --libs porient))"
fi
# the system Python with the installed package, from a directory without a porient/
/usr/bin/python3 - <<'PY'
import pathlib, re, porient
lib = porient._lib.lib._name
assert lib == "libporient.so.0", lib                       # the SONAME: ldconfig's library
assert porient.__file__.startswith("/usr/lib/python3/dist-packages/"), porient.__file__
text = pathlib.Path("porient/README.md").read_text(encoding="utf-8")
exec(re.findall(r"```python\n(.*?)```", text, re.S)[0], {})  # README's Python example
print("check-deb: python3-porient OK:", porient.__file__, lib, porient._lib.PACKAGE_VERSION)
PY
# the installed tool (porient-tools) on the bundled sample: a camera in the exchange format
[ "$(command -v porient)" = /usr/bin/porient ]
porient dlt "$src/tests/data/samples/house-000.xyz" >house.pcam
head -n 1 house.pcam | grep -q '^porient-cameras 1' && grep -q '^P ' house.pcam
man -w porient >/dev/null && man -w 1 porient >/dev/null && man -w po_dlt >/dev/null &&
  man -w porient_robust >/dev/null
stamp "installed packages OK: $pkgs"
