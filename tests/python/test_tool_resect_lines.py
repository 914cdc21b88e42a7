"""End-to-end test of `porient resect --lines` ($PORIENT_TOOL): lines alone and with
points give the camera of porient.resection_lines; bad use exits with a usage error."""

import json

import numpy as np

import porient
from test_resection_lines import K, scene
from toolrun import run


def test_resect_lines(tmp_path):
    rng = np.random.default_rng(8)
    R, C, l, L, x, X = scene(rng, 6, 3, sigma=0.3)
    lines, pts = tmp_path / "lines.txt", tmp_path / "pts.txt"
    np.savetxt(lines, np.hstack([l, L]), fmt="%.17g")
    np.savetxt(pts, np.hstack([x, X]), fmt="%.17g")
    Kq = " ".join(str(v) for v in K.ravel())
    r = run("resect", "--K", Kq, "--lines", lines, "--json", pts)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    Re, Ce = porient.resection_lines(l, L, K, x, X)
    assert out["n_lines"] == 6 and out["n_points"] == 3
    assert np.abs(np.array(out["X0"]) - Ce).max() < 1e-9
    assert np.abs(np.array(out["R"]).reshape(3, 3) - Re).max() < 1e-9
    r = run("resect", "--K", Kq, "--lines", lines)
    assert r.returncode == 0, r.stderr
    assert "# resect: 6 lines" in r.stdout
    r = run("resect", "--K", Kq, "--lines", lines, "--ransac", pts)
    assert r.returncode == 2 and "--lines" in r.stderr
    np.savetxt(lines, np.hstack([l, L])[:2], fmt="%.17g")
    r = run("resect", "--K", Kq, "--lines", lines)
    assert r.returncode == 65 and "at least 3" in r.stderr
