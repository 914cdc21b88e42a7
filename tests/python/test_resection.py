"""Binding tests of the calibrated resection (resection.h): P3P against cv2.solveP3P, PnP
against cv2.solvePnP (SQPNP) on the same points, the refinement with c and the principal
point, RANSAC against the true pose, bad input."""

import numpy as np
import pytest

import porient

cv2 = pytest.importorskip("cv2")

K = np.array([[800.0, 0.0, 320.0], [0.0, 790.0, 240.0], [0.0, 0.0, 1.0]])


def rotation(rng):
    q = rng.standard_normal(4)
    q /= np.linalg.norm(q)
    a, b, c, d = q
    return np.array([[a*a + b*b - c*c - d*d, 2*(b*c - a*d), 2*(b*d + a*c)],
                     [2*(b*c + a*d), a*a - b*b + c*c - d*d, 2*(c*d - a*b)],
                     [2*(b*d - a*c), 2*(c*d + a*b), a*a - b*b - c*c + d*d]])


def scene(rng, n, sigma=0.0, planar=False):
    """(R, X0, X, x): n points 4–10 in front of a random camera, in view; planar: on a
    plane through the camera's field"""
    R = rotation(rng)
    C = rng.uniform(-5, 5, 3)
    z = rng.uniform(4, 10, n)
    Xc = np.column_stack([z * rng.uniform(-0.35, 0.35, n), z * rng.uniform(-0.25, 0.25, n), z])
    if planar:  # project onto the plane z = 7 + 0.3 x (camera frame)
        Xc[:, 2] = 7 + 0.3 * Xc[:, 0]
    X = Xc @ R + C  # Rᵀ Xc + C
    x = (K @ (R @ (X - C).T)).T
    x = x[:, :2] / x[:, 2:] + sigma * rng.standard_normal((n, 2))
    return R, C, X, x


def rms(R, C, X, x):
    p = (K @ (R @ (X - C).T)).T
    return float(np.sqrt(np.mean(np.sum((p[:, :2] / p[:, 2:] - x) ** 2, axis=1))))


def cv_pose(rvec, tvec):
    R, _ = cv2.Rodrigues(rvec)
    return R, -R.T @ tvec.reshape(3)


def test_p3p_matches_opencv():
    rng = np.random.default_rng(15)
    for _ in range(50):
        R, C, X, x = scene(rng, 3)
        xn = np.column_stack([x, np.ones(3)]) @ np.linalg.inv(K).T
        sols = porient.resection_p3p(xn, X)
        assert 1 <= len(sols) <= 4
        assert min(np.abs(Rs - R).max() + np.abs(Cs - C).max() for Rs, Cs in sols) < 1e-8
        # every solution of OpenCV's P3P with points in front is among ours
        n, rvecs, tvecs = cv2.solveP3P(X.reshape(3, 1, 3), x.reshape(3, 1, 2), K, None,
                                       flags=cv2.SOLVEPNP_P3P)
        for rv, tv in zip(rvecs, tvecs):
            Rc, Cc = cv_pose(rv, tv)
            if np.all((Rc @ (X - Cc).T)[2] > 0):
                d = min(np.abs(Rs - Rc).max() + np.abs(Cs - Cc).max() for Rs, Cs in sols)
                assert d < 1e-6
        # ordered by the distance of the first point
        dist = [np.linalg.norm(X[0] - Cs) for _, Cs in sols]
        assert dist == sorted(dist)


@pytest.mark.parametrize("planar", [False, True])
@pytest.mark.parametrize("n", [4, 10, 50])
def test_resection_vs_opencv_sqpnp(n, planar):
    rng = np.random.default_rng(1500 + n + planar)
    for _ in range(10):
        R, C, X, x = scene(rng, n, sigma=1.0, planar=planar)
        Rp, Cp = porient.resection(x, X, K)
        ok, rv, tv = cv2.solvePnP(X, x, K, None, flags=cv2.SOLVEPNP_SQPNP)
        assert ok
        Rc, Cc = cv_pose(rv, tv)
        ours, theirs = rms(Rp, Cp, X, x), rms(Rc, Cc, X, x)
        # the least-squares minimum: never worse than OpenCV's (SQPnP minimises an
        # object-space error, then stops)
        assert ours <= theirs * (1 + 1e-9) + 1e-12
        assert np.all((Rp @ (X - Cp).T)[2] > 0)


