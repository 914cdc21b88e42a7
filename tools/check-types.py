#!/usr/bin/env python3
"""mypy over the Python package porient, with pyproject.toml's [tool.mypy] settings
(meson test python-types). Exits 77, which meson counts as skipped, when mypy is not
installed (`tools/bootstrap` installs it from tools/requirements.txt).

usage: check-types.py [CACHE_DIR]     (the cache defaults to build/mypy-cache)
"""
import importlib.util
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]

if importlib.util.find_spec("mypy") is None:
    print("mypy is not installed: skipped")
    sys.exit(77)
cache = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build" / "mypy-cache")
sys.exit(subprocess.call([sys.executable, "-m", "mypy", "--config-file",
                          str(ROOT / "pyproject.toml"), "--ignore-missing-imports",
                          "--cache-dir", cache, str(ROOT / "bindings" / "python" / "porient")],
                         cwd=ROOT))
