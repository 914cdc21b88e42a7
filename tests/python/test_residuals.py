"""Per-observation residuals in the robust estimators' info (issue 16): their definitions
checked against values obtained another way (the per-point C functions, numpy)."""

import numpy as np
import pytest

import porient


def scene(n=80, seed=0, outliers=0.25):
    rng = np.random.default_rng(seed)
    K = np.array([[750.0, 0, 320], [0, 760.0, 240], [0, 0, 1]])
    P1 = porient.compose_krx(K, np.eye(3), np.zeros(3))
    P2 = porient.compose_krx(K, porient.rotation_from_axis_angle([0.03, -0.2, 0.05]),
                             [1.0, 0.1, -0.1])
    P3 = porient.compose_krx(K, porient.rotation_from_axis_angle([-0.02, 0.15, 0.0]),
                             [-0.8, 0.2, 0.1])
    X = rng.uniform(-1.5, 1.5, (n, 3)) + [0, 0, 6]
    xs = []
    for P in (P1, P2, P3):
        x = porient.project_points(P, X)
        xs.append(x[:, :2] / x[:, 2:] + rng.normal(0, 0.4, (n, 2)))
    bad = rng.random(n) < outliers
    xs[1][bad] = rng.uniform(0, 640, (int(bad.sum()), 2))
    return K, X, xs, bad


def check_info(info, threshold):
    r = info["residuals"]
    assert r.shape == info["inliers"].shape and r.dtype == np.float64
    # an inlier is an observation within the threshold, and rms is over them
    np.testing.assert_array_equal(info["inliers"], r <= threshold)
    assert abs(np.sqrt(np.mean(r[info["inliers"]] ** 2)) - info["rms"]) <= 1e-12 * info["rms"]


def test_fundamental_residuals_are_sampson_distances():
    K, X, (x1, x2, _), bad = scene()
    F, info = porient.ransac_fundamental(x1, x2, threshold=1.5, seed=3)
    check_info(info, 1.5)
    d = porient.sampson_distance(F, x1, x2)  # the C function, one point at a time
    np.testing.assert_allclose(info["residuals"], d, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(porient.fundamental_residuals(F, x1, x2), d, rtol=1e-9,
                               atol=1e-12)
    assert np.median(info["residuals"][bad]) > 10  # the outliers stand out


def test_essential_residuals_in_pixels():
    K, X, (x1, x2, _), _ = scene(seed=1)
    E, info = porient.ransac_essential(x1, x2, K, K, threshold=1.5, seed=2)
    check_info(info, 1.5)
    F = porient.fundamental_from_essential(E, K, K)
    np.testing.assert_allclose(info["residuals"], porient.sampson_distance(F, x1, x2),
                               rtol=1e-9, atol=1e-12)


def test_dlt_residuals_are_reprojection_errors():
    K, X, (x, _, _), _ = scene(seed=2, outliers=0.0)
    x = x.copy()
    x[:10] += 30.0  # gross errors in image 1
    P, info = porient.ransac_dlt(x, X, threshold=2.0, seed=1)
    check_info(info, 2.0)
    p = np.hstack([X, np.ones((len(X), 1))]) @ P.T
    want = np.linalg.norm(p[:, :2] / p[:, 2:] - x, axis=1)
    np.testing.assert_allclose(info["residuals"], want, rtol=1e-12)
    assert (info["residuals"][:10] > 20).all()


def test_trifocal_residuals_are_transfer_errors():
    K, X, (x1, x2, x3), bad = scene(seed=4)
    T, info = porient.ransac_trifocal(x1, x2, x3, threshold=2.0, seed=1)
    check_info(info, 2.0)
    t = porient.trifocal_transfer(T, x1, x2)
    np.testing.assert_allclose(info["residuals"], np.linalg.norm(t - x3, axis=1), rtol=1e-9)


def test_generic_ransac_residuals():
    rng = np.random.default_rng(5)
    y = 2.0 + rng.normal(0, 0.1, 50)
    y[:5] = 10.0

    def minimal(idx):
        return [[y[idx[0]]]]

    def residual(m, i):
        return (y[i] - m[0]) ** 2

    m, info = porient.ransac(50, 1, 1, minimal, residual, threshold=0.5, seed=1,
                             local_optimization=False, mestimator=porient.MEST_NONE)
    np.testing.assert_allclose(info["residuals"], np.abs(y - m[0]), rtol=1e-12)


def test_residual_without_a_value_is_nan():
    F = porient.fundamental_from_projections(
        porient.compose_krx(np.eye(3), np.eye(3), np.zeros(3)),
        porient.compose_krx(np.eye(3), np.eye(3), [1.0, 0, 0]))
    x = np.array([[0.1, 0.2, 1.0], [1.0, 0.0, 0.0]])  # the second at infinity
    r = porient.fundamental_residuals(F, x, x)
    assert np.isfinite(r[0]) and np.isnan(r[1])
    with pytest.raises(porient.InvalidArgumentError, match="x1, x2: 2 and 1 points"):
        porient.fundamental_residuals(F, x, x[:1])
