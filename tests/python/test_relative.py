"""Binding tests for the calibrated pair (EN §5.1–5.2): E = S(T) Rᵀ with n1ᵀ E n2 = 0.

OpenCV's essential matrix is the transpose (x2ᵀ E_cv x1 = 0) and its recoverPose returns
the same R with t = −R T: every comparison below goes through that conversion.
"""

import numpy as np
import pytest

import porient

cv2 = pytest.importorskip("cv2")


def rot(rng, scale=0.3):
    w = rng.normal(size=3) * scale
    R, _ = cv2.Rodrigues(w)
    return R


def scene(rng, n=60, T=None, sigma=0.0, f=800.0):
    """Camera 1 = K[I|0], camera 2 = K R[I|−T]; points 4–9 in front. Returns a dict."""
    R = rot(rng)
    if T is None:
        T = np.array([1.0, rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)])
    T = T / np.linalg.norm(T)
    K = np.array([[f, 0, 320], [0, f * 1.01, 240], [0, 0, 1.0]])
    X = np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(4, 9, n)])
    n1 = X / X[:, 2:]
    Y = (X - T) @ R.T
    n2 = Y / Y[:, 2:]
    assert np.all(Y[:, 2] > 0)
    x1 = n1 @ K.T
    x2 = n2 @ K.T
    if sigma > 0:
        x1[:, :2] += rng.normal(scale=sigma, size=(n, 2))
        x2[:, :2] += rng.normal(scale=sigma, size=(n, 2))
    Ki = np.linalg.inv(K)
    P1 = K @ np.hstack([np.eye(3), np.zeros((3, 1))])
    P2 = K @ R @ np.hstack([np.eye(3), -T[:, None]])
    return dict(R=R, T=T, K=K, X=X, x1=x1, x2=x2, n1=x1 @ Ki.T, n2=x2 @ Ki.T, P1=P1, P2=P2,
                E=porient.essential_from_orientation(R, T))


def up_to_scale(A, B):
    a, b = A.ravel() / np.linalg.norm(A), B.ravel() / np.linalg.norm(B)
    return min(np.linalg.norm(a - b), np.linalg.norm(a + b))


def angle(Ra, Rb):
    return np.degrees(np.linalg.norm(cv2.Rodrigues(Ra @ Rb.T)[0]))


def test_essential_from_orientation_is_opencv_transposed():
    rng = np.random.default_rng(1)
    s = scene(rng)
    E = s["E"]
    np.testing.assert_allclose(np.einsum("ij,ij->i", s["n1"] @ E, s["n2"]), 0, atol=1e-12)
    # OpenCV's E for x2 = R x1 + t, t = −R T, is [t]x R: exactly E.T
    t = -s["R"] @ s["T"]
    tx = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
    np.testing.assert_allclose(tx @ s["R"], E.T, atol=1e-14)
    Ecv, _ = cv2.findEssentialMat(s["x1"][:, :2], s["x2"][:, :2], s["K"], method=cv2.LMEDS)
    assert up_to_scale(Ecv[:3].T, E) < 1e-6
    # F <-> E with K1, K2: E = K1ᵀ F K2 and F from the projections (EN §5.1)
    F = porient.fundamental_from_projections(s["P1"], s["P2"])
    assert up_to_scale(porient.essential_from_fundamental(F, s["K"], s["K"]), E) < 1e-10
    assert up_to_scale(porient.fundamental_from_essential(E, s["K"], s["K"]), F) < 1e-10
    with pytest.raises(porient.DegenerateError):
        porient.essential_from_orientation(np.eye(3), np.zeros(3))


def test_essential_project():
    rng = np.random.default_rng(2)
    M = rng.normal(size=(3, 3))
    E = porient.essential_project(M)
    np.testing.assert_allclose(np.linalg.svd(E, compute_uv=False), [1, 1, 0], atol=1e-14)
    U, _, Vt = np.linalg.svd(M)
    assert up_to_scale(E, U[:, :2] @ Vt[:2]) < 1e-14
    with pytest.raises(porient.DegenerateError):
        porient.essential_project(np.outer([1, 2, 3], [1, 0, 1]))


