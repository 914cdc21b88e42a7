"""`porient convert` from COLMAP models (binary and text, every lens model), OpenCV
calibration files and Bundler files (issue 15): each camera as P and the exchange format's
correction grid, checked end to end against an independent projection — pycolmap's
`img_from_cam`, OpenCV's `projectPoints`, Bundler's formula from its manual — to within
the grid's residual, which the tool reports on stderr and in --json. The bundled files are
in tests/data/cameras (the COLMAP model written by tests/data/cameras/make-colmap.py)."""

import json
import os
import pathlib
import re

import numpy as np
import pytest

import porient as po
from toolrun import run

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(os.environ.get("PORIENT_TEST_DATA", ROOT / "tests" / "data"))
CAMS = DATA / "cameras"
REPORT = re.compile(r"porient convert: (\S+): (\S+) lens as a (\d+) x (\d+) correction grid; "
                    r"residual of the grid against the lens: max (\S+) px, RMS (\S+) px")


def convert(*args, stdin=None):
    r = run("convert", "--to", "pcam", *args, stdin=stdin)
    assert r.returncode == 0, r.stderr
    cams = {c["name"]: c for c in po.parse_cameras(r.stdout)}
    reports = {m[0]: (m[1], int(m[2]), int(m[3]), float(m[4]), float(m[5]))
               for m in REPORT.findall(r.stderr)}
    return cams, reports, r.stderr


def observed(cam, X):
    """x_a of the exchange camera: x = P X, then x_a = x + Δ(x_a) by the grid (if any)."""
    h = (np.asarray(cam["P"]) @ np.c_[X, np.ones(len(X))].T).T
    assert np.all(h[:, 2] > 0)  # points in front have a positive scale
    x = h[:, :2] / h[:, 2:]
    if cam.get("grid") is None:
        return x
    return np.array([po.uncorrect_point(cam["grid"], p) for p in x])


def assert_within(err, report, floor=1e-9):
    """end-to-end errors within the reported residual (its max, with a margin for points
    between the test points of po_distortion_to_grid)"""
    bound = 1.5 * report[3] + floor if report else floor
    assert np.max(err) <= bound, (np.max(err), report)


# ---- COLMAP --------------------------------------------------------------------------------

try:  # pinned in tools/requirements.txt; only the tests that compare with it need it
    import pycolmap
except ImportError:  # pragma: no cover
    pycolmap = None

needs_pycolmap = pytest.mark.skipif(pycolmap is None, reason="pycolmap not installed")


def colmap_points(cam, pose, n=200, seed=1):
    """n world points that image all over the camera's frame, and pycolmap's pixels."""
    px = np.random.default_rng(seed).uniform([0, 0], [cam.width, cam.height], (n, 2))
    Xc = np.c_[cam.cam_from_img(px), np.ones(n)] * 5.0
    inv = pose.inverse()
    Xw = np.array([inv * x for x in Xc])
    return Xw, np.array([cam.img_from_cam(pose * x) for x in Xw])


@needs_pycolmap
@pytest.mark.parametrize("model", ["colmap-bin", "colmap-txt"])
def test_colmap_model_every_lens(model):
    rec = pycolmap.Reconstruction(str(CAMS / model))
    cams, reports, err = convert("--from", "colmap", CAMS / model)
    assert "6 3D points and 30 2D points are not converted" in err
    assert len(cams) == rec.num_images() == 5
    for im in rec.images.values():
        cam, c = rec.cameras[im.camera_id], cams[im.name]
        pose = im.cam_from_world()
        # P is K [R | t] of pycolmap, moved by half a pixel into the centre origin: exact
        Pc = cam.calibration_matrix() @ pose.matrix()
        Pc = np.array([[1, 0, -0.5], [0, 1, -0.5], [0, 0, 1]]) @ Pc
        np.testing.assert_allclose(np.asarray(c["P"]).reshape(3, 4), Pc, rtol=1e-12,
                                   atol=1e-12 * np.abs(Pc).max())
        Xw, ref = colmap_points(cam, pose)
        e = np.linalg.norm(observed(c, Xw) + 0.5 - ref, axis=1)
        if cam.model.name == "PINHOLE":
            assert c.get("grid") is None and im.name not in reports
            assert e.max() < 1e-9
        else:
            rep = reports[im.name]
            assert rep[:3] == ("colmap_" + cam.model.name.lower(), 64, 48)
            assert 1e-4 < rep[3] < 0.03 and rep[4] <= rep[3]
            assert_within(e, rep)


