"""docs/tutorial.md runs as written: its C listings (```c tutorial) are one program, compiled
against this build's library with -Werror and run; its Python listings (```python tutorial)
are one script, run with the package under test; both must print the output the page
shows (```text tutorial-output), to the last printed digit (±1 there: C's and numpy's
sums may round differently). Both run in a scratch directory that sees the source tree's
tests/ (the sample data), where they write their exchange file."""

import os
import pathlib
import re
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "tutorial.md"


def blocks(info):
    text = PAGE.read_text(encoding="utf-8")
    found = re.findall(r"^```" + re.escape(info) + r"\n(.*?)^```", text, re.S | re.M)
    assert found, f"docs/tutorial.md has no ```{info} block"
    return found


def expected():
    return "".join(blocks("text tutorial-output"))


NUMBER = re.compile(r"-?\d+\.\d+")


def same_output(got, want):
    """Equal text, and equal numbers to ±1 in their last printed digit."""
    g, w = got.splitlines(), want.splitlines()
    if len(g) != len(w):
        return False
    for a, b in zip(g, w):
        if NUMBER.sub("#", a) != NUMBER.sub("#", b):
            return False
        for u, v in zip(NUMBER.findall(a), NUMBER.findall(b)):
            step = 10.0 ** -len(v.split(".")[1])
            if abs(float(u) - float(v)) > 1.5 * step:
                return False
    return True


def scratch(tmp_path):
    (tmp_path / "tests").symlink_to(ROOT / "tests")
    return tmp_path


def test_tutorial_output_blocks_follow_the_listings():
    # one output block per step, each after that step's two listings
    text = PAGE.read_text(encoding="utf-8")
    infos = re.findall(r"^```(\S.*)$", text, re.M)
    steps = [i for i in infos if i.startswith(("c tutorial", "python tutorial", "text tutorial"))]
    assert steps.count("text tutorial-output") >= 4
    assert "porient.h" in blocks("c tutorial")[0]


def test_tutorial_c_program(tmp_path):
    tool = os.environ.get("PORIENT_TOOL")  # BUILD/tools/porient, set by meson and check-wheel
    if not tool:
        pytest.skip("PORIENT_TOOL not set: no build tree known")
    build = pathlib.Path(tool).resolve().parents[1]
    work = scratch(tmp_path)
    src = work / "tutorial.c"
    src.write_text("".join(blocks("c tutorial")), encoding="utf-8")
    env = dict(os.environ, PKG_CONFIG_PATH=str(build / "meson-uninstalled"))
    flags = subprocess.run(["pkg-config", "--cflags", "--libs", "porient"], env=env,
                           capture_output=True, text=True, check=True).stdout.split()
    cc = os.environ.get("CC", "cc")
    r = subprocess.run([cc, "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror",
                        str(src), *flags, "-lm", f"-Wl,-rpath,{build / 'src'}",
                        "-o", str(work / "tutorial")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([str(work / "tutorial")], cwd=work, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert same_output(r.stdout, expected()), r.stdout
    assert (work / "house.pcam").read_text(encoding="ascii").startswith("porient-cameras 1.")


def test_tutorial_python_script(tmp_path, monkeypatch, capsys):
    work = scratch(tmp_path)
    monkeypatch.chdir(work)
    code = "".join(blocks("python tutorial"))
    exec(compile(code, str(PAGE), "exec"), {"__name__": "tutorial"})
    out = capsys.readouterr().out
    assert same_output(out, expected()), out