def test_resection_exact():
    rng = np.random.default_rng(16)
    R, C, X, x = scene(rng, 8)
    Rp, Cp = porient.resection(x, X, K)
    assert np.abs(Rp - R).max() < 1e-10 and np.abs(Cp - C).max() < 1e-9
    Rh, Ch = porient.resection(np.column_stack([x, np.ones(8)]) * 2.0,
                               np.column_stack([X, np.ones(8)]) * -3.0, K * 5.0)
    assert np.abs(Rh - R).max() < 1e-10 and np.abs(Ch - C).max() < 1e-9


def test_refine_resection_self_calibrating():
    rng = np.random.default_rng(17)
    R, C, X, x = scene(rng, 40)
    K0 = K.copy()
    K0[0, 0] *= 1.02
    K0[1, 1] *= 1.02
    K0[:2, 2] += [5.0, -4.0]
    flags = porient.RESECT_FOCAL | porient.RESECT_PRINCIPAL
    Kr, Rr, Cr, r = porient.refine_resection(x, X, K0, R @ cv2.Rodrigues(
        np.array([0.01, -0.01, 0.02]))[0].T, C + 0.05, flags)
    assert r < 1e-8
    assert np.abs(Kr - K).max() < 1e-6 and np.abs(Rr - R).max() < 1e-10
    # flags 0: K is kept
    Kr, Rr, Cr, r = porient.refine_resection(x, X, K, R, C + 0.05)
    assert np.array_equal(Kr, K) and np.abs(Cr - C).max() < 1e-9
    with pytest.raises(porient.InvalidArgumentError):
        porient.refine_resection(x, X, K, R, C, 4)


@pytest.mark.parametrize("outliers", [0.5, 0.8])
def test_ransac_resection(outliers):
    rng = np.random.default_rng(int(outliers * 10))
    n = 300
    R, C, X, x = scene(rng, n, sigma=0.5)
    bad = rng.uniform(0, 1, n) < outliers
    x[bad] = rng.uniform([0, 0], [640, 480], size=(int(bad.sum()), 2))
    Rr, Cr, info = porient.ransac_resection(x, X, K, threshold=2.0, seed=3)
    assert np.abs(Rr - R).max() < 5e-3 and np.abs(Cr - C).max() < 5e-2
    assert np.mean(info["inliers"] == ~bad) > 0.9
    # OpenCV's on the same data finds the same inliers, within a few
    ok, rv, tv, inl = cv2.solvePnPRansac(X, x, K, None, reprojectionError=2.0,
                                         iterationsCount=10000, confidence=0.999)
    assert ok
    assert abs(len(inl) - info["n_inliers"]) <= 0.05 * n


def test_bad_input():
    rng = np.random.default_rng(18)
    R, C, X, x = scene(rng, 6)
    with pytest.raises(porient.TooFewError):
        porient.resection(x[:3], X[:3], K)
    with pytest.raises(porient.InvalidArgumentError):
        porient.resection(x[:5], X, K)
    with pytest.raises(porient.InvalidArgumentError):
        porient.resection_p3p(x[:4], X[:4])
    Xc = np.column_stack([np.arange(6.0), 2 * np.arange(6.0), 5 + np.arange(6.0)])
    with pytest.raises(porient.DegenerateError):
        porient.resection(x, Xc, K)
    with pytest.raises(porient.DegenerateError):
        porient.resection_p3p(x[:3], Xc[:3])
    xn = x.copy()
    xn[1, 0] = np.nan
    with pytest.raises(porient.NonFiniteError):
        porient.resection(xn, X, K)
    with pytest.raises(porient.TooFewError):
        porient.ransac_resection(x[:3], X[:3], K)