def test_colmap_binary_and_text_agree_and_json_has_the_residual():
    b = run("convert", "--from", "colmap", "--to", "pcam", CAMS / "colmap-bin")
    t = run("convert", "--from", "colmap", "--to", "pcam", CAMS / "colmap-txt")
    assert b.returncode == t.returncode == 0 and b.stdout == t.stdout
    # the files named one by one, as before (two files: no points3D)
    f = run("convert", "--from", "colmap", "--to", "pcam", CAMS / "colmap-bin" / "cameras.bin",
            CAMS / "colmap-bin" / "images.bin")
    assert f.returncode == 0 and f.stdout == b.stdout
    j = run("convert", "--from", "colmap", "--to", "pcam", "--json", CAMS / "colmap-bin")
    assert j.returncode == 0
    d = json.loads(j.stdout)
    reports = {m[0]: m for m in REPORT.findall(j.stderr)}
    for c in d["cameras"]:
        if c["name"] == "view4.jpg":
            assert "lens" not in c and "grid" not in c
            continue
        lens = c["lens"]
        assert lens["model"] == reports[c["name"]][1]
        assert f"{lens['grid_residual'][0]:.3g}" == reports[c["name"]][4]
        assert len(c["grid"]["d"]) == 2 * 64 * 48
    assert d["cameras"][0]["lens"]["params"] == [-0.05]


@needs_pycolmap
@pytest.mark.parametrize("origin, yaxis", [("corner", "down"), ("centre", "up"),
                                           ("image-centre", "up")])
def test_colmap_conventions_move_grid_and_P_together(origin, yaxis):
    rec = pycolmap.Reconstruction(str(CAMS / "colmap-bin"))
    cams, reports, _ = convert("--from", "colmap", "--origin", origin, "--yaxis", yaxis,
                               CAMS / "colmap-bin")
    H = po.convention_matrix(origin, yaxis, 640, 480)  # COLMAP's pixels into (origin, yaxis)
    for im in rec.images.values():
        cam = rec.cameras[im.camera_id]
        Xw, ref = colmap_points(cam, im.cam_from_world(), n=60)
        want = (H @ np.c_[ref, np.ones(len(ref))].T).T[:, :2]
        e = np.linalg.norm(observed(cams[im.name], Xw) - want, axis=1)
        assert_within(e, reports.get(im.name))


@needs_pycolmap
def test_colmap_grid_option_and_refusals(tmp_path):
    cams, reports, _ = convert("--from", "colmap", "--grid", "16", "12", CAMS / "colmap-bin")
    assert reports["view2.jpg"][1:3] == (16, 12) and reports["view2.jpg"][3] > 0.1
    for bad in (("1", "12"), ("65", "2"), ("a", "3")):
        assert run("convert", "--from", "colmap", "--to", "pcam", "--grid", *bad,
                   CAMS / "colmap-bin").returncode == 2
    # a fisheye camera: refused with its reason, not dropped
    rec = pycolmap.Reconstruction()
    rec.add_camera_with_trivial_rig(pycolmap.Camera(camera_id=1, model="OPENCV_FISHEYE",
                                                    width=64, height=48,
                                                    params=[40.0, 40, 32, 24, 0.1, 0, 0, 0]))
    rec.add_image_with_trivial_frame(pycolmap.Image(image_id=1, name="a.jpg", camera_id=1),
                                     pycolmap.Rigid3d())
    rec.write_binary(str(tmp_path))
    r = run("convert", "--from", "colmap", "--to", "pcam", tmp_path)
    assert r.returncode == 65 and "OPENCV_FISHEYE" in r.stderr and r.stdout == ""
    # a name with a blank (a binary model can have one): refused, not changed
    rec = pycolmap.Reconstruction()
    rec.add_camera_with_trivial_rig(pycolmap.Camera(camera_id=1, model="PINHOLE", width=64,
                                                    height=48, params=[40.0, 40, 32, 24]))
    rec.add_image_with_trivial_frame(pycolmap.Image(image_id=1, name="a b.jpg", camera_id=1),
                                     pycolmap.Rigid3d())
    d2 = tmp_path / "blank"
    d2.mkdir()
    rec.write_binary(str(d2))
    r = run("convert", "--from", "colmap", "--to", "pcam", d2)
    assert r.returncode == 65 and "white space" in r.stderr
    r = run("convert", "--from", "colmap", "--to", "opencv", CAMS / "colmap-bin")
    assert r.returncode == 2 and "input formats only" in r.stderr
    r = run("convert", "--from", "colmap", "--to", "pcam", tmp_path / "missing")
    assert r.returncode == 66


def test_targets_without_grids_say_what_they_drop(tmp_path):
    r = run("convert", "--from", "colmap", "--to", "vgg", "--output-dir", tmp_path,
            CAMS / "colmap-bin")
    assert r.returncode == 0
    assert "vgg cannot carry correction grids: the lens distortion of 4 camera(s)" in r.stderr
    assert len(list(tmp_path.glob("*.P"))) == 5
    r = run("convert", "--from", "colmap", "--to", "colmap", "--output-dir", tmp_path,
            CAMS / "colmap-txt")
    assert r.returncode == 0 and "colmap (PINHOLE) cannot carry correction grids" in r.stderr
    # --json lists the same losses as "warnings" (without the "porient convert: " prefix)
    r = run("convert", "--from", "colmap", "--to", "vgg", "--output-dir", tmp_path, "--json",
            CAMS / "colmap-bin")
    said = [l.split(": ", 1)[1] for l in r.stderr.splitlines() if "not converted" in l
            or "cannot carry" in l]
    assert r.returncode == 0 and json.loads(r.stdout)["warnings"] == said and len(said) == 2


# ---- OpenCV --------------------------------------------------------------------------------

