"""The porient tool ($PORIENT_TOOL, else the first build*/tools/porient) and one way to run
it, shared by the tool's end-to-end tests (test_tool*.py import it: pytest puts this
directory on sys.path, as for any test module here)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def tool_path():
    env = os.environ.get("PORIENT_TOOL")
    if env and pathlib.Path(env).exists():
        return env
    for b in sorted(ROOT.glob("build*/tools/porient")):
        return str(b)
    pytest.skip("porient tool not built")


def run(*args, stdin=None, env=None):
    """The tool with ARGS (each str()-ed), text on stdin (or none) and ENV (or ours)."""
    return subprocess.run([tool_path(), *map(str, args)], input=stdin, capture_output=True,
                          text=True, timeout=120, env=env)
