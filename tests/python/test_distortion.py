"""Lens distortion against OpenCV (cv2.projectPoints, cv2.undistortPoints) and the grids."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

import porient as po

K = np.array([[800.0, 0.0, 639.5], [0.0, 810.0, 479.5], [0.0, 0.0, 1.0]])
D5 = np.array([-0.28, 0.07, 1.2e-3, -8e-4, 0.01])
D8 = np.array([-0.28, 0.07, 1.2e-3, -8e-4, 0.01, 0.02, -0.005, 0.002])


def _ideal(n: int, seed: int = 5) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(0, 1279, n), rng.uniform(0, 959, n)])


@pytest.mark.parametrize("dist", [D5, D8])
def test_distort_matches_projectPoints(dist: np.ndarray) -> None:
    x = _ideal(300)
    # normalised rays through the ideal pixels, projected by OpenCV with the distortion
    rays = np.column_stack([(x[:, 0] - K[0, 2]) / K[0, 0], (x[:, 1] - K[1, 2]) / K[1, 1],
                            np.ones(len(x))])
    ref, _ = cv2.projectPoints(rays, np.zeros(3), np.zeros(3), K, dist)
    d = po.Distortion.from_opencv(K, dist)
    got = po.distort_points(d, x)
    np.testing.assert_allclose(got, ref.reshape(-1, 2), atol=1e-9)
    # undistortion inverts it to 1e-10 px
    np.testing.assert_allclose(po.undistort_points(d, got), x, atol=1e-10)


@pytest.mark.parametrize("dist", [D5, D8])
def test_undistort_against_opencv(dist: np.ndarray) -> None:
    x = _ideal(300, 7)
    d = po.Distortion.from_opencv(K, dist)
    xd = po.distort_points(d, x)
    # OpenCV's iteration run to its end (P = K gives pixels): close to porient's, which is exact
    crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 200, 1e-14)
    cv = cv2.undistortPoints(xd.reshape(-1, 1, 2), K, dist, None, None, K, crit).reshape(-1, 2)
    ours = po.undistort_points(d, xd)
    assert np.max(np.abs(ours - x)) < 1e-10
    assert np.max(np.abs(cv - x)) < 1e-6
    # OpenCV's default (5 fixed-point steps) is far less accurate on a wide-angle lens
    cv5 = cv2.undistortPoints(xd.reshape(-1, 1, 2), K, dist, None, K).reshape(-1, 2)
    assert np.max(np.abs(cv5 - x)) > np.max(np.abs(ours - x))


def test_colmap_models_are_opencv_subsets() -> None:
    x = _ideal(50, 9)
    f, cx, cy = 800.0, 639.5, 479.5
    K1 = np.array([[f, 0, cx], [0, f, cy], [0, 0, 1.0]])
    cases = [("colmap_simple_radial", (-0.1,), [-0.1, 0, 0, 0]),
             ("colmap_radial", (-0.1, 0.02), [-0.1, 0.02, 0, 0]),
             ("colmap_opencv", (-0.1, 0.02, 1e-3, -2e-3), [-0.1, 0.02, 1e-3, -2e-3]),
             ("colmap_full_opencv", tuple(D8), list(D8))]
    for model, p, cvd in cases:
        d = po.Distortion(model, f, f, cx, cy, p)
        rays = np.column_stack([(x - [cx, cy]) / f, np.ones(len(x))])
        ref, _ = cv2.projectPoints(rays, np.zeros(3), np.zeros(3), K1, np.array(cvd))
        np.testing.assert_allclose(po.distort_points(d, x), ref.reshape(-1, 2), atol=1e-9)


def test_photogrammetric_and_fold() -> None:
    d = po.Distortion("photogrammetric", 24.5, 24.5, 0.01, -0.03,
                      (-2.1e-4, 3.5e-7, -1.1e-10, 1.4e-5, -2.2e-5))
    xa = np.array([[10.0, -5.0], [-17.0, 11.0]])
    x = po.undistort_points(d, xa)
    xb, yb = xa[:, 0] - 0.01, xa[:, 1] + 0.03
    r2 = xb**2 + yb**2
    rad = -2.1e-4 * r2 + 3.5e-7 * r2**2 - 1.1e-10 * r2**3
    np.testing.assert_allclose(x[:, 0], xa[:, 0] + xb * rad + 1.4e-5 * (r2 + 2 * xb**2)
                               + 2 * -2.2e-5 * xb * yb, atol=1e-13)
    np.testing.assert_allclose(po.distort_points(d, x), xa, atol=1e-12)
    barrel = po.Distortion("colmap_simple_radial", 1000.0, 1000.0, 0.0, 0.0, (-0.3,))
    with pytest.raises(po.NoConvergenceError):
        po.undistort_points(barrel, [[900.0, 0.0]])
    got = po.undistort_points(barrel, [[100.0, 0.0], [900.0, 0.0]], nan_on_failure=True)
    assert np.isfinite(got[0]).all() and np.isnan(got[1]).all()


def test_grid_round_trip() -> None:
    d = po.Distortion.from_opencv(K, D5)
    grid, res = po.distortion_to_grid(d, 64, 48, 0.0, 0.0, 1279 / 63, 959 / 47)
    # bilinear loss at the corners of a wide-angle lens: measured, and below half a pixel
    assert grid["d"].shape == (48, 64, 2) and 0.0 < res[1] < res[0] < 0.5
    fit, fres = po.distortion_from_grid(grid, "opencv", 800.0, 810.0, 639.5, 479.5)
    np.testing.assert_allclose(fit.params, D5, atol=1e-9)
    assert fres[0] < 1e-8


def test_bad_input() -> None:
    d = po.Distortion.from_opencv(K, D5)
    with pytest.raises(po.InvalidArgumentError):
        po.undistort_points(d, np.zeros((3, 3)))
    with pytest.raises(po.NonFiniteError):
        po.undistort_points(d, [[np.nan, 1.0]])
    with pytest.raises(po.InvalidArgumentError):
        po.Distortion("opencv", 1, 1, 0, 0, (0.1,)).params and po.distort_points(
            po.Distortion("opencv", 1, 1, 0, 0, (0.1,)), [[0.0, 0.0]])
    with pytest.raises(po.InvalidArgumentError):
        po.distortion_nparams("fisheye")
    with pytest.raises(po.InvalidArgumentError):
        po.distort_points(po.Distortion("opencv", 0.0, 1, 0, 0, (0.0,) * 5), [[0.0, 0.0]])
    with pytest.raises(po.UnsupportedError):
        po.Distortion.from_opencv(K, np.r_[D8, 1e-3, 0, 0, 0])
    with pytest.raises(po.InvalidArgumentError):
        po.distortion_from_grid({"nx": 2, "ny": 2, "x0": 0, "y0": 0, "dx": 1, "dy": 1,
                                 "d": np.zeros(7)}, "opencv")
    assert po.distortion_nparams("none") == 0
    assert po.undistort_points(d, np.zeros((0, 2))).shape == (0, 2)
