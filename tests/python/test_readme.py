"""README's first Python example runs as written, the C one is examples/first.c, and its
build-tree command compiles and runs it as written (the installed variants are checked by
the abi-install test in a scratch DESTDIR)."""

import os
import pathlib
import re
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_readme_python_example_runs(capsys):
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "README has no Python example"
    exec(compile(blocks[0], "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert "800." in out and "320." in out


def test_readme_c_example_is_examples_first_c():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = re.search(r"```c\n(.*?)```", text, re.S).group(1)
    assert block == (ROOT / "examples" / "first.c").read_text(encoding="utf-8")


def test_readme_commands():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "tools/bootstrap && meson test -C build --print-errorlogs" in text
    assert "tools/bootstrap && build/tools/porient dlt tests/data/samples/house-000.xyz" in text
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert "tools/bootstrap && meson test -C build --print-errorlogs" in ci
    assert os.access(ROOT / "tools" / "bootstrap", os.X_OK)


def test_readme_c_build_tree_command(tmp_path):
    """The two lines after "From the build tree" in README, run with the build directory of
    this test run in place of build/ and the program written to a scratch directory."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    part = text[text.index("From the build tree"):]
    lines = re.search(r"```sh\n(.*?)```", part, re.S).group(1).strip().splitlines()
    assert lines[0].startswith("export PKG_CONFIG_PATH=$PWD/build/meson-uninstalled")
    tool = os.environ.get("PORIENT_TOOL")  # BUILD/tools/porient, set by meson and check-wheel
    if not tool:
        pytest.skip("PORIENT_TOOL not set: no build tree known")
    build = pathlib.Path(tool).resolve().parents[1]
    script = "\n".join(lines).replace("$PWD/build/", f"{build}/").replace(
        "-o first && ./first", f"-o {tmp_path}/first && {tmp_path}/first")
    r = subprocess.run(["sh", "-ec", script], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("c = 800.000000"), r.stdout