def test_essential_5pt_matches_opencv_roots():
    rng = np.random.default_rng(3)
    for _ in range(10):
        s = scene(rng)
        n1, n2 = s["n1"][:5], s["n2"][:5]
        Es = porient.essential_5pt(n1, n2)
        assert 1 <= len(Es) <= 10
        assert min(up_to_scale(E, s["E"]) for E in Es) < 1e-8
        for E in Es:
            np.testing.assert_allclose(np.einsum("ij,ij->i", n1 @ E, n2), 0, atol=1e-10)
        Ecv, _ = cv2.findEssentialMat(n1[:, :2], n2[:, :2], np.eye(3), method=cv2.RANSAC,
                                      prob=0.999, threshold=1e-3)
        roots_cv = [Ecv[3 * k:3 * k + 3].T for k in range(Ecv.shape[0] // 3)]
        # every real root OpenCV finds is one of ours (OpenCV's E transposed)
        for Ec in roots_cv:
            assert min(up_to_scale(Ec, E) for E in Es) < 1e-6
    with pytest.raises(porient.InvalidArgumentError):
        porient.essential_5pt(n1[:4], n2[:4])


def test_relative_orientation_equals_recover_pose():
    rng = np.random.default_rng(4)
    for T in (None, np.array([0.05, 0.02, 1.0]), np.array([1.0, 0.0, 0.001])):
        s = scene(rng, T=T)
        R, Tr = porient.relative_orientation(-3 * s["E"], s["n1"], s["n2"])
        np.testing.assert_allclose(R, s["R"], atol=1e-9)
        np.testing.assert_allclose(Tr, s["T"], atol=1e-9)
        _, Rcv, tcv, _ = cv2.recoverPose(s["E"].T, s["n1"][:, :2], s["n2"][:, :2])
        np.testing.assert_allclose(Rcv, R, atol=1e-9)
        np.testing.assert_allclose(-Rcv.T @ tcv.ravel(), Tr, atol=1e-9)


def test_relative_orientation_cheirality():
    rng = np.random.default_rng(5)
    s = scene(rng)
    # pure rotation: no parallax; any E = S(t) Rᵀ fits and none may be guessed
    n2 = s["n1"] @ s["R"].T
    E = porient.essential_from_orientation(s["R"], [0.2, 0.5, -0.3])
    with pytest.raises(porient.CheiralityError):
        porient.relative_orientation(E, s["n1"], n2)
    # half of the points behind both cameras (mirrored through the first centre)
    X = s["X"].copy()
    X[::2] *= -1
    m1, Y = X / X[:, 2:], (X - s["T"]) @ s["R"].T
    m2 = Y / Y[:, 2:]
    with pytest.raises(porient.CheiralityError):
        porient.relative_orientation(s["E"], m1, m2)
    with pytest.raises(porient.TooFewError):
        porient.relative_orientation(s["E"], np.zeros((0, 3)), np.zeros((0, 3)))


def test_noisy_pose_no_worse_than_opencv():
    """0.5 px noise, 60 points: the linear E of all points + relative orientation against
    findEssentialMat (5-point RANSAC) + recoverPose on the same points."""
    rng = np.random.default_rng(6)
    ours, theirs = [], []
    for _ in range(20):
        s = scene(rng, sigma=0.5)
        E = porient.essential_8pt(s["n1"], s["n2"])
        R, T = porient.relative_orientation(E, s["n1"], s["n2"])
        Ecv, _ = cv2.findEssentialMat(s["x1"][:, :2], s["x2"][:, :2], s["K"],
                                      method=cv2.RANSAC, prob=0.999, threshold=1.0)
        _, Rcv, tcv, _ = cv2.recoverPose(Ecv[:3], s["x1"][:, :2], s["x2"][:, :2], s["K"])
        Tcv = -Rcv.T @ tcv.ravel()
        ours.append(angle(R, s["R"]) + np.degrees(np.arccos(min(1, T @ s["T"]))))
        theirs.append(angle(Rcv, s["R"]) + np.degrees(np.arccos(min(1, Tcv @ s["T"]))))
    assert np.median(ours) <= np.median(theirs)


def test_triangulate_is_the_svd_null_vector():
    """Linear triangulation = the smallest right singular vector (numpy SVD) of the
    documented rows, on noisy points, points at infinity seen at finite image points (the
    adjugate path) and rays that miss each other."""
    rng = np.random.default_rng(11)
    s = scene(rng, n=203, sigma=2.0)
    x1, x2 = s["x1"].copy(), s["x2"].copy()
    D = np.column_stack([rng.uniform(-1, 1, 20), rng.uniform(-1, 1, 20), np.ones(20)])
    x1[:20] = D @ s["P1"][:, :3].T  # the vanishing points of the directions D
    x2[:20] = D @ s["P2"][:, :3].T
    x2[20:25, 0] += 150.0  # rays far from meeting
    X, nd = porient.triangulate_points(s["P1"], s["P2"], x1, x2)
    assert nd == 0
    for i in range(len(x1)):
        rows = []
        for P, x in ((s["P1"], x1[i]), (s["P2"], x2[i])):
            P = P / np.linalg.norm(P[2, :3])
            rows += [(x[1] * P[2] - x[2] * P[1]) / x[2], (x[2] * P[0] - x[0] * P[2]) / x[2]]
        _, sv, Vt = np.linalg.svd(np.array(rows))
        v = Vt[3]  # either sign: d below takes the nearer of ±v (v[3] may be an exact 0)
        q = sv[3] / sv[2]
        d = min(np.linalg.norm(X[i] - v), np.linalg.norm(X[i] + v))
        # the documented accuracy: the adjugate with two steps is O((σ4/σ3)^5)
        assert d < 1e-10 + 10 * q ** 5, (i, d, q)
        if i >= 25:  # ordinary points: the least-squares vector to rounding
            assert d < 1e-10, (i, d, q)
        np.testing.assert_allclose(porient.triangulate(s["P1"], s["P2"], x1[i], x2[i]), X[i],
                                   atol=1e-15)


def test_triangulate_against_opencv():
    rng = np.random.default_rng(7)
    s = scene(rng)
    X, nd = porient.triangulate_points(s["P1"], s["P2"], s["x1"], s["x2"])
    assert nd == 0
    np.testing.assert_allclose(X[:, :3] / X[:, 3:], s["X"], rtol=1e-9, atol=1e-9)
    Xcv = cv2.triangulatePoints(s["P1"], s["P2"], s["x1"][:, :2].T, s["x2"][:, :2].T).T
    np.testing.assert_allclose(Xcv[:, :3] / Xcv[:, 3:], s["X"], rtol=1e-6)
    x = porient.triangulate(s["P1"], s["P2"], s["x1"][0], s["x2"][0])
    np.testing.assert_allclose(x, X[0], atol=1e-15)
    Xo, c1, c2 = porient.triangulate_optimal(s["P1"], s["P2"], s["x1"][0], s["x2"][0])
    np.testing.assert_allclose(Xo[:3] / Xo[3], s["X"][0], rtol=1e-9)

    # noisy: reprojection RMS of ours (linear) close to OpenCV's, optimal the best
    s = scene(rng, n=500, sigma=1.0)

    def rms(Xh):
        e = []
        for P, x in ((s["P1"], s["x1"]), (s["P2"], s["x2"])):
            u = Xh @ P.T
            e.append(u[:, :2] / u[:, 2:] - x[:, :2] / x[:, 2:])
        return np.sqrt(np.mean(np.concatenate(e) ** 2))

    Xl = porient.triangulate(s["P1"], s["P2"], s["x1"], s["x2"])
    Xo = porient.triangulate_optimal(s["P1"], s["P2"], s["x1"], s["x2"])
    Xcv = cv2.triangulatePoints(s["P1"], s["P2"], s["x1"][:, :2].T, s["x2"][:, :2].T).T
    # both cameras have ‖m3‖ = 1: the same rows as OpenCV, the same least-squares point
    np.testing.assert_allclose(Xl[:, :3] / Xl[:, 3:], Xcv[:, :3] / Xcv[:, 3:], rtol=1e-7)
    r_l, r_o, r_cv = rms(Xl), rms(Xo), rms(Xcv)
    assert r_o <= r_cv * (1 + 1e-9)
    assert r_o <= r_l * (1 + 1e-9)
    assert r_l <= 1.05 * r_cv
    with pytest.raises(porient.NonFiniteError):
        porient.triangulate(s["P1"], s["P2"], [np.nan, 0, 1], [0, 0, 1])
    with pytest.raises(porient.DegenerateError):
        porient.triangulate(s["P1"], s["P2"], [0, 0, 0], [0, 0, 1])


def test_bad_input_codes():
    rng = np.random.default_rng(8)
    s = scene(rng)
    with pytest.raises(porient.TooFewError):
        porient.essential_8pt(s["n1"][:7], s["n2"][:7])
    with pytest.raises(porient.InvalidArgumentError):
        porient.essential_8pt(s["n1"][:9], s["n2"][:8])
    bad = s["n1"][:5].copy()
    bad[2, 1] = np.inf
    with pytest.raises(porient.NonFiniteError):
        porient.essential_5pt(bad, s["n2"][:5])
    rep = s["n1"][:5].copy()
    rep2 = s["n2"][:5].copy()
    rep[4], rep2[4] = rep[0], rep2[0]
    with pytest.raises(porient.DegenerateError):
        porient.essential_5pt(rep, rep2)
