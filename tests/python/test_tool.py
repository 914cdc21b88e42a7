"""End-to-end tests of the porient tool ($PORIENT_TOOL): exit codes, help, the main job
(resect a Model House view), conversions, the two- and three-image commands."""

import json
import re
import os
import pathlib
import subprocess

import numpy as np
import pytest

import porient
from toolrun import run, tool_path

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(os.environ.get("PORIENT_TEST_DATA", ROOT / "tests" / "data"))
HOUSE = DATA / "vgg" / "model_house"


def house_tracks():
    """3D points and, per view, the corner index (or -1) of each."""
    X = np.loadtxt(HOUSE / "3D" / "house.p3d")
    idx = np.array([[-1 if t in ("*", "-1") else int(t) for t in l.split()]
                    for l in (HOUSE / "2D" / "house.nview-corners").read_text().splitlines()])
    corners = [np.loadtxt(HOUSE / "2D" / f"house.{v:03d}.corners") for v in range(10)]
    return X, idx, corners


def project(P, X):
    h = (P @ np.hstack([X, np.ones((len(X), 1))]).T).T
    return h[:, :2] / h[:, 2:]


def test_help_and_exit_codes(tmp_path):
    r = run("--help")
    assert r.returncode == 0 and "usage: porient" in r.stdout and "dlt" in r.stdout
    for cmd in ("dlt", "decompose", "convert", "fundamental", "relori", "trifocal",
                "transfer"):
        r = run(cmd, "--help")
        assert r.returncode == 0 and r.stdout.startswith(f"usage: porient {cmd}"), cmd
    assert run("--version").stdout.startswith("porient ")
    assert run().returncode == 2
    assert run("frobnicate").returncode == 2
    assert run("dlt", "--bogus").returncode == 2
    assert run("dlt", "--size", "3").returncode == 2
    r = run("dlt", tmp_path / "missing.xyz")
    assert r.returncode == 66 and "missing.xyz" in r.stderr
    bad = tmp_path / "bad.xyz"
    bad.write_text("# header\n1 2 3 4 5\n1 2 3 4\n")
    r = run("dlt", bad)
    assert r.returncode == 65 and f"{bad}:3:" in r.stderr
    bad.write_text("1 2 3 4 0x5\n")
    r = run("dlt", bad)
    assert r.returncode == 65 and f"{bad}:1:" in r.stderr
    bad.write_text("1 2 3 4 5\n" * 3)
    assert run("dlt", bad).returncode == 65  # too few points
    # a bad exchange file: the reader's line number on stderr
    r = run("decompose", DATA / "exchange" / "bad" / "nan.pcam")
    assert r.returncode == 65 and "nan.pcam:9:" in r.stderr


def test_main_job_resects_model_house():
    sample = DATA / "samples" / "house-000.xyz"
    r = run("dlt", sample)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("porient-cameras 1.0\n") and "\nend\n" in r.stdout
    cam = porient.parse_cameras(r.stdout)[0]
    assert cam["name"] == "house-000" and "K" in cam
    P = cam["P"]
    Pgiven = np.loadtxt(HOUSE / "3D" / "house.000.P")
    X, idx, corners = house_tracks()
    seen = idx[:, 0] >= 0
    x = corners[0][idx[seen, 0]]
    rms = np.sqrt(np.mean(np.sum((project(P, X[seen]) - x) ** 2, axis=1)))
    rms_given = np.sqrt(np.mean(np.sum((project(Pgiven, X[seen]) - x) ** 2, axis=1)))
    # the resected camera explains the corners as well as the given P (VGG README: ±0.01 px)
    assert abs(rms - rms_given) < 0.02, (rms, rms_given)
    # and reprojects the points close to where the given P does
    d = np.linalg.norm(project(P, X[seen]) - project(Pgiven, X[seen]), axis=1)
    assert np.sqrt(np.mean(d ** 2)) < 0.5
    # stdin and --json
    r = run("dlt", "--json", "--name", "v0", "--size", "768", "576", stdin=sample.read_text())
    j = json.loads(r.stdout)
    assert j["name"] == "v0" and j["n"] == int(seen.sum())
    np.testing.assert_allclose(np.array(j["P"]).reshape(3, 4), P, rtol=0, atol=1e-15)


def test_decompose_and_convert(tmp_path):
    files = [HOUSE / "3D" / f"house.{v:03d}.P" for v in range(3)]
    r = run("convert", "--from", "vgg", "--to", "pcam", "--size", "768", "576", *files)
    assert r.returncode == 0, r.stderr
    pcam = tmp_path / "h.pcam"
    pcam.write_text(r.stdout)
    cams = porient.read_cameras(pcam)
    assert [c["name"] for c in cams] == ["house.000", "house.001", "house.002"]
    assert all(np.array_equal(c["P"], np.loadtxt(f)) for c, f in zip(cams, files))
    r = run("decompose", "--json", pcam)
    out = json.loads(r.stdout)
    K, R, X0 = porient.decompose_krx(cams[1]["P"])
    np.testing.assert_allclose(np.array(out[1]["K"]).reshape(3, 3), K, rtol=1e-14)
    np.testing.assert_allclose(out[1]["omega_phi_kappa"],
                               np.degrees(porient.rotation_to_opk(R)), atol=1e-12)
    # COLMAP has no skew: refused (65) unless dropped; then back to pcam, close to VGG's P
    out_dir = tmp_path / "colmap"
    out_dir.mkdir()
    assert run("convert", "--from", "pcam", "--to", "colmap", "--output-dir", out_dir,
               pcam).returncode == 65
    r = run("convert", "--from", "pcam", "--to", "colmap", "--drop-skew", "--output-dir",
            out_dir, pcam)
    assert r.returncode == 0, r.stderr
    r = run("convert", "--from", "colmap", "--to", "pcam", out_dir / "cameras.txt",
            out_dir / "images.txt")
    back = porient.parse_cameras(r.stdout)
    X, idx, _ = house_tracks()
    for a, b in zip(cams, back):
        d = np.linalg.norm(project(a["P"], X) - project(b["P"], X), axis=1)
        assert d.max() < 3.0  # only the (small) skew is lost
    # Pix4D keeps the P; vgg output of one camera to stdout
    r = run("convert", "--from", "pcam", "--to", "pix4d", pcam)
    assert r.stdout.splitlines()[0].startswith("house.000 ")
    r = run("convert", "--from", "vgg", "--to", "vgg", files[0])
    assert np.array_equal(np.array(r.stdout.split(), float).reshape(3, 4), np.loadtxt(files[0]))


