"""Binding tests for the plane homography (issue 15): po_homography against
cv2.findHomography (method 0, RANSAC, USAC_MAGSAC) and a numpy normalised DLT, the robust
estimate, the pose from a plane against cv2.solvePnP(SOLVEPNP_IPPE), the decomposition
against cv2.decomposeHomographyMat, and errors."""

import numpy as np
import pytest

import porient

cv2 = pytest.importorskip("cv2")

K = np.array([[800.0, 0.0, 320.0], [0.0, 810.0, 240.0], [0.0, 0.0, 1.0]])


def rot(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    S = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * S + (1 - np.cos(angle)) * S @ S


def plane_pair(rng):
    """A calibrated pair seeing the plane nᵀX = d: (R, T/d, n, H) with H = K R (I − T nᵀ/d) K⁻¹."""
    R = rot(rng.standard_normal(3), rng.uniform(0.05, 0.3))
    n = np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 1.0])
    n /= np.linalg.norm(n)
    Td = rng.uniform(-0.2, 0.2, 3)
    H = K @ R @ (np.eye(3) - np.outer(Td, n)) @ np.linalg.inv(K)
    return R, Td, n, H


def transfer(H, x):
    y = np.c_[x, np.ones(len(x))] @ H.T
    return y[:, :2] / y[:, 2:]


def numpy_dlt(x1, x2):
    """The normalised DLT (H&Z Alg. 4.2) by numpy's SVD: the independent reference."""
    def cond(x):
        c = x.mean(0)
        s = np.sqrt(2 * len(x) / ((x - c) ** 2).sum())
        return np.array([[s, 0, -s * c[0]], [0, s, -s * c[1]], [0, 0, 1]])
    T1, T2 = cond(x1), cond(x2)
    a = np.c_[x1, np.ones(len(x1))] @ T1.T
    b = np.c_[x2, np.ones(len(x2))] @ T2.T
    z = np.zeros_like(a)
    A = np.vstack([np.hstack([a, z, -b[:, :1] * a]), np.hstack([z, a, -b[:, 1:2] * a])])
    Hc = np.linalg.svd(A)[2][-1].reshape(3, 3)
    return np.linalg.inv(T2) @ Hc @ T1


def same(A, B):
    """A and B up to scale (either sign): the distance of their unit normalisations."""
    a, b = A.ravel() / np.linalg.norm(A), B.ravel() / np.linalg.norm(B)
    return min(np.linalg.norm(a - b), np.linalg.norm(a + b))


@pytest.mark.parametrize("n", [4, 10, 100, 1000])
def test_exact_vs_opencv(n):
    rng = np.random.default_rng(n)
    H0 = plane_pair(rng)[3]
    x1 = rng.uniform([0, 0], [640, 480], (n, 2))
    x2 = transfer(H0, x1)
    H = porient.homography(x1, x2)
    assert same(H, H0) < 1e-10
    assert abs(np.linalg.norm(H) - 1) < 1e-14 and np.linalg.det(H) > 0
    Hcv, _ = cv2.findHomography(x1, x2, 0)
    assert same(H, Hcv) < 1e-5  # OpenCV's own error on exact points is ~1e-6


def test_noisy_vs_numpy_and_opencv():
    rng = np.random.default_rng(7)
    H0 = plane_pair(rng)[3]
    x1 = rng.uniform([0, 0], [640, 480], (200, 2))
    x2 = transfer(H0, x1) + 0.5 * rng.standard_normal((200, 2))
    H = porient.homography(x1, x2)
    assert same(H, numpy_dlt(x1, x2)) < 1e-11
    # OpenCV refines the DLT by LM on the transfer error: equal at the noise level
    Hcv, _ = cv2.findHomography(x1, x2, 0)
    centre = np.array([[320.0, 240.0]])
    assert np.linalg.norm(transfer(H, centre) - transfer(Hcv, centre)) < 0.1


def test_refine_vs_scipy_and_opencv():
    scipy_opt = pytest.importorskip("scipy.optimize")
    rng = np.random.default_rng(8)
    H0 = plane_pair(rng)[3]
    x1 = rng.uniform([0, 0], [640, 480], (100, 2))
    x2 = transfer(H0, x1) + 0.7 * rng.standard_normal((100, 2))
    H = porient.refine_homography(x1, x2, porient.homography(x1, x2))
    assert abs(np.linalg.norm(H) - 1) < 1e-14 and np.linalg.det(H) > 0

    def res(h):
        return (transfer(h.reshape(3, 3), x1) - x2).ravel()
    G0 = porient.homography(x1, x2)
    ls = scipy_opt.least_squares(res, (G0 / G0[2, 2]).ravel(), method="lm", xtol=1e-15,
                                 ftol=1e-15, gtol=1e-15)
    G = ls.x.reshape(3, 3)
    centre = np.array([[320.0, 240.0], [0.0, 0.0], [640.0, 480.0]])
    assert np.abs(transfer(H, centre) - transfer(G, centre)).max() < 1e-7
    assert (res(H.ravel()) ** 2).sum() <= (res(G.ravel()) ** 2).sum() * (1 + 1e-12)
    Hcv, _ = cv2.findHomography(x1, x2, 0)
    assert np.abs(transfer(H, centre) - transfer(Hcv, centre)).max() < 1e-3
    with pytest.raises(porient.TooFewError):
        porient.refine_homography(x1[:3], x2[:3], H)


