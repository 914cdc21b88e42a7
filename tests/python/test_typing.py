"""The package's typing and documentation (issue 16): `porient.__all__`, type hints on every
public function, numpydoc docstrings, the py.typed marker. mypy itself runs as the meson test
python-types (tools/check-types.py)."""

import importlib
import inspect
import pathlib
import re
import sys

import pytest

import porient
import porient.opencv

MODULES = ["_lib", "geometry", "exchange", "distortion", "colmap", "camera", "one_image",
           "robust", "two_images", "relative", "three_images", "uncertainty",
           "residuals", "uncertain3", "homography",
           "resection"]
PACKAGE = pathlib.Path(porient.__file__).resolve().parent


def _public_functions():
    """(qualified name, function) of every public function of the package and of
    porient.opencv."""
    out = []
    mods = [(porient, porient.__all__), (porient.opencv, porient.opencv.__all__)]
    try:  # porient.batch, when its optional dependencies are installed
        batch = importlib.import_module("porient.batch")
        mods.append((batch, batch.__all__))
    except ImportError:
        pass
    for mod, names in mods:
        for name in names:
            obj = getattr(mod, name)
            if inspect.isfunction(obj):
                out.append((f"{mod.__name__}.{name}", obj))
    return out


FUNCTIONS = _public_functions()


def test_all_names_exist_once():
    """Every name in porient.__all__ exists, none twice, and it is the union of the modules'
    __all__ plus version, strerror and the opencv submodule."""
    names = porient.__all__
    assert len(names) == len(set(names))
    assert [n for n in names if not hasattr(porient, n)] == []
    expected = {"version", "strerror", "opencv"}
    for m in MODULES:
        # the module, not the attribute: porient.homography is the function of that name
        expected |= set(importlib.import_module(f"porient.{m}").__all__)
    assert set(names) == expected
    assert [n for n in porient.opencv.__all__ if not hasattr(porient.opencv, n)] == []


def test_enough_functions_checked():
    """The list is not empty by accident (120 functions today)."""
    assert len(FUNCTIONS) >= 120


@pytest.mark.parametrize("name,f", FUNCTIONS, ids=[n for n, _ in FUNCTIONS])
def test_annotated(name, f):
    """Every parameter and the return value have a type hint."""
    sig = inspect.signature(f)
    missing = [p for p, v in sig.parameters.items() if v.annotation is inspect.Parameter.empty]
    assert missing == [], f"{name}: parameters without annotation: {missing}"
    assert sig.return_annotation is not inspect.Signature.empty, f"{name}: no return type"


def _section(doc, title):
    """The lines of a numpydoc section (None if there is none)."""
    m = re.search(rf"^{title}\n-{{{len(title)}}}\n(.*?)(?=^\S[^\n]*\n-+\n|\Z)", doc, re.M | re.S)
    return None if m is None else m.group(1)


@pytest.mark.parametrize("name,f", FUNCTIONS, ids=[n for n, _ in FUNCTIONS])
def test_numpydoc(name, f):
    """A summary, then Parameters naming every parameter (if any) and Returns."""
    doc = inspect.getdoc(f)
    assert doc and doc.splitlines()[0].strip(), f"{name}: no summary line"
    params = list(inspect.signature(f).parameters)
    if params:
        sec = _section(doc, "Parameters")
        assert sec is not None, f"{name}: no Parameters section"
        documented = set()
        for line in sec.splitlines():
            if " : " in line and not line.startswith(" "):
                documented |= {p.strip().lstrip("*") for p in line.split(" : ")[0].split(",")}
        assert set(params) <= documented, f"{name}: undocumented {set(params) - documented}"
    assert _section(doc, "Returns") is not None, f"{name}: no Returns section"


def test_py_typed_and_future_annotations():
    """The PEP 561 marker ships with the package, and every module defers its annotations
    (`X | None`, `tuple[...]` on Python 3.9)."""
    assert (PACKAGE / "py.typed").is_file()
    for path in sorted(PACKAGE.glob("*.py")):
        assert "from __future__ import annotations" in path.read_text(), path.name