def test_fundamental_ransac_rejects_outliers(tmp_path):
    X, idx, corners = house_tracks()
    both = (idx[:, 0] >= 0) & (idx[:, 2] >= 0)
    x1 = corners[0][idx[both, 0]]
    x2 = corners[2][idx[both, 2]]
    rng = np.random.default_rng(3)
    n = len(x1)
    bad = rng.choice(n, n // 5, replace=False)
    x2o = x2.copy()
    x2o[bad] += rng.uniform(40, 120, size=(len(bad), 2)) * rng.choice([-1, 1], (len(bad), 2))
    f = tmp_path / "pairs.txt"
    np.savetxt(f, np.hstack([x1, x2o]), header="x1 y1 x2 y2: Model House views 0 and 2")
    r = run("fundamental", "--ransac", "--threshold", "1.5", "--seed", "7", "--json", f)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    mask = np.array(j["mask"], bool)
    assert not mask[bad].any()
    good = np.setdiff1d(np.arange(n), bad)
    assert mask[good].mean() > 0.85
    F = np.array(j["F"]).reshape(3, 3)
    # x1^T F x2 = 0: epipolar distance in image 1 of the inliers
    h1, h2 = np.hstack([x1, np.ones((n, 1))]), np.hstack([x2, np.ones((n, 1))])
    l1 = (F @ h2[good].T).T
    dist = np.abs(np.sum(h1[good] * l1, axis=1)) / np.hypot(l1[:, 0], l1[:, 1])
    assert np.median(dist) < 1.0
    r = run("fundamental", f)  # plain 8-point on the contaminated data still runs
    # F's header and 3 rows, then σ0 and the standard deviations 
    assert r.returncode == 0 and len(r.stdout.splitlines()) == 6
    assert r.stdout.splitlines()[4].startswith("# sigma0 ")
    assert "try --ransac" in r.stderr  # but not silently


def test_trifocal_and_transfer(tmp_path):
    X, idx, corners = house_tracks()
    s = (idx[:, 0] >= 0) & (idx[:, 1] >= 0) & (idx[:, 2] >= 0)
    x = [corners[v][idx[s, v]] for v in range(3)]
    f = tmp_path / "triplets.txt"
    np.savetxt(f, np.hstack(x))
    r = run("trifocal", f)
    assert r.returncode == 0, r.stderr
    tf = tmp_path / "T.txt"
    tf.write_text(r.stdout)
    pairs = tmp_path / "pairs.txt"
    np.savetxt(pairs, np.hstack(x[:2]))
    r = run("transfer", "--tensor", tf, pairs)
    assert r.returncode == 0, r.stderr
    x3 = np.array(r.stdout.split(), float).reshape(-1, 2)
    err = np.linalg.norm(x3 - x[2], axis=1)
    assert np.median(err) < 1.0
    assert run("transfer", pairs).returncode == 2  # --tensor missing


def test_trifocal_methods(tmp_path):
    """--method algebraic (the default), linear, optimal: the library's tensors (same up to
    scale), the optimal one with its RMS; segment triplets; optimal refuses homogeneous
    lines."""
    X, idx, corners = house_tracks()
    s = (idx[:, 0] >= 0) & (idx[:, 1] >= 0) & (idx[:, 2] >= 0)
    x = [corners[v][idx[s, v]] for v in range(3)]
    f = tmp_path / "triplets.txt"
    np.savetxt(f, np.hstack(x))
    lib = {"algebraic": porient.trifocal_algebraic(*x), "linear": porient.trifocal_linear(*x)}
    To, _, _, rms = porient.trifocal_optimal(*x)
    lib["optimal"] = To
    for m in ("algebraic", "linear", "optimal"):
        r = run("trifocal", "--method", m, "--json", f)
        assert r.returncode == 0, r.stderr
        j = json.loads(r.stdout)
        assert j["method"] == m and j["points"] == len(x[0]) and j["lines"] == 0
        T = np.array(j["T"])
        Tl = np.asarray(lib[m]).ravel()
        assert abs(T @ Tl) / (np.linalg.norm(T) * np.linalg.norm(Tl)) > 1 - 1e-12, m
        if m == "optimal":
            assert j["rms"] == pytest.approx(rms, rel=1e-12)
    j = json.loads(run("trifocal", "--json", f).stdout)
    assert j["method"] == "algebraic"
    # segment triplets (12 numbers): the ML tensor of points and segments, and the lines
    # through the end points for the other methods
    seg = [np.loadtxt(HOUSE / "2D" / f"house.{v:03d}.lines")[:, :4] for v in range(3)]
    li = np.array([[-1 if t in ("*", "-1") else int(t) for t in l.split()]
                   for l in (HOUSE / "2D" / "house.nview-lines").read_text().splitlines()])
    ls = (li[:, 0] >= 0) & (li[:, 1] >= 0) & (li[:, 2] >= 0)
    sk = [seg[v][li[ls, v]] for v in range(3)]
    fs = tmp_path / "with-segments.txt"
    with open(fs, "w") as fh:
        np.savetxt(fh, np.hstack(x))
        np.savetxt(fh, np.hstack(sk))
    r = run("trifocal", "--method", "optimal", "--json", fs)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    assert (j["points"], j["lines"], j["segments"]) == (len(x[0]), len(sk[0]), len(sk[0]))
    Ts, _, _, rms_s = porient.trifocal_optimal_segments(*x, segments=sk)
    T, Tl = np.array(j["T"]), Ts.ravel()
    assert abs(T @ Tl) / (np.linalg.norm(T) * np.linalg.norm(Tl)) > 1 - 1e-12
    assert j["rms"] == pytest.approx(rms_s, rel=1e-12)
    hom = [np.cross(np.c_[s[:, :2], np.ones(len(s))], np.c_[s[:, 2:], np.ones(len(s))])
           for s in sk]
    j = json.loads(run("trifocal", "--json", fs).stdout)
    T, Tl = np.array(j["T"]), porient.trifocal_algebraic(*x, lines=hom).ravel()
    assert abs(T @ Tl) / (np.linalg.norm(T) * np.linalg.norm(Tl)) > 1 - 1e-12
    with open(f, "a") as fh:  # one homogeneous line triplet: no end points for optimal
        fh.write("0 1 -100 0 1 -110 0 1 -120\n")
    r = run("trifocal", "--method", "optimal", f)
    assert r.returncode == 65 and "needs segments" in r.stderr
    assert run("trifocal", "--method", "best", f).returncode == 2
    assert run("trifocal", "--method").returncode == 2


def test_relori_synthetic(tmp_path):
    rng = np.random.default_rng(5)
    K = np.array([[800, 0, 320], [0, 800, 240], [0, 0, 1.0]])
    R = porient.rotation_from_opk(0.05, -0.1, 0.2)
    T = np.array([1.0, 0.2, 0.1])
    T /= np.linalg.norm(T)
    Xc = rng.uniform([-1, -1, 4], [1, 1, 8], size=(50, 3))
    P1 = K @ np.hstack([np.eye(3), np.zeros((3, 1))])
    P2 = K @ R @ np.hstack([np.eye(3), -T[:, None]])
    f = tmp_path / "pairs.txt"
    np.savetxt(f, np.hstack([project(P1, Xc), project(P2, Xc)]))
    r = run("relori", "--K", " ".join(map(str, K.ravel())), "--json", f)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    np.testing.assert_allclose(np.array(j["R"]).reshape(3, 3), R, atol=1e-9)
    np.testing.assert_allclose(j["T"], T, atol=1e-9)
    assert run("relori", f).returncode == 2  # --K missing


def run_bytes(*args, stdin=None, stderr=subprocess.PIPE):
    return subprocess.run([tool_path(), *map(str, args)], input=stdin, stdout=subprocess.PIPE,
                          stderr=stderr, timeout=120)


def house_pairs(v1=0, v2=2):
    X, idx, corners = house_tracks()
    both = (idx[:, v1] >= 0) & (idx[:, v2] >= 0)
    return corners[v1][idx[both, v1]], corners[v2][idx[both, v2]]


# the precision members of the estimating commands' JSON 
UNC_CAMERA = {"sigma", "sigma0", "std_c_s_m_xH_yH", "std_omega_phi_kappa_deg", "std_X0"}
UNC_F = {"sigma", "sigma0", "std_F"}
UNC_PAIR = {"sigma", "sigma0", "std_R_deg", "std_T"}


def test_every_command_writes_valid_json(tmp_path):
    """--json on every command parses with json.loads and has the documented keys."""
    x1, x2 = house_pairs()
    X, idx, corners = house_tracks()
    pairs = tmp_path / "pairs.txt"
    np.savetxt(pairs, np.hstack([x1, x2]))
    s = (idx[:, 0] >= 0) & (idx[:, 1] >= 0) & (idx[:, 2] >= 0)
    trip = tmp_path / "trip.txt"
    np.savetxt(trip, np.hstack([corners[v][idx[s, v]] for v in range(3)]))
    tensor = tmp_path / "T.txt"
    tensor.write_text(run("trifocal", trip).stdout)
    p01 = tmp_path / "p01.txt"
    np.savetxt(p01, np.hstack([corners[0][idx[s, 0]], corners[1][idx[s, 1]]]))
    vgg = [HOUSE / "3D" / f"house.{v:03d}.P" for v in range(2)]
    pcam = tmp_path / "h.pcam"
    pcam.write_text(run("convert", "--from", "vgg", "--to", "pcam", *vgg).stdout)
    K = "670 0 390 0 670 290 0 0 1"
    cases = {
        "dlt": (["dlt", "--json", DATA / "samples" / "house-000.xyz"],
                {"name", "n", "rms", "P", "K", "R", "X0", "warnings"} | UNC_CAMERA),
        "decompose": (["decompose", "--json", pcam], None),
        "convert": (["convert", "--json", "--from", "pcam", "--to", "pix4d", pcam],
                    {"from", "to", "n", "units", "origin", "yaxis", "offset", "cameras",
                     "files", "warnings", "output"}),
        "fundamental": (["fundamental", "--json", pairs], {"n", "F", "warnings"} | UNC_F),
        "fundamental-ransac": (["fundamental", "--ransac", "--json", pairs],
                               {"n", "F", "inliers", "mask", "ransac", "warnings"} | UNC_F),
        "relori": (["relori", "--K", K, "--json", pairs],
                   {"n", "E", "R", "T", "warnings"} | UNC_PAIR),
        "trifocal": (["trifocal", "--json", trip], {"method", "points", "lines", "segments",
                                                     "T", "warnings"}),
        "transfer": (["transfer", "--tensor", tensor, "--json", p01], None),
    }
    for name, (args, keys) in cases.items():
        r = run(*args)
        assert r.returncode == 0, (name, r.stderr)
        j = json.loads(r.stdout)
        if keys is not None:
            assert set(j) == keys, (name, set(j))
    # the details: decompose is an array of cameras, transfer one [x3, y3] per line
    dec = json.loads(run("decompose", "--json", pcam).stdout)
    assert [d["name"] for d in dec] == ["house.000", "house.001"]
    tr = np.array(json.loads(run("transfer", "--tensor", tensor, "--json", p01).stdout))
    assert tr.shape == (int(s.sum()), 2)
    # convert: the text it would print is in "output"; P as handed to the target (Pix4D's
    # corner origin: the half-pixel shift of the VGG centre convention)
    j = json.loads(run("convert", "--json", "--from", "pcam", "--to", "pix4d", pcam).stdout)
    assert j["output"] == run("convert", "--from", "pcam", "--to", "pix4d", pcam).stdout
    assert j["origin"] == "corner" and j["offset"] is None and j["files"] == []
    Pvgg = np.loadtxt(vgg[1])
    Hc = np.array([[1, 0, 0.5], [0, 1, 0.5], [0, 0, 1]])  # centre -> corner
    np.testing.assert_allclose(np.array(j["cameras"][1]["P"]).reshape(3, 4), Hc @ Pvgg,
                               rtol=1e-15, atol=1e-12)
    # files written (COLMAP) are listed, output null
    out = tmp_path / "colmap"
    out.mkdir()
    r = run("convert", "--json", "--from", "pcam", "--to", "colmap", "--drop-skew",
            "--size", "768", "576", "--output-dir", out, pcam)
    assert r.returncode == 65  # the pcam has size 0 0 (vgg input without --size)
    pcam2 = tmp_path / "h2.pcam"
    pcam2.write_text(run("convert", "--from", "vgg", "--to", "pcam", "--size", "768", "576",
                         *vgg).stdout)
    r = run("convert", "--json", "--from", "pcam", "--to", "colmap", "--drop-skew",
            "--output-dir", out, pcam2)
    j = json.loads(r.stdout)
    assert j["output"] is None
    assert j["files"] == [str(out / "cameras.txt"), str(out / "images.txt")]
    assert (out / "images.txt").read_text().count("house.00") == 2
    # pcam → pcam keeps grids and covariances in the JSON
    j = json.loads(run("convert", "--json", "--from", "pcam", "--to", "pcam",
                       DATA / "exchange" / "good.pcam").stdout)
    assert j["cameras"][1]["grid"]["nx"] == 3 and len(j["cameras"][1]["grid"]["d"]) == 12
    assert j["cameras"][1]["grid"]["d"][-1] == -2e-3


def test_json_names_stay_json():
    """A name that is not UTF-8, with quotes and a backslash, still gives valid JSON."""
    r = subprocess.run([tool_path(), "dlt", "--json", "--name", b'caf\xe9"q"\\',
                        str(DATA / "samples" / "house-000.xyz")], capture_output=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout.decode("utf-8"))["name"] == 'caf\ufffd"q"\\'


def bad_data_cases(tmp_path):
    """Per command reading observations: args with {f} for the bad file, the bad text,
    the line to be named."""
    X, idx, corners = house_tracks()
    s = (idx[:, 0] >= 0) & (idx[:, 1] >= 0) & (idx[:, 2] >= 0)
    trip = tmp_path / "trip.txt"
    np.savetxt(trip, np.hstack([corners[v][idx[s, v]] for v in range(3)]))
    tensor = tmp_path / "T.txt"
    tensor.write_text(run("trifocal", trip).stdout)
    K = "670 0 390 0 670 290 0 0 1"
    return [
        (["dlt", "{f}"], "# x y X Y Z\n1 2 3 4 5\n1 2 3 4 nan\n", 3),
        (["dlt", "{f}"], "1 2 3 4 5\n\n1 2 3,5 4 5\n", 3),
        (["fundamental", "{f}"], "1 2 3 4\n1 2 3\n", 2),
        (["fundamental", "--ransac", "{f}"], "1 2 3 4\n# c\n1 2 3 0x4\n", 3),
        (["relori", "--K", K, "{f}"], "1 2 3 4 # ok\n1 2 3 4 5\n", 2),
        (["relori", "--K", K, "{f}"], "1 2 3 inf\n", 1),
        (["trifocal", "{f}"], "1 2 3 4 5 6\n1 2 3 4 5 6 7 8\n", 2),
        (["trifocal", "{f}"], "1 2 3 4 5 6\n1 2 3 4 5 6 7 8 1e999\n", 2),
        (["transfer", "--tensor", tensor, "{f}"], "1 2 3 4\n\n\n1 2 3\n", 4),
        (["transfer", "--tensor", "{f}", trip], "# T\n1 2 3 4 5 6 7 8 9\n1 2 3 x\n", 3),
        (["transfer", "--tensor", "{f}", trip], " ".join(["1"] * 28) + "\n", 1),
    ]


def test_bad_data_names_file_and_line(tmp_path):
    """Every command that reads observations: exit 65 and 'FILE:LINE:' on stderr; the same
    text on stdin names <stdin>."""
    for k, (args, text, line) in enumerate(bad_data_cases(tmp_path)):
        f = tmp_path / f"bad{k}.txt"
        f.write_text(text)
        r = run(*[str(a).replace("{f}", str(f)) for a in args])
        assert r.returncode == 65, (args, r.returncode, r.stderr)
        assert f"porient {args[0]}: {f}:{line}: " in r.stderr, (args, r.stderr)
        per_line = args[0] == "transfer" and args[-1] == "{f}"  # the good lines go on
        assert (len(r.stdout.splitlines()) == 1) if per_line else r.stdout == "", \
            (args, r.stdout)
        if "{f}" == args[-1]:
            r = run(*[a for a in args[:-1]], "-", stdin=text)
            assert r.returncode == 65 and f"<stdin>:{line}: " in r.stderr, (args, r.stderr)


def test_exit_codes_of_every_command(tmp_path):
    """sysexits: usage 2, bad data 65 (too few, degenerate), missing input 66, output
    error 74."""
    missing = tmp_path / "nope.txt"
    K = "670 0 390 0 670 290 0 0 1"
    tensor = tmp_path / "T.txt"
    tensor.write_text(" ".join(["0"] * 26 + ["1"]) + "\n")
    few = tmp_path / "few.txt"
    few.write_text("1 2 3 4\n5 6 7 8\n")
    per_cmd = {
        "dlt": [], "decompose": [], "fundamental": [], "relori": ["--K", K],
        "trifocal": [], "transfer": ["--tensor", tensor],
        "convert": ["--from", "pcam", "--to", "pcam"],
    }
    for cmd, extra in per_cmd.items():
        r = run(cmd, *extra, "--frobnicate")
        assert r.returncode == 2 and "--help" in r.stderr, (cmd, r.stderr)
        r = run(cmd, *extra, missing)
        assert r.returncode == 66 and str(missing) in r.stderr, (cmd, r.stderr)
    assert run("relori", "--K", "1 2 3", few).returncode == 2
    assert run("transfer", "--tensor", missing, few).returncode == 66
    assert run("fundamental", "--threshold", "-1", few).returncode == 2
    assert run("convert", "--from", "pcam", few).returncode == 2  # --to missing
    assert run("convert", "--from", "x", "--to", "pcam", few).returncode == 2
    for args in (["fundamental", few], ["fundamental", "--ransac", few],
                 ["relori", "--K", K, few]):
        r = run(*args)
        assert r.returncode == 65 and str(few) in r.stderr, (args, r.stderr)
    pts = tmp_path / "plane.xyz"  # coplanar object points: the DLT is degenerate
    rng = np.random.default_rng(1)
    XY = rng.uniform(-1, 1, (20, 2))
    np.savetxt(pts, np.hstack([XY * 100 + 300, XY, np.zeros((20, 1))]))
    r = run("dlt", pts)
    assert r.returncode == 65 and str(pts) in r.stderr, r.stderr
    # a bad exchange file names its line for decompose and convert
    bad = DATA / "exchange" / "bad" / "hex-float.pcam"
    for args in (["decompose", bad], ["convert", "--from", "pcam", "--to", "vgg", bad]):
        r = run(*args)
        assert r.returncode == 65 and f"{bad}:9: " in r.stderr, (args, r.stderr)
    # a tensor whose transfer has w = 0 (T(i,j,3) = 0): no pixel, an error at the line
    tinf = tmp_path / "Tinf.txt"
    tinf.write_text(" ".join("0" if k % 3 == 2 else str(1 + k % 5) for k in range(27)))
    r = run("transfer", "--tensor", tinf, "-", stdin="# pairs\n10 20 30 40\n")
    assert r.returncode == 65 and "<stdin>:2: " in r.stderr and "infinity" in r.stderr
    if os.path.exists("/dev/full"):
        with open("/dev/full", "w") as full:
            r = subprocess.run([tool_path(), "dlt", str(DATA / "samples" / "house-000.xyz")],
                               stdout=full, stderr=subprocess.PIPE, text=True, timeout=60)
        assert r.returncode == 74 and "error writing" in r.stderr


def ransac_input(tmp_path):
    x1, x2 = house_pairs()
    f = tmp_path / "pairs.txt"
    x2 = x2.copy()
    x2[::4] += 50.0
    np.savetxt(f, np.hstack([x1, x2]))
    return f


def test_no_progress_without_terminal(tmp_path):
    """stderr a pipe or a file: not one byte of progress."""
    f = ransac_input(tmp_path)
    r = run_bytes("fundamental", "--ransac", "--seed", "1", f)
    assert r.returncode == 0 and r.stderr == b""
    log = tmp_path / "err.log"
    with open(log, "wb") as e:
        r = run_bytes("fundamental", "--ransac", "--seed", "1", f, stderr=e)
    assert r.returncode == 0 and log.read_bytes() == b""


def test_progress_on_a_terminal(tmp_path):
    """stderr a pseudo-terminal: progress lines ('\\r') and a final summary; stdout the same
    as without a terminal."""
    pty = pytest.importorskip("pty")
    f = ransac_input(tmp_path)
    master, slave = pty.openpty()
    try:
        r = subprocess.run([tool_path(), "fundamental", "--ransac", "--seed", "1", str(f)],
                           stdout=subprocess.PIPE, stderr=slave, timeout=120)
    finally:
        os.close(slave)
    seen = b""
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:  # EIO once the terminal's other end is closed
            break
        if not chunk:
            break
        seen += chunk
    os.close(master)
    assert r.returncode == 0
    text = seen.decode()
    assert "\rporient fundamental: 0 samples drawn (bound " in text
    last = text.strip().split("\r")[-1]
    assert "samples drawn," in last and "inliers" in last
    assert r.stdout == run_bytes("fundamental", "--ransac", "--seed", "1", f).stdout


# ---- --ransac on every estimating command (issue 12, "no silent wrong answer") ----------

KS = np.array([[800, 0, 320], [0, 800, 240], [0, 0, 1.0]])
KS_ARG = " ".join(map(str, KS.ravel()))


def synthetic_scene(seed, n=200, noise=0.3):
    """Three cameras K R [I | -T] (the first [I | 0]) around points 3-6 units in front:
    true and noisy image points per view."""
    rng = np.random.default_rng(seed)
    X = rng.uniform([-1.5, -1.5, 3], [1.5, 1.5, 6], size=(n, 3))
    R = [np.eye(3), porient.rotation_from_opk(0.05, -0.1, 0.2),
         porient.rotation_from_opk(-0.08, 0.12, -0.1)]
    T = [np.zeros(3), np.array([1.0, 0.2, 0.1]), np.array([-0.6, 0.5, 0.3])]
    P = [KS @ Ri @ np.hstack([np.eye(3), -Ti[:, None]]) for Ri, Ti in zip(R, T)]
    x = [project(Pi, X) for Pi in P]
    return dict(rng=rng, X=X, R=R, T=T, P=P, x=x,
                xn=[xi + rng.normal(0, noise, xi.shape) for xi in x])


def contaminate(rng, x, frac):
    """x with a fraction frac of its rows (returned) replaced by points anywhere in the
    640 x 480 image"""
    bad = rng.choice(len(x), int(round(frac * len(x))), replace=False)
    x = x.copy()
    x[bad] = rng.uniform([0, 0], [640, 480], (len(bad), 2))
    return x, bad


def rotation_angle(Ra, Rb):
    return np.degrees(np.arccos(np.clip((np.trace(Ra.T @ Rb) - 1) / 2, -1, 1)))


def sampson(F, x1, x2):
    h1, h2 = np.c_[x1, np.ones(len(x1))], np.c_[x2, np.ones(len(x2))]
    l1, l2 = (F @ h2.T).T, (F.T @ h1.T).T
    return np.abs(np.sum(h1 * l1, 1)) / np.sqrt(np.sum(l1[:, :2] ** 2 + l2[:, :2] ** 2, 1))


def estimating_cases(tmp_path, seed=11, frac=0.5):
    """Per estimating command: (args, file, bad rows, check(json, stdout of the text run))
    on a synthetic scene with a fraction frac of outliers; check asserts the estimate is
    close to the truth."""
    s = synthetic_scene(seed)
    rng = s["rng"]
    cases = {}
    # dlt: camera 2 from 'x y X Y Z' with outliers in x
    x, bad = contaminate(rng, s["xn"][1], frac)
    f = tmp_path / "dlt.xyz"
    np.savetxt(f, np.hstack([x, s["X"]]))

    def check_dlt(j):
        d = project(np.array(j["P"]).reshape(3, 4), s["X"]) - s["x"][1]
        return np.sqrt(np.mean(np.sum(d ** 2, 1))) < 0.5
    cases["dlt"] = ([], f, bad, check_dlt)
    # two views with outliers in image 2
    x2, bad2 = contaminate(rng, s["xn"][1], frac)
    f2 = tmp_path / "pairs.txt"
    np.savetxt(f2, np.hstack([s["xn"][0], x2]))

    def check_fundamental(j):
        return np.sqrt(np.mean(sampson(np.array(j["F"]).reshape(3, 3), *s["x"][:2]) ** 2)) < 0.5
    cases["fundamental"] = ([], f2, bad2, check_fundamental)

    def check_relori(j):
        T = s["T"][1] / np.linalg.norm(s["T"][1])
        return (rotation_angle(np.array(j["R"]).reshape(3, 3), s["R"][1]) < 0.5 and
                np.degrees(np.arccos(min(1.0, abs(np.dot(j["T"], T))))) < 2.0)
    cases["relori"] = (["--K", KS_ARG], f2, bad2, check_relori)
    # three views with outliers in image 3
    x3, bad3 = contaminate(rng, s["xn"][2], frac)
    f3 = tmp_path / "triplets.txt"
    np.savetxt(f3, np.hstack([s["xn"][0], s["xn"][1], x3]))

    def check_trifocal(j):
        t = porient.trifocal_transfer(np.reshape(j["T"], (3, 3, 3)), *s["x"][:2])
        return np.median(np.linalg.norm(t - s["x"][2], axis=1)) < 1.0
    cases["trifocal"] = ([], f3, bad3, check_trifocal)
    return cases


@pytest.mark.parametrize("cmd", ["dlt", "fundamental", "relori", "trifocal"])
def test_ransac_on_half_outliers(tmp_path, cmd):
    """50% outliers: --ransac is close to the truth and reports inliers, samples and the
    stop reason (text and --json); without it the least-squares answer is far off and the
    tool says so (a hint on stderr and in --json, or an error), never silently."""
    extra, f, bad, check = estimating_cases(tmp_path)[cmd]
    n = len(np.loadtxt(f))
    r = run(cmd, *extra, "--ransac", "--seed", "3", "--json", f)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""  # converged: no warning
    j = json.loads(r.stdout)
    assert check(j), (cmd, j)
    mask = np.array(j["mask"], bool)
    good = np.setdiff1d(np.arange(n), bad)
    assert len(mask) == n and mask.sum() == j["inliers"]
    assert mask[good].mean() > 0.8 and mask[bad].mean() < 0.1, (mask[good].mean(),
                                                                mask[bad].mean())
    rs = j["ransac"]
    assert rs["stop_reason"] == "confidence" and rs["below_confidence"] is False
    assert 1 <= rs["samples"] <= rs["max_iterations"] and rs["max_iterations"] >= 10000  # the automatic cap
    assert rs["confidence_reached"] >= 0.999
    assert (rs["threshold"], rs["confidence"], rs["seed"]) == (1, 0.999, 3)
    assert 0 < rs["rms"] < 1 and j["warnings"] == []
    # the same in the text output, as comments
    t = run(cmd, *extra, "--ransac", "--seed", "3", f)
    assert t.returncode == 0 and t.stderr == ""
    summary = [l for l in t.stdout.splitlines() if l.startswith("# ransac: ")]
    assert len(summary) == 1, t.stdout
    assert f"# ransac: {j['inliers']} of {n} inliers" in summary[0]
    assert f"{rs['samples']} samples (max {rs['max_iterations']}, confidence 0.999, seed 3)" in summary[0]
    assert summary[0].endswith("stop: confidence")
    flags = [int(v) for l in t.stdout.splitlines() if l.startswith("# mask ")
             for v in l.split()[2:]]
    assert flags == j["mask"]
    # without --ransac: a wrong answer, but not a silent one
    p = run(cmd, *extra, "--json", f)
    if p.returncode == 0:
        assert not check(json.loads(p.stdout)), cmd  # the test's premise: it is off
        assert "warning:" in p.stderr and "try --ransac" in p.stderr, (cmd, p.stderr)
        assert any("try --ransac" in w for w in json.loads(p.stdout)["warnings"])
        # --threshold is the hint's scale: residuals below it are no outliers
        q = run(cmd, *extra, "--threshold", "1e9", f)
        assert q.returncode == 0 and q.stderr == "", (cmd, q.stderr)
    else:
        assert p.returncode == 65 and str(f) in p.stderr, (cmd, p.stderr)


def test_ransac_outputs_stay_readable(tmp_path):
    """The report is comments: dlt's output is still an exchange file, trifocal's still a
    tensor file for transfer."""
    cases = estimating_cases(tmp_path)
    r = run("dlt", "--ransac", cases["dlt"][1])
    assert r.returncode == 0, r.stderr
    cam = porient.parse_cameras(r.stdout)[0]
    assert cases["dlt"][3]({"P": list(np.ravel(cam["P"]))})
    r = run("trifocal", "--ransac", cases["trifocal"][1])
    tf = tmp_path / "T.txt"
    tf.write_text(r.stdout)
    s = synthetic_scene(11)
    pairs = tmp_path / "p12.txt"
    np.savetxt(pairs, np.hstack(s["x"][:2]))
    t = run("transfer", "--tensor", tf, pairs)
    assert t.returncode == 0, t.stderr
    x3 = np.array(t.stdout.split(), float).reshape(-1, 2)
    assert np.median(np.linalg.norm(x3 - s["x"][2], axis=1)) < 1.0
    # --ransac samples point triplets: lines are refused, not silently dropped
    f = tmp_path / "with-line.txt"
    f.write_text(cases["trifocal"][1].read_text() + "0 1 -100 0 1 -110 0 1 -120\n")
    r = run("trifocal", "--ransac", f)
    assert r.returncode == 65 and "point triplets only" in r.stderr


@pytest.mark.parametrize("cmd", ["dlt", "fundamental", "relori", "trifocal"])
def test_ransac_stop_at_cap_warns(tmp_path, cmd):
    """--max-iterations 3 at 70% outliers: the run stops at its cap below the requested
    confidence; the tool says so on stderr and in --json, and a successful estimate still
    exits 0. Three samples may also give no model (F's oriented constraint drops them all)
    or too few inliers for what follows (relori's cheirality, trifocal's --method): then an
    error, 65, never a silent answer. Over twenty seeds, some runs succeed (trifocal's
    linear method: RANSAC's own tensor, whatever its inlier count)."""
    extra, f, _, _ = estimating_cases(tmp_path, frac=0.7)[cmd]
    if cmd == "trifocal":
        extra = ["--method", "linear"]
    ok = 0
    for seed in range(1, 21):
        r = run(cmd, *extra, "--ransac", "--max-iterations", "3", "--seed", seed, "--json", f)
        if r.returncode == 65:
            assert ("none of the 3 samples drawn gave a model" in r.stderr or
                    "below the requested confidence" in r.stderr), (cmd, seed, r.stderr)
            continue
        assert r.returncode == 0, (cmd, seed, r.stderr)
        assert "warning: RANSAC stopped after 3 of at most 3 samples" in r.stderr, r.stderr
        assert "below the requested confidence 0.999" in r.stderr
        j = json.loads(r.stdout)
        assert j["ransac"]["samples"] == 3 and j["ransac"]["max_iterations"] == 3
        assert j["ransac"]["below_confidence"] is True
        assert j["ransac"]["stop_reason"] != "confidence"
        assert any("below the requested confidence" in w for w in j["warnings"])
        t = run(cmd, *extra, "--ransac", "--max-iterations", "3", "--seed", seed, f)
        assert t.returncode == 0 and "below the requested confidence" in t.stderr
        assert "3 samples (max 3," in t.stdout
        ok += 1
    assert ok >= 3, (cmd, ok)


@pytest.mark.parametrize("cmd", ["dlt", "fundamental", "relori", "trifocal"])
def test_ransac_bad_option_values(tmp_path, cmd):
    """Bad values of the robust options: exit 2 with the option and value named; the
    sampling options need --ransac."""
    extra, f, _, _ = estimating_cases(tmp_path)[cmd]
    for opt, val in (("--threshold", "-1"), ("--threshold", "0"), ("--threshold", "nan"),
                     ("--confidence", "2"), ("--confidence", "1"), ("--confidence", "0"),
                     ("--max-iterations", "0"), ("--max-iterations", "-3"),
                     ("--max-iterations", "1.5"), ("--max-iterations", "99999999999999999999999"),
                     ("--seed", "x"), ("--seed", "-1"), ("--seed", "")):
        r = run(cmd, *extra, "--ransac", opt, val, f)
        assert r.returncode == 2, (cmd, opt, val, r.returncode)
        assert f"porient {cmd}: bad {opt} '{val}'" in r.stderr, r.stderr
        assert r.stdout == ""
    r = run(cmd, *extra, "--ransac", f, "--seed")
    assert r.returncode == 2 and "needs a value" in r.stderr
    for opt, val in (("--confidence", "0.99"), ("--max-iterations", "100"), ("--seed", "1")):
        r = run(cmd, *extra, opt, val, f)
        assert r.returncode == 2 and f"{opt} needs --ransac" in r.stderr, (cmd, r.stderr)


@pytest.mark.parametrize("cmd", ["dlt", "fundamental", "relori", "trifocal"])
def test_no_outlier_hint_on_clean_data(tmp_path, cmd):
    """The hint must not cry wolf: clean data (0.3 px noise, exact) gives no warning."""
    for noise in (0.3, 0.0):
        s = synthetic_scene(4, noise=noise)
        if cmd == "dlt":
            f, extra = tmp_path / "c.xyz", []
            np.savetxt(f, np.hstack([s["xn"][1], s["X"]]))
        elif cmd == "trifocal":
            f, extra = tmp_path / "c3.txt", []
            np.savetxt(f, np.hstack(s["xn"]))
        else:
            f, extra = tmp_path / "c2.txt", (["--K", KS_ARG] if cmd == "relori" else [])
            np.savetxt(f, np.hstack(s["xn"][:2]))
        r = run(cmd, *extra, "--json", f)
        assert r.returncode == 0 and r.stderr == "", (cmd, noise, r.stderr)
        assert json.loads(r.stdout)["warnings"] == []
    r = run("dlt", DATA / "samples" / "house-000.xyz")  # real data: Model House view 0
    assert r.returncode == 0 and r.stderr == ""


def test_gnu_option_conventions(tmp_path):
    """--opt=value equals --opt value; "--" ends the options (a file named like an option);
    a flag given a value, or an option after "--", is not taken as an option (issue 17)."""
    house = DATA / "samples" / "house-000.xyz"
    a = run("dlt", "--name", "v0", "--size", "768", "576", house)
    b = run("dlt", "--name=v0", "--size=768", "576", house)
    assert a.returncode == b.returncode == 0 and a.stdout == b.stdout
    odd = tmp_path / "--odd.xyz"
    odd.write_bytes(house.read_bytes())
    c = subprocess.run([tool_path(), "dlt", "--name=v0", "--size", "768", "576", "--",
                        "--odd.xyz"], cwd=tmp_path, capture_output=True, text=True)
    assert c.returncode == 0, c.stderr
    assert c.stdout.replace("--odd.xyz", str(house)) == a.stdout  # the source line names it
    r = run("dlt", "--json=1", house)
    assert r.returncode == 2 and "unknown option '--json=1'" in r.stderr
    r = run("dlt", "--", "--json")  # a file named --json, which does not exist
    assert r.returncode == 66 and "--json: cannot open" in r.stderr
    r = run("fundamental", "--ransac", "--threshold=abc", house)
    assert r.returncode == 2 and "bad --threshold 'abc'" in r.stderr


def test_option_values_checked_never_changed(tmp_path):
    house = DATA / "samples" / "house-000.xyz"
    for name, why in (("x" * 256, "longer than 255 bytes"), ("a b", "white space"),
                      ("a#b", "white space"), ("", "must not be empty")):
        for cmd in (("dlt",), ("resect", "--K", "1000 0 384 0 1000 288 0 0 1")):
            r = run(*cmd, "--name", name, house)
            assert r.returncode == 2 and why in r.stderr, (cmd, name, r.stderr)
    assert run("dlt", "--name", "x" * 255, house).returncode == 0
    for seed in ("-1", "18446744073709551616", "1e3"):
        r = run("fundamental", "--ransac", "--seed", seed, house)
        assert r.returncode == 2 and "bad --seed" in r.stderr, (seed, r.stderr)


def test_errors_say_why_and_input_is_bounded(tmp_path):
    r = run("dlt", tmp_path / "missing.xyz")
    assert r.returncode == 66 and "cannot open: No such file or directory" in r.stderr
    house = DATA / "samples" / "house-000.xyz"
    env = dict(os.environ, PORIENT_MAX_INPUT="1k")
    r = subprocess.run([tool_path(), "dlt", str(house)], capture_output=True, text=True,
                       env=env)
    assert r.returncode == 65 and "more than 1024 bytes" in r.stderr
    env["PORIENT_MAX_INPUT"] = "1M"  # /dev/zero: refused at the limit, not read forever
    with open("/dev/zero", "rb") as zero:
        r = subprocess.run([tool_path(), "dlt"], stdin=zero, capture_output=True, env=env,
                           timeout=60)
    assert r.returncode == 65 and b"more than 1048576 bytes" in r.stderr
    env["PORIENT_MAX_INPUT"] = str(house.stat().st_size)  # exactly the size: accepted
    r = subprocess.run([tool_path(), "dlt", str(house)], capture_output=True, env=env)
    assert r.returncode == 0


def test_every_bad_line_is_reported(tmp_path):
    """An estimating command reports each malformed line (FILE:LINE) before it gives up
    with 65, the first 20 and then their count; transfer, whose lines are independent,
    transfers the good ones and exits 65 at the end (issue 17)."""
    house = (DATA / "samples" / "house-000.xyz").read_text().splitlines()
    lines = list(house)
    for k in (3, 7, 11):
        lines[k] = "1 2 x 4 5"
    f = tmp_path / "three-bad.xyz"
    f.write_text("\n".join(lines) + "\n")
    r = run("dlt", f)
    assert r.returncode == 65 and r.stdout == ""
    for k in (4, 8, 12):
        assert f"{f}:{k}: not a decimal number: 'x'" in r.stderr, r.stderr
    many = tmp_path / "many-bad.xyz"
    many.write_text("1 2 3\n" * 25)
    r = run("dlt", many)
    assert r.returncode == 65 and r.stderr.count(": expected 5 numbers, found 3") == 20
    assert "25 malformed lines in all" in r.stderr
    X, idx, corners = house_tracks()
    s = (idx[:, 0] >= 0) & (idx[:, 1] >= 0) & (idx[:, 2] >= 0)
    x = [corners[v][idx[s, v]] for v in range(3)]
    trip = tmp_path / "trip.txt"
    np.savetxt(trip, np.hstack(x))
    tensor = tmp_path / "T.txt"
    tensor.write_text(run("trifocal", trip).stdout)
    rows = [" ".join(f"{v:.6f}" for v in r) for r in np.hstack(x[:2])[:6]]
    rows[1] = "1 2 3"
    rows[4] = "nan 1 2 3"
    pairs = tmp_path / "pairs.txt"
    pairs.write_text("\n".join(rows) + "\n")
    r = run("transfer", "--tensor", tensor, pairs)
    assert r.returncode == 65
    assert f"{pairs}:2: expected 4 numbers, found 3" in r.stderr
    assert f"{pairs}:5: not a decimal number: 'nan'" in r.stderr
    assert "2 of 6 lines not transferred" in r.stderr
    x3 = np.array(r.stdout.split(), float).reshape(-1, 2)
    good = [0, 2, 3, 5]
    assert len(x3) == 4 and np.median(np.linalg.norm(x3 - x[2][good], axis=1)) < 1.0


def test_decompose_vgg_from_standard_input():
    """decompose --from vgg reads standard input without a file or with '-', as every
    other input (issue 17): the same K, R, X0 as from the file, the image named stdin."""
    P = HOUSE / "3D" / "house.000.P"
    ref = run("decompose", "--from", "vgg", P)
    assert ref.returncode == 0, ref.stderr
    for args in (["decompose", "--from", "vgg"], ["decompose", "--from", "vgg", "-"]):
        r = run(*args, stdin=P.read_text())
        assert r.returncode == 0, r.stderr
        assert r.stdout.replace("image stdin", "image house.000") == ref.stdout


def test_number_format():
    """Numbers print as the shortest text that reads back as the same double (default), or
    in a checked printf conversion (--format, any command, either spelling; issue 17)."""
    P = HOUSE / "3D" / "house.000.P"
    ref = run("decompose", "--from", "vgg", "--json", P)
    exact = run("decompose", "--from", "vgg", "--json", "--format", "%.17g", P)
    short, long_ = json.loads(ref.stdout), json.loads(exact.stdout)
    for key in ("K", "R", "X0"):
        assert short[0][key] == long_[0][key]  # the same doubles, bit for bit
    texts = [t for t in ref.stdout.replace("[", " ").replace("]", " ").replace(",", " ").split()
             if t[:1].isdigit() or t[:1] == "-"]
    assert texts and all(float(t) == float(repr(float(t))) and len(t) <= len(repr(float(t)))
                         for t in texts)  # shortest: as Python's repr, which is shortest
    six = run("decompose", "--from", "vgg", "--format=%.6f", P)
    assert six.returncode == 0
    k = [l for l in six.stdout.splitlines() if l.startswith("K ")][0].split()[1:]
    assert all(re.fullmatch(r"-?\d+\.\d{6}", t) for t in k), k
    for bad in ("%d", "%s", "%.6f%n", "6f", "%.99g", "%"):
        r = run("decompose", "--from", "vgg", "--format", bad, P)
        assert r.returncode == 2 and "bad --format" in r.stderr, (bad, r.stderr)
    r = run("decompose", "--from", "vgg", "--format")
    assert r.returncode == 2 and "needs a value" in r.stderr


@pytest.mark.parametrize("cmd", ["dlt", "fundamental", "relori", "trifocal"])
@pytest.mark.parametrize("ransac", [False, True])
def test_residuals_file(tmp_path, cmd, ransac):
    """--residuals FILE on every estimating command: one line per observation (input line,
    residual in pixels, inlier flag), the residuals of the printed model computed another
    way (the binding's Sampson distance, reprojection, transfer), the flags --json's mask."""
    extra, f, bad, check = estimating_cases(tmp_path)[cmd]
    obs = np.loadtxt(f)
    out = tmp_path / "res.txt"
    args = [*extra, "--json", "--residuals", out, f]
    r = run(cmd, *(["--ransac", "--seed", "3"] + args if ransac else args))
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    text = out.read_text().splitlines()
    assert text[0].startswith(f"# porient {cmd}: ")
    rows = np.array([l.split() for l in text[1:]])
    assert len(rows) == len(obs)
    assert np.array_equal(rows[:, 0].astype(int), np.arange(1, len(obs) + 1))  # no comments
    res = rows[:, 1].astype(float)
    flags = rows[:, 2].astype(int)
    assert np.array_equal(flags, j["mask"] if ransac else np.ones(len(obs), int))
    if cmd == "dlt":
        P = np.reshape(j["P"], (3, 4))
        want = np.linalg.norm(project(P, obs[:, 2:]) - obs[:, :2], axis=1)
    elif cmd in ("fundamental", "relori"):
        if cmd == "fundamental":
            F = np.reshape(j["F"], (3, 3))
        else:
            E = np.reshape(j["E"], (3, 3))
            F = porient.fundamental_from_essential(E, KS, KS)
        want = porient.sampson_distance(F, obs[:, :2], obs[:, 2:])
    else:
        T = np.reshape(j["T"], (3, 3, 3))
        want = np.linalg.norm(porient.trifocal_transfer(T, obs[:, :2], obs[:, 2:4]) -
                              obs[:, 4:], axis=1)
    np.testing.assert_allclose(res, want, rtol=1e-6, atol=1e-9)
    r = run(cmd, *extra, "--residuals", tmp_path / "no" / "such" / "dir.txt", f)
    assert r.returncode == 74 and "cannot write: No such file or directory" in r.stderr
    assert run(cmd, *extra, "--residuals", "-", f).returncode == 2


SVG = "{http://www.w3.org/2000/svg}"


def svg_groups(path):
    """The SVG file parsed (xml.etree): the root and its <g> elements by id."""
    import xml.etree.ElementTree as ET
    root = ET.parse(path).getroot()
    assert root.tag == SVG + "svg"
    return root, {g.get("id"): g for g in root.iter(SVG + "g")}


def svg_lines(g):
    return np.array([[float(e.get(a)) for a in ("x1", "y1", "x2", "y2")]
                     for e in g.iter(SVG + "line")]).reshape(-1, 4)


@pytest.mark.parametrize("ransac", [False, True])
def test_dlt_svg(tmp_path, ransac):
    """dlt --svg: one arrow per point from P X along s (x − P X), the outliers of --ransac
    in their own group, the image frame of --size, a scale bar of a round length."""
    obs = np.loadtxt(DATA / "samples" / "house-000.xyz")
    if ransac:
        obs[:20, :2] += 25.0  # 20 gross errors
    f = tmp_path / "obs.xyz"
    np.savetxt(f, obs)
    out = tmp_path / "res.svg"
    extra = ["--ransac", "--threshold", "2", "--seed", "3"] if ransac else []
    r = run("dlt", *extra, "--size", "768", "576", "--svg", out, "--json", f)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    root, g = svg_groups(out)
    frame = [e for e in root.iter(SVG + "rect") if e.get("id") == "frame"][0]
    assert (frame.get("class"), float(frame.get("width")), float(frame.get("height"))) == \
        ("image", 768.0, 576.0)
    title = root.find(SVG + "title").text
    s = float(title.split("vectors x")[1])
    assert f"{len(obs)} points" in title and s in (10, 20, 50, 100, 200)
    P = np.reshape(j["P"], (3, 4))
    at = project(P, obs[:, 2:])
    mask = np.array(j["mask"], bool) if ransac else np.ones(len(obs), bool)
    assert ("outliers" in g) == ransac
    for key, sel in (("inliers", mask), ("outliers", ~mask)):
        if key not in g:
            continue
        seg = svg_lines(g[key])
        assert len(seg) == sel.sum()
        np.testing.assert_allclose(seg[:, :2], at[sel], atol=2e-3)
        np.testing.assert_allclose(seg[:, 2:] - seg[:, :2], s * (obs[sel, :2] - at[sel]),
                                   atol=3e-3)
    if ransac:
        assert (~mask[:20]).all() and "(inliers)" in title
        assert f"outliers ({(~mask).sum()})" in "".join(g["legend"].itertext())
    else:
        assert f"RMS {j['rms']:.3g} px" in title
    bar = svg_lines(g["scale-bar"])
    text = "".join(g["scale-bar"].itertext()).strip()
    assert len(bar) == 1 and text.endswith(" px")
    assert bar[0, 2] - bar[0, 0] == pytest.approx(s * float(text.split()[0]), abs=2e-3)
    assert len(list(g["points"].iter(SVG + "circle"))) == len(obs)


def test_fundamental_svg(tmp_path):
    """fundamental --svg: image 2's points in two groups as --ransac's mask has them, and
    its epipolar lines F^T x1 of 100 correspondences spread over the 298 (round(k 297 / 99)),
    each segment on its line and crossing the frame; without --size, the points' extent."""
    X, idx, corners = house_tracks()
    both = (idx[:, 0] >= 0) & (idx[:, 2] >= 0)
    x1, x2 = corners[0][idx[both, 0]], corners[2][idx[both, 2]].copy()
    rng = np.random.default_rng(1)
    n = len(x1)
    bad = rng.choice(n, 30, replace=False)
    x2[bad] = rng.uniform([0, 0], [768, 576], (30, 2))
    f = tmp_path / "pairs.txt"
    np.savetxt(f, np.hstack([x1, x2]))
    out = tmp_path / "epi.svg"
    r = run("fundamental", "--ransac", "--seed", "3", "--svg", out, "--size", "768", "576",
            "--json", f)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    F = np.reshape(j["F"], (3, 3))
    mask = np.array(j["mask"], bool)
    root, g = svg_groups(out)
    assert len(list(g["points-inliers"].iter(SVG + "circle"))) == mask.sum()
    assert len(list(g["points-outliers"].iter(SVG + "path"))) == (~mask).sum() > 0
    which = np.floor(np.arange(100) * (n - 1) / 99 + 0.5).astype(int)
    assert len(set(which)) == 100
    l2 = np.hstack([x1, np.ones((n, 1))]) @ F  # l2 = F^T x1
    l2 /= np.hypot(l2[:, 0], l2[:, 1])[:, None]
    for key, sel in (("epipolar-inliers", mask), ("epipolar-outliers", ~mask)):
        seg = svg_lines(g[key])
        lines = l2[which[sel[which]]]
        assert len(seg) == len(lines)  # nearly horizontal: all cross the image
        for a, b in ((0, 1), (2, 3)):
            assert np.abs(np.sum(lines[:, :2] * seg[:, [a, b]], axis=1) + lines[:, 2]).max() \
                < 1e-2
        assert seg[:, [0, 2]].min() >= 0 and seg[:, [0, 2]].max() <= 768
    assert g["epipolar-outliers"].get("stroke-dasharray")
    assert "100 of 298" in root.find(SVG + "title").text
    # without --ransac one group each; without --size the frame is the points' extent
    r = run("fundamental", "--svg", out, f)
    assert r.returncode == 0, r.stderr
    root, g = svg_groups(out)
    assert "points-outliers" not in g and "epipolar-outliers" not in g
    assert len(list(g["points-inliers"].iter(SVG + "circle"))) == n
    frame = [e for e in root.iter(SVG + "rect") if e.get("id") == "frame"][0]
    assert frame.get("class") == "extent"
    x0, w = float(frame.get("x")), float(frame.get("width"))
    assert x0 < x2[:, 0].min() and x0 + w > x2[:, 0].max()


def test_svg_errors(tmp_path):
    """--svg without a value is a usage error (2); a file that cannot be written, 74."""
    sample = DATA / "samples" / "house-000.xyz"
    assert run("dlt", sample, "--svg").returncode == 2
    r = run("dlt", "--svg", tmp_path / "no" / "such.svg", sample)
    assert r.returncode == 74 and "cannot write: No such file or directory" in r.stderr
    pairs = tmp_path / "p.txt"
    rng = np.random.default_rng(0)
    np.savetxt(pairs, rng.uniform(0, 100, (20, 4)))
    assert run("fundamental", "--svg").returncode == 2
    assert run("fundamental", "--size", "3", pairs).returncode == 2
    r = run("fundamental", "--svg", tmp_path / "no" / "such.svg", pairs)
    assert r.returncode == 74 and "such.svg" in r.stderr
def _noisy_resection(tmp_path, seed=11):
    rng = np.random.default_rng(seed)
    K = porient.calibration_from_params(800.0, 0.0, 0.0, 320.0, 240.0)
    R = porient.rotation_from_opk(0.1, -0.2, 0.3)
    P = porient.compose_krx(K, R, -R.T @ np.array([0.0, 0.0, 10.0]))
    X = rng.uniform(-2, 2, (40, 3))
    x = project(P, X) + 0.5 * rng.standard_normal((40, 2))
    f = tmp_path / "res.txt"
    np.savetxt(f, np.hstack([x, X]))
    return f, x, X


def test_dlt_prints_precision_and_writes_cov(tmp_path):
    """σ0, the parameters' standard deviations (a posteriori) and cov P in the
    file, the same as the binding's dlt_covariance and decompose_krx_covariance give."""
    f, x, X = _noisy_resection(tmp_path)
    r = run("dlt", "--sigma", "0.5", "--json", f)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    P = np.array(j["P"]).reshape(3, 4)
    C, s0 = porient.dlt_covariance(x, X, P, sigma=0.5)
    assert j["sigma"] == 0.5 and abs(j["sigma0"] - s0) < 1e-9 and 0.6 < s0 < 1.5
    Q = porient.decompose_krx_covariance(P, s0 * s0 * C)
    sd = np.sqrt(np.diag(Q))
    np.testing.assert_allclose(j["std_c_s_m_xH_yH"], sd[:5], rtol=1e-8)
    np.testing.assert_allclose(j["std_omega_phi_kappa_deg"], np.degrees(sd[5:8]), rtol=1e-8)
    np.testing.assert_allclose(j["std_X0"], sd[8:], rtol=1e-8)
    # text: the exchange file with its cov line, decompose reads the precision back
    r = run("dlt", "--sigma", "0.5", f)
    assert r.returncode == 0 and "\ncov " in r.stdout and "# dlt: sigma0 " in r.stdout
    pcam = tmp_path / "cam.pcam"
    pcam.write_text(r.stdout)
    d = json.loads(run("decompose", "--json", pcam).stdout)[0]
    np.testing.assert_allclose(d["std_c_s_m_xH_yH"], sd[:5], rtol=1e-6)
    np.testing.assert_allclose(d["std_omega_phi_kappa"], np.degrees(sd[5:8]), rtol=1e-6)
    t = run("decompose", pcam).stdout
    assert "std_omega_phi_kappa_deg" in t and "std_X0" in t
    # the default sigma is 1 px: σ0 doubles, the a-posteriori values stay
    j1 = json.loads(run("dlt", "--json", f).stdout)
    assert j1["sigma"] == 1 and abs(j1["sigma0"] - 0.5 * j["sigma0"]) < 1e-9
    np.testing.assert_allclose(j1["std_X0"], j["std_X0"], rtol=1e-9)
    for bad in ("0", "-1", "abc", "nan"):
        assert run("dlt", "--sigma", bad, f).returncode == 2


def test_fundamental_and_relori_print_precision(tmp_path):
    rng = np.random.default_rng(12)
    K = np.array([[800, 0, 320], [0, 800, 240], [0, 0, 1.0]])
    R = porient.rotation_from_opk(0.05, -0.1, 0.2)
    T = np.array([1.0, 0.2, 0.1])
    Xc = rng.uniform([-2, -2, 6], [2, 2, 12], size=(60, 3))
    P1 = K @ np.hstack([np.eye(3), np.zeros((3, 1))])
    P2 = K @ R @ np.hstack([np.eye(3), -T[:, None]])
    x1 = project(P1, Xc) + 0.5 * rng.standard_normal((60, 2))
    x2 = project(P2, Xc) + 0.5 * rng.standard_normal((60, 2))
    f = tmp_path / "pairs.txt"
    np.savetxt(f, np.hstack([x1, x2]))
    j = json.loads(run("fundamental", "--sigma", "0.5", "--json", f).stdout)
    F = np.array(j["F"]).reshape(3, 3)
    C, s0 = porient.fundamental_covariance(x1, x2, F, sigma=0.5)
    assert abs(j["sigma0"] - s0) < 1e-9 and 0.6 < s0 < 1.5
    np.testing.assert_allclose(j["std_F"], s0 * np.sqrt(np.diag(C)), rtol=1e-8)
    Kt = " ".join(map(str, K.ravel()))
    j = json.loads(run("relori", "--K", Kt, "--sigma", "0.5", "--json", f).stdout)
    Ki = np.linalg.inv(K)
    n1 = (Ki @ np.hstack([x1, np.ones((60, 1))]).T).T
    n2 = (Ki @ np.hstack([x2, np.ones((60, 1))]).T).T
    C, B, s0 = porient.relative_orientation_covariance(
        n1, n2, np.array(j["R"]).reshape(3, 3), j["T"], 0.5 / 800)
    assert abs(j["sigma0"] - s0) < 1e-6
    np.testing.assert_allclose(j["std_R_deg"], np.degrees(s0 * np.sqrt(np.diag(C)[:3])),
                               rtol=1e-6)
    np.testing.assert_allclose(j["std_T"], s0 * np.sqrt(np.diag(B.T @ C[3:, 3:] @ B)),
                               rtol=1e-6)
    t = run("relori", "--K", Kt, f).stdout
    assert "std_R_deg" in t and "std_T" in t and "# sigma0 " in t
def test_homography(tmp_path):
    """`porient homography`: the DLT on exact pairs and --ransac on pairs with outliers give
    the H that made them (x2 ≅ H x1, ‖H‖ = 1, det H > 0); too few and collinear points
    are refused."""
    rng = np.random.default_rng(15)
    H0 = np.array([[1.05, 0.04, 12.0], [-0.03, 0.97, -8.0], [2e-4, -1e-4, 1.0]])
    x1 = rng.uniform([0, 0], [640, 480], (120, 2))
    h = np.c_[x1, np.ones(120)] @ H0.T
    x2 = h[:, :2] / h[:, 2:]
    f = tmp_path / "pairs.txt"
    np.savetxt(f, np.hstack([x1, x2]), header="x1 y1 x2 y2")
    r = run("homography", "--json", f)
    assert r.returncode == 0, r.stderr
    H = np.array(json.loads(r.stdout)["H"]).reshape(3, 3)
    assert np.abs(H / H[2, 2] - H0).max() < 1e-9
    assert abs(np.linalg.norm(H) - 1) < 1e-12 and np.linalg.det(H) > 0
    x2o = x2 + 0.3 * rng.standard_normal(x2.shape)
    x2o[:40] = rng.uniform([0, 0], [640, 480], (40, 2))
    np.savetxt(f, np.hstack([x1, x2o]))
    r = run("homography", "--ransac", "--threshold", "1.5", "--seed", "2", "--json", f)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    mask = np.array(j["mask"], bool)
    assert (mask != (np.arange(120) >= 40)).sum() <= 2 and j["inliers"] == mask.sum()
    H = np.array(j["H"]).reshape(3, 3)
    c = H @ [320, 240, 1]
    c0 = H0 @ [320, 240, 1]
    assert np.linalg.norm(c[:2] / c[2] - c0[:2] / c0[2]) < 0.3
    t = run("homography", "--ransac", "--threshold", "1.5", "--seed", "2", f)
    assert t.returncode == 0 and "# ransac:" in t.stdout
    assert len([l for l in t.stdout.splitlines() if not l.startswith("#")]) == 3
    assert run("homography", "--seed", "2", f).returncode == 2  # --seed without --ransac
    np.savetxt(f, np.hstack([x1, x2])[:3])
    assert run("homography", f).returncode == 65
    np.savetxt(f, [[0, 0, 1, 1], [1, 1, 5, 2], [2, 2, 3, 7], [0, 5, 9, 9]])
    assert run("homography", f).returncode == 65
def test_resect_planar_ransac_and_model_house(tmp_path):
    """resect (issue 15): a planar target (where dlt refuses) to 1e-9, --ransac on 50%
    outliers, --json; Model House view 0 mirrored into a right-handed scene (VGG README:
    X → −X, P → P diag(−1, −1, −1, 1)) with the K of the given camera: the RMS of the given
    camera within 2%; the exit codes."""
    rng = np.random.default_rng(15)
    K = np.array([[800, 0, 320], [0, 790, 240], [0, 0, 1.0]])
    Ks = " ".join(map(str, K.ravel()))
    R = porient.rotation_from_opk(0.3, -0.2, 0.1)
    C = np.array([0.5, -0.3, -6.0])
    XY = rng.uniform(-2, 2, (30, 2))
    X = np.column_stack([XY, np.zeros(30)])
    P = K @ R @ np.hstack([np.eye(3), -C[:, None]])
    f = tmp_path / "plane.xyz"
    np.savetxt(f, np.hstack([project(P, X), X]), fmt="%.17g")
    assert run("dlt", f).returncode == 65
    r = run("resect", "--K", Ks, "--json", f)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    np.testing.assert_allclose(np.array(j["R"]).reshape(3, 3), R, atol=1e-9)
    np.testing.assert_allclose(j["X0"], C, atol=1e-9)
    r = run("resect", "--K", Ks, f)
    assert r.returncode == 0 and r.stdout.startswith("porient-cameras 1.0\n"), r.stderr
    cam = porient.parse_cameras(r.stdout)[0]
    np.testing.assert_allclose(cam["P"] / np.linalg.norm(cam["P"]), P / np.linalg.norm(P),
                               atol=1e-9)
    # --ransac on half outliers
    x = project(P, X) + 0.3 * rng.standard_normal((30, 2))
    bad = np.arange(30) % 2 == 1
    x[bad] = rng.uniform([0, 0], [640, 480], (int(bad.sum()), 2))
    np.savetxt(f, np.hstack([x, X]), fmt="%.17g")
    r = run("resect", "--K", Ks, "--ransac", "--threshold", "2", "--json", f)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    assert abs(np.array(j["X0"]) - C).max() < 0.1
    assert np.array_equal(np.array(j["mask"], bool), ~bad)
    # Model House view 0, mirrored
    Xh, idx, corners = house_tracks()
    seen = idx[:, 0] >= 0
    xh, Xm = corners[0][idx[seen, 0]], -Xh[seen]
    Pm = np.loadtxt(HOUSE / "3D" / "house.000.P") @ np.diag([-1.0, -1, -1, 1])
    Kh, _, _ = porient.decompose_krx(Pm)
    np.savetxt(f, np.hstack([xh, Xm]), fmt="%.17g")
    r = run("resect", "--K", " ".join(repr(float(v)) for v in Kh.ravel()), "--json", f)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    rms_given = np.sqrt(np.mean(np.sum((project(Pm, Xm) - xh) ** 2, axis=1)))
    assert j["rms"] <= 1.02 * rms_given, (j["rms"], rms_given)
    # exit codes: --K missing or bad 2, too few or collinear 65, missing input 66
    assert run("resect", f).returncode == 2
    assert run("resect", "--K", "1 2 3", f).returncode == 2
    few = tmp_path / "few.xyz"
    np.savetxt(few, np.hstack([project(P, X[:3]), X[:3]]))
    assert run("resect", "--K", Ks, few).returncode == 65
    line = tmp_path / "line.xyz"
    L = np.column_stack([np.arange(6.0), 2 * np.arange(6.0), 5 + np.arange(6.0)])
    np.savetxt(line, np.hstack([rng.uniform(0, 600, (6, 2)), L]))
    r = run("resect", "--K", Ks, line)
    assert r.returncode == 65 and str(line) in r.stderr
    assert run("resect", "--K", Ks, tmp_path / "nope.xyz").returncode == 66
