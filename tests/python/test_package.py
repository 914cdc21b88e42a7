"""The package itself: versions, where the library comes from, and the refusal of a library
of another version (issue 16). Under tools/check-wheel.sh (PORIENT_EXPECT_INSTALLED=1) the
package must be the installed wheel, with its library inside it."""

import os
import pathlib
import re
import subprocess
import sys

import pytest

import porient
from porient import _lib

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_versions_agree():
    """The package, the library it loaded and meson.build's project() say one version."""
    assert porient.__version__ == porient.version() == _lib.PACKAGE_VERSION
    text = (ROOT / "meson.build").read_text()
    m = re.search(r"project\('porient',[^)]*?version : '([^']+)'", text, re.S)
    assert m and m.group(1) == _lib.PACKAGE_VERSION


def test_library_of_another_version_is_refused(monkeypatch):
    """A library whose po_version() is not the package's is not loaded, and the error names
    both versions (here: the package pretends to be 9.9.9)."""
    path = _lib.lib._name
    monkeypatch.setattr(_lib, "PACKAGE_VERSION", "9.9.9")
    real = re.escape(porient.version())
    with pytest.raises(OSError, match=rf"libporient {real}, but this package is 9\.9\.9"):
        _lib._open(path)


def test_import_from_another_directory(tmp_path):
    """`import porient` works from any directory (here a fresh one), with this environment
    (its relative PYTHONPATH and PORIENT_LIBRARY made absolute: they name this directory's
    files, as they did for this process)."""
    env = dict(os.environ)
    for var in ("PYTHONPATH", "PORIENT_LIBRARY"):
        if env.get(var):
            env[var] = os.pathsep.join(os.path.abspath(p) if p else p
                                       for p in env[var].split(os.pathsep))
    r = subprocess.run([sys.executable, "-c", "import porient; print(porient.version())"],
                       cwd=tmp_path, env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == _lib.PACKAGE_VERSION


def test_library_location():
    """PORIENT_LIBRARY wins when set; an installed package loads the library inside it."""
    loaded = pathlib.Path(_lib.lib._name).resolve()
    if os.environ.get("PORIENT_LIBRARY"):
        assert loaded == pathlib.Path(os.environ["PORIENT_LIBRARY"]).resolve()
    if os.environ.get("PORIENT_EXPECT_INSTALLED") == "1":
        pkg = pathlib.Path(porient.__file__).resolve().parent
        assert pkg != ROOT / "bindings" / "python" / "porient", "the source tree's package"
        assert pathlib.Path(sys.prefix).resolve() in pkg.parents, f"{pkg}: not in {sys.prefix}"
        assert loaded.parent == pkg and loaded.name.startswith(_lib.SONAME)
