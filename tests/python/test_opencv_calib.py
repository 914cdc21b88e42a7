"""OpenCV calibration files written by cv2.FileStorage (YAML and XML) read back exactly."""

from __future__ import annotations

import pathlib

import cv2
import numpy as np
import pytest

import porient as po

K = np.array([[800.0, 0, 639.5], [0, 810.0, 479.5], [0, 0, 1]])


def _write(path: pathlib.Path, D: np.ndarray, size: bool = True, Kw: np.ndarray = K) -> None:
    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_WRITE)
    if size:
        fs.write("image_width", 1280)
        fs.write("image_height", 960)
    fs.write("camera_matrix", Kw)
    fs.write("distortion_coefficients", D)
    fs.release()


@pytest.mark.parametrize("ext", ["yml", "xml", "yaml"])
@pytest.mark.parametrize("n", [4, 5, 8, 14])
def test_read_back(tmp_path: pathlib.Path, ext: str, n: int) -> None:
    rng = np.random.default_rng(n)
    D = rng.normal(scale=0.1, size=(1, n))
    D[0, 8:] = 0.0
    p = tmp_path / f"calib.{ext}"
    _write(p, D)
    K2, dist, size = po.read_opencv_calibration(p)
    np.testing.assert_array_equal(K2, K)
    assert size == (1280, 960)
    assert dist.model == ("opencv" if n < 8 else "opencv_rational")
    want = list(D[0, :min(n, 8)]) + [0.0] * (5 - n if n < 5 else 0)
    assert list(dist.params) == want  # exactly: 17 digits written, read back exactly
    # the same lens as cv2's
    x = np.array([[100.0, 200.0], [1200.0, 900.0]])
    rays = np.column_stack([(x - [639.5, 479.5]) / [800.0, 810.0], np.ones(2)])
    ref, _ = cv2.projectPoints(rays, np.zeros(3), np.zeros(3), K, D)
    np.testing.assert_allclose(po.distort_points(dist, x), ref.reshape(-1, 2), atol=1e-9)


def test_matrix_and_refusals(tmp_path: pathlib.Path) -> None:
    p = tmp_path / "c.yml"
    _write(p, np.zeros((5, 1)), size=False)
    text = p.read_text()
    np.testing.assert_array_equal(po.parse_opencv_matrix(text, "camera_matrix"), K)
    assert po.read_opencv_calibration(p)[2] == (0, 0)
    with pytest.raises(po.ParseError, match="no node"):
        po.parse_opencv_matrix(text, "nothing")
    with pytest.raises(po.ParseError, match="values"):
        po.parse_opencv_matrix(text.replace("rows: 3", "rows: 4"), "camera_matrix")
    with pytest.raises(po.ParseError):
        po.parse_opencv_matrix(text.replace("639.5", ".nan"), "camera_matrix")
    with pytest.raises(po.ParseError, match="twice"):
        po.parse_opencv_matrix(text + text.split("---\n")[1], "camera_matrix")
    skew = K.copy()
    skew[0, 1] = 0.5
    _write(p, np.zeros((1, 5)), Kw=skew)
    with pytest.raises(po.UnsupportedError, match="skew"):
        po.read_opencv_calibration(p)
    D = np.zeros((1, 12))
    D[0, 9] = 1e-4
    _write(p, D)
    with pytest.raises(po.UnsupportedError, match="thin prism"):
        po.read_opencv_calibration(p)
    _write(p, np.zeros((1, 6)))
    with pytest.raises(po.ParseError, match="OpenCV has"):
        po.read_opencv_calibration(p)


def test_bundler(tmp_path: pathlib.Path) -> None:
    p = tmp_path / "bundle.out"
    p.write_text("# Bundle file v0.3\n2 1\n700 -0.12 0.03\n1 0 0\n0 1 0\n0 0 1\n0.1 -0.2 -5\n"
                 "0 0 0\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n0.5 0.25 -1\n10 20 30\n1 0 5 12.5 -3.25\n")
    cams = po.read_bundler(p, [(640, 480), (640, 480)])
    assert cams[0]["distortion"].model == "colmap_radial" and cams[1]["distortion"] is None
    # Bundler's projection (p = −x_c/z_c, y up, from the image centre) = porient's lens
    X = np.array([0.4, -0.3, 1.0])
    xc = cams[0]["R"] @ X + cams[0]["t"]
    pn = -xc[:2] / xc[2]
    r2 = pn @ pn
    rho = 1 - 0.12 * r2 + 0.03 * r2 * r2
    ideal = [319.5 + 700 * pn[0], 239.5 - 700 * pn[1]]
    obs = po.distort_points(cams[0]["distortion"], ideal)[0]
    np.testing.assert_allclose(obs, [319.5 + 700 * rho * pn[0], 239.5 - 700 * rho * pn[1]],
                               atol=1e-10)
    p.write_text("# Bundle file v0.2\n0 0\n")
    with pytest.raises(po.ParseError):
        po.read_bundler(p)