@pytest.mark.parametrize("name, ncoef", [("opencv-calib.yml", 5), ("opencv-rational.xml", 8)])
def test_opencv_calibration(name, ncoef):
    cv2 = pytest.importorskip("cv2")
    cams, reports, err = convert("--from", "opencv", CAMS / name)
    stem = name.rsplit(".", 1)[0]
    c = cams[stem]
    assert "a calibration file has no pose: P = K [I | 0]" in err
    rep = reports[stem]
    assert rep[0] == ("opencv" if ncoef == 5 else "opencv_rational") and rep[1:3] == (64, 48)
    fs = cv2.FileStorage(str(CAMS / name), cv2.FILE_STORAGE_READ)
    K, dist = fs.getNode("camera_matrix").mat(), fs.getNode("distortion_coefficients").mat()
    np.testing.assert_array_equal(np.asarray(c["P"]).reshape(3, 4), np.c_[K, np.zeros(3)])
    # points that image all over the frame (OpenCV's: centre of the top-left pixel at 0, 0)
    px = np.random.default_rng(2).uniform([-0.5, -0.5], [639.5, 479.5], (200, 1, 2))
    rays = cv2.undistortPoints(px, K, dist, criteria=(cv2.TERM_CRITERIA_COUNT |
                                                     cv2.TERM_CRITERIA_EPS, 100, 1e-14))
    X = np.c_[rays.reshape(-1, 2), np.ones(200)] * 3.0
    ref, _ = cv2.projectPoints(X, np.zeros(3), np.zeros(3), K, dist)
    e = np.linalg.norm(observed(c, X) - ref.reshape(-1, 2), axis=1)
    assert_within(e, rep)


def test_opencv_standard_input_and_size():
    text = (CAMS / "opencv-calib.yml").read_text()
    a = run("convert", "--from", "opencv", "--to", "pcam", "-", stdin=text)
    b = run("convert", "--from", "opencv", "--to", "pcam", stdin=text)
    assert a.returncode == b.returncode == 0 and a.stdout == b.stdout
    assert "image stdin" in a.stdout
    no_size = "\n".join(l for l in text.splitlines() if not l.startswith("image_"))
    r = run("convert", "--from", "opencv", "--to", "pcam", stdin=no_size)
    assert r.returncode == 65 and "--size W H" in r.stderr
    r = run("convert", "--from", "opencv", "--to", "pcam", "--size", "640", "480",
            stdin=no_size)
    assert r.returncode == 0 and r.stdout == a.stdout
    r = run("convert", "--from", "opencv", "--to", "pcam", "--size", "320", "240", stdin=text)
    assert r.returncode == 65 and "is not --size" in r.stderr


# ---- Bundler -------------------------------------------------------------------------------

def bundler_pixels(f, k1, k2, R, t, X, w, h):
    """Snavely's Bundler manual: p = −x_c/z_c, p' = f ρ(p) p from the image centre, y up;
    then the exchange file's default frame (centre of the top-left pixel at 0, 0, y down)."""
    xc = (R @ X.T).T + t
    p = -xc[:, :2] / xc[:, 2:]
    r2 = (p ** 2).sum(1)
    q = f * (1 + k1 * r2 + k2 * r2 ** 2)[:, None] * p
    return np.c_[w / 2 + q[:, 0] - 0.5, h / 2 - q[:, 1] - 0.5]


def test_bundler_file():
    cams, reports, err = convert("--from", "bundler", "--size", "640", "480",
                                 CAMS / "bundle.out", CAMS / "bundle-list.txt")
    assert sorted(cams) == ["left", "right"]
    assert "camera 1 (unused) was not reconstructed (f = 0): left out" in err
    rng = np.random.default_rng(3)
    a = 0.1
    R1 = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    for name, f, k1, k2, R, t in (("left", 600, -0.08, 0.01, np.eye(3), [0, 0, -5]),
                                  ("right", 610, 0, 0, R1, [0.2, 0.1, -5])):
        # world points in front (the camera looks along −z: z_c < 0)
        Xc = np.c_[rng.uniform(-2, 2, (100, 2)), -rng.uniform(4, 6, 100)]
        X = (R.T @ (Xc - t).T).T
        ref = bundler_pixels(f, k1, k2, R, np.asarray(t, float), X, 640, 480)
        inside = (ref[:, 0] > -0.5) & (ref[:, 0] < 639.5) & (ref[:, 1] > -0.5) & \
                 (ref[:, 1] < 479.5)
        e = np.linalg.norm(observed(cams[name], X[inside]) - ref[inside], axis=1)
        assert_within(e, reports.get(name))
    assert reports["left"][0] == "colmap_radial" and "right" not in reports
    # standard input, and the default names without list.txt
    r = run("convert", "--from", "bundler", "--to", "pcam", "--size", "640", "480",
            stdin=(CAMS / "bundle.out").read_text())
    assert r.returncode == 0 and "image camera0000" in r.stdout and "image camera0002" in r.stdout
    r = run("convert", "--from", "bundler", "--to", "pcam", CAMS / "bundle.out")
    assert r.returncode == 2 and "--size" in r.stderr