@pytest.mark.parametrize("method", ["RANSAC", "USAC_MAGSAC"])
def test_ransac_vs_opencv(method):
    rng = np.random.default_rng(11)
    H0 = plane_pair(rng)[3]
    n, nout = 500, 200
    x1 = rng.uniform([0, 0], [640, 480], (n, 2))
    x2 = transfer(H0, x1) + 0.5 * rng.standard_normal((n, 2))
    x2[:nout] = rng.uniform([0, 0], [640, 480], (nout, 2))
    H, info = porient.ransac_homography(x1, x2, threshold=2.0, seed=3)
    truth = np.arange(n) >= nout
    assert (info["inliers"] != truth).sum() <= 3
    Hcv, mask = cv2.findHomography(x1, x2, getattr(cv2, method), 2.0)
    assert (mask.ravel().astype(bool) != truth).sum() <= 6
    # both near the truth, and porient's inlier RMS no worse than OpenCV's (1% slack)
    centre = np.array([[320.0, 240.0]])
    assert np.linalg.norm(transfer(H, centre) - transfer(H0, centre)) < 0.2
    assert np.linalg.norm(transfer(Hcv, centre) - transfer(H0, centre)) < 0.3

    def rms(G):
        return np.sqrt(((transfer(G, x1[truth]) - x2[truth]) ** 2).sum(1).mean())
    assert rms(H) <= 1.01 * rms(Hcv)
    H2, info2 = porient.ransac_homography(x1, x2, threshold=2.0, seed=3)
    assert np.array_equal(H, H2) and np.array_equal(info["inliers"], info2["inliers"])


def test_pose_vs_ippe():
    rng = np.random.default_rng(5)
    for _ in range(10):
        R0 = rot(rng.standard_normal(3), rng.uniform(0.1, 0.6)) @ np.diag([1.0, -1.0, -1.0])
        X0 = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(3, 6)])
        XY = rng.uniform(-1, 1, (30, 2))
        Xw = np.c_[XY, np.zeros(30)]
        x = (K @ R0 @ (Xw - X0).T).T
        x = x[:, :2] / x[:, 2:]
        assert (((R0 @ (Xw - X0).T))[2] > 0).all()
        H = porient.homography(XY, x)
        R, C = porient.homography_to_pose(H, K)
        assert np.abs(R - R0).max() < 1e-9 and np.abs(C - X0).max() < 1e-8
        ok, rvec, tvec = cv2.solvePnP(Xw, x, K, None, flags=cv2.SOLVEPNP_IPPE)
        assert ok
        Rcv = cv2.Rodrigues(rvec)[0]
        assert np.abs(R - Rcv).max() < 1e-6
        assert np.abs(C - (-Rcv.T @ tvec.ravel())).max() < 1e-5


def test_decompose_vs_opencv():
    rng = np.random.default_rng(21)
    for _ in range(20):
        R0, Td, n0, H = plane_pair(rng)
        sols = porient.homography_decompose(-3.0 * H, K)
        assert len(sols) == 4
        assert sum(np.abs(R - R0).max() < 1e-10 and np.abs(T - Td).max() < 1e-10
                   and np.abs(nn - n0).max() < 1e-10 for R, T, nn in sols) == 1
        assert all(sols[k][2][2] >= sols[k + 1][2][2] - 1e-12 for k in range(3))
        cnt, Rs, ts, ns = cv2.decomposeHomographyMat(H, K)
        assert cnt == 4
        # the same set of motions: OpenCV's t/d = −R T/d
        for R, T, nn in sols:
            assert min(np.abs(R - Rc).max() + np.abs(-R @ T - tc.ravel()).max()
                       + np.abs(nn - nc.ravel()).max()
                       for Rc, tc, nc in zip(Rs, ts, ns)) < 1e-8
        # the points of the plane keep the true one among at most two
        m = np.c_[rng.uniform(-0.2, 0.2, (10, 2)), np.ones(10)]
        x1 = (K @ m.T).T
        kept = porient.homography_decompose(H, K, K, x1)
        assert 1 <= len(kept) <= 2
        assert any(np.abs(R - R0).max() < 1e-10 for R, _, _ in kept)


def test_errors():
    x = np.array([[0, 0], [10, 0], [10, 10], [0, 10], [3, 4]], float)
    with pytest.raises(porient.TooFewError):
        porient.homography(x[:3], x[:3])
    with pytest.raises(ValueError):
        porient.homography(x, x[:4])
    with pytest.raises(porient.NonFiniteError):
        porient.homography(np.where(x == 3, np.nan, x), x)
    with pytest.raises(porient.DegenerateError):
        porient.homography([[0, 0], [1, 1], [2, 2], [0, 5]], x[:4])
    with pytest.raises(porient.InvalidArgumentError):
        porient.homography(np.zeros((5, 4)), x)
    with pytest.raises(porient.TooFewError):
        porient.ransac_homography(x[:3], x[:3])
    with pytest.raises(porient.InvalidArgumentError):
        porient.ransac_homography(x, x, threshold=-1.0)
    with pytest.raises(porient.DegenerateError):
        porient.homography_to_pose(np.eye(3), np.zeros((3, 3)))
    with pytest.raises(porient.InvalidArgumentError):
        porient.homography_to_pose(np.eye(3), np.eye(4))
    with pytest.raises(porient.NonFiniteError):
        porient.homography_decompose(np.full((3, 3), np.inf), K)
    with pytest.raises(porient.DegenerateError):
        porient.homography_decompose(np.diag([1.0, 1.0, 0.0]), K)
    R, C = porient.homography_to_pose(K @ np.array([[1, 0, 0], [0, 1, 0], [0, 0, 5.0]]), K)
    assert np.allclose(R, np.eye(3)) and np.allclose(C, [0, 0, -5])
    assert porient.homography_decompose(np.eye(3), K)[0][1].tolist() == [0, 0, 0]
