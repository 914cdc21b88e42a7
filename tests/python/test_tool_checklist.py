"""The tool's conventions of issue 17 that the checklist (docs/checklist-issue17.md) found
not to hold, each fixed and kept so here: a bad PORIENT_MAX_INPUT is a usage error (it was
silently replaced by the default), a bad `dlt --units` is a usage error (it was the writer's
"invalid argument", 65), and porient(1) names every option that `porient COMMAND --help`
lists (it missed dlt's --no-derived and convert's file options)."""

import os
import pathlib
import re
import subprocess

import pytest

from toolrun import run, tool_path

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(os.environ.get("PORIENT_TEST_DATA", ROOT / "tests" / "data"))
HOUSE0 = DATA / "samples" / "house-000.xyz"
COMMANDS = ("dlt", "resect", "decompose", "convert", "fundamental", "relori", "homography",
            "trifocal", "transfer")


@pytest.mark.parametrize("value", ["abc", "-5", "0", "1.5M", "12X", "1 k",
                                   "17179869185G", "99999999999999999999999"])
def test_bad_max_input_is_a_usage_error(value):
    r = run("dlt", HOUSE0, env=dict(os.environ, PORIENT_MAX_INPUT=value))
    assert r.returncode == 2 and "bad PORIENT_MAX_INPUT" in r.stderr, (value, r.stderr)
    assert r.stdout == ""


@pytest.mark.parametrize("value, code", [("", 0), ("1M", 0), ("64k", 0), ("1G", 0),
                                         ("100", 65)])
def test_good_max_input(value, code):
    r = run("dlt", HOUSE0, env=dict(os.environ, PORIENT_MAX_INPUT=value))
    assert r.returncode == code, (value, r.stderr)


def test_dlt_units_checked():
    r = run("dlt", "--units", "metre", HOUSE0)
    assert r.returncode == 2 and "unknown --units 'metre'" in r.stderr
    for u in ("m", "mm", "us-ft", "unitless"):
        r = run("dlt", "--units", u, HOUSE0)
        assert r.returncode == 0 and f"\nunits {u}\n" in r.stdout, (u, r.stderr)


@pytest.mark.parametrize("cmd", COMMANDS)
def test_man_page_source_names_every_option(cmd):
    """docs/porient-tool.md is porient(1)'s source (tools/gen-man.py): each option of the
    command's --help appears there."""
    page = (ROOT / "docs" / "porient-tool.md").read_text(encoding="utf-8")
    r = run(cmd, "--help")
    assert r.returncode == 0
    missing = sorted({o for o in re.findall(r"--[a-z][a-z0-9-]*", r.stdout)
                      if f"`{o}" not in page and f" {o}" not in page})
    assert not missing, missing


def test_round_numbers_are_written_out():
    """The shortest round trip of 520 is %.2g's '5.2e+02': printed as 520 (as Python's repr
    would), exponent form only from 1e16 on or for small magnitudes."""
    calib = DATA / "cameras" / "opencv-calib.yml"
    r = run("convert", "--from", "opencv", "--to", "pcam", "--json", calib)
    assert r.returncode == 0 and '"P": [520, 0, 319.5, 0, 0, 518, 239.5, 0, 0, 0, 1, 0]' in r.stdout
    pcam = subprocess.run([tool_path(), "convert", "--from", "opencv", "--to", "pcam", calib],
                          capture_output=True, text=True).stdout
    r = subprocess.run([tool_path(), "decompose"], input=pcam, capture_output=True, text=True)
    assert r.returncode == 0 and "e+0" not in r.stdout and "\nK 520 0 319.5 0 518 239.5 0 0 1\n" in r.stdout
    r = subprocess.run([tool_path(), "decompose", "--format", "%.3g"], input=pcam,
                       capture_output=True, text=True)
    assert "K 520 0 320 0 518 240 0 0 1" in r.stdout  # --format is as asked, untouched
