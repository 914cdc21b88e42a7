#!/bin/sh
# The Python package as a user installs it (issue 16): `pip wheel .` builds one wheel with
# libporient inside (pyproject.toml, meson-python), a clean venv gets that wheel and the
# pinned test dependencies (tools/requirements.txt), and the whole Python test suite runs
# against the INSTALLED package from a directory outside the source tree: no PYTHONPATH,
# no PORIENT_LIBRARY, so `import porient` can only find the wheel's copy
# (tests/python/test_package.py checks that it did, with PORIENT_EXPECT_INSTALLED=1).
# usage: tools/check-wheel.sh [BUILD]   (BUILD: a build tree with tools/porient, for the
#                                        tool's tests; default build)
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build}
case $build in /*) ;; *) build=$top/$build ;; esac
out=$top/build-wheel
rm -rf "$out"
mkdir -p "$out"
py=python3
[ -x "$top/.venv/bin/python3" ] && py=$top/.venv/bin/python3
echo "check-wheel: pip wheel $top"
"$py" -m pip wheel --no-deps --disable-pip-version-check -q -w "$out" "$top"
wheel=$(ls "$out"/porient-*.whl)
python3 -m venv "$out/venv"
"$out/venv/bin/pip" install -q --disable-pip-version-check -r "$top/tools/requirements.txt" "$wheel"
cd "$out"
env -u PYTHONPATH -u PORIENT_LIBRARY PORIENT_EXPECT_INSTALLED=1 \
  PORIENT_TEST_DATA="$top/tests/data" PORIENT_TOOL="$build/tools/porient" \
  "$out/venv/bin/python" -m pytest -q -p no:cacheprovider "$top/tests/python"
