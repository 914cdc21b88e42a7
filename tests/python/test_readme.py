"""README's first Python example runs as written, and the C one is in examples/first.c."""

import os
import pathlib
import re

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
