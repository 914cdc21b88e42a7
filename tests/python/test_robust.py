"""Binding tests for EN §7 (robust estimation): the built-in models on seeded synthetic
scenes with outliers, cross-checked against OpenCV where it has the same estimator, the
plug-in interface with a Python model, reproducibility and errors."""

import numpy as np
import pytest

import porient

cv2 = pytest.importorskip("cv2")


def look_at(C, target):
    z = target - C
    z /= np.linalg.norm(z)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.vstack([x, y, z])


def scene(rng, n, n_in, sigma=0.5, views=2):
    K = np.array([[800.0, 0.5, 320], [0, 810, 240], [0, 0, 1]])
    X = rng.uniform([-4, -3, 9], [4, 3, 15], size=(n, 3))
    centres = [np.array([-2.0, 0, 0]), np.array([2.0, 0.5, 0.3]), np.array([0.3, 2.2, -0.5])]
    Ps, xs = [], []
    for C in centres[:views]:
        R = look_at(C, np.array([0.0, 0, 12]))
        P = K @ R @ np.hstack([np.eye(3), -C[:, None]])
        x = (P @ np.hstack([X, np.ones((n, 1))]).T).T
        x = x[:, :2] / x[:, 2:] + sigma * rng.standard_normal((n, 2))
        lo, hi = x[:n_in].min(0), x[:n_in].max(0)
        x[n_in:] = rng.uniform(lo, hi, size=(n - n_in, 2))
        Ps.append(P)
        xs.append(x)
    return K, X, Ps, xs


def sampson(F, x1, x2):
    """Sampson distances for x1ᵀ F x2 = 0 (the library's convention)."""
    a = np.hstack([x1, np.ones((len(x1), 1))])
    b = np.hstack([x2, np.ones((len(x2), 1))])
    Fb, Fta = b @ F.T, a @ F
    e = np.sum(a * Fb, axis=1)
    return np.abs(e) / np.sqrt(Fb[:, 0] ** 2 + Fb[:, 1] ** 2 + Fta[:, 0] ** 2 + Fta[:, 1] ** 2)


@pytest.mark.parametrize("outliers", [0.0, 0.3, 0.6])
def test_ransac_fundamental_against_opencv(outliers):
    rng = np.random.default_rng(10 + int(10 * outliers))
    n = 500
    n_in = int(round((1 - outliers) * n))
    _, _, _, (x1, x2) = scene(rng, n, n_in)
    F, info = porient.ransac_fundamental(x1, x2, threshold=1.0, seed=0)
    assert F.shape == (3, 3) and info["inliers"].dtype == bool
    assert info["n_inliers"] == info["inliers"].sum()
    assert info["inliers"][:n_in].mean() >= 0.93
    assert info["inliers"][n_in:].sum() <= 0.02 * n_in + 2
    assert info["stop_reason"] == "confidence"
    # OpenCV's F is the transpose: x2ᵀ F_cv x1 = 0
    Fcv, mask = cv2.findFundamentalMat(x1, x2, cv2.USAC_MAGSAC, 1.0, 0.999, 10000)
    rms = np.sqrt(np.mean(sampson(F, x1[:n_in], x2[:n_in]) ** 2))
    rms_cv = np.sqrt(np.mean(sampson(Fcv.T, x1[:n_in], x2[:n_in]) ** 2))
    assert rms <= 1.02 * rms_cv
    assert abs(np.sqrt(np.mean(sampson(F, x1, x2)[info["inliers"]] ** 2)) - info["rms"]) < 1e-9


def test_ransac_fundamental_prosac_stops_early():
    """Qualities that rank the inliers first: PROSAC's own stopping rule ends the run after a
    small fraction of the uniform samples, with the accuracy of uniform sampling and of
    OpenCV's USAC_MAGSAC (true-inlier Sampson RMS within 2%)."""
    rng = np.random.default_rng(21)
    n, n_in = 800, 320
    _, _, _, (x1, x2) = scene(rng, n, n_in)
    q = np.r_[np.ones(n_in), np.zeros(n - n_in)] + rng.uniform(0, 1.5, n)
    Fu, iu = porient.ransac_fundamental(x1, x2)
    Fp, ip = porient.ransac_fundamental(x1, x2, quality=q)
    assert ip["stop_reason"] == "confidence" and iu["stop_reason"] == "confidence"
    assert 10 * ip["iterations"] <= iu["iterations"]
    Fcv, _ = cv2.findFundamentalMat(x1, x2, cv2.USAC_MAGSAC, 1.0, 0.999, 10000)
    rms = [np.sqrt(np.mean(sampson(F, x1[:n_in], x2[:n_in]) ** 2)) for F in (Fp, Fu, Fcv.T)]
    assert rms[0] <= 1.02 * rms[1] and rms[0] <= 1.02 * rms[2]
    assert ip["inliers"][:n_in].mean() >= 0.93
    Fp2, ip2 = porient.ransac_fundamental(x1, x2, quality=q)
    assert np.array_equal(Fp, Fp2) and ip2["iterations"] == ip["iterations"]


def test_ransac_fundamental_reproducible_and_options():
    rng = np.random.default_rng(3)
    _, _, _, (x1, x2) = scene(rng, 300, 150)
    F1, i1 = porient.ransac_fundamental(x1, x2, seed=5)
    F2, i2 = porient.ransac_fundamental(x1, x2, seed=5)
    assert np.array_equal(F1, F2) and np.array_equal(i1["inliers"], i2["inliers"])
    q = np.r_[np.ones(150), np.zeros(150)] + rng.uniform(0, 1.5, 300)
    F3, i3 = porient.ransac_fundamental(x1, x2, quality=q, scoring=porient.SCORE_RANSAC)
    assert i3["inliers"][:150].mean() > 0.9
    _, i4 = porient.ransac_fundamental(x1, x2, max_iterations=7)
    assert i4["iterations"] <= 7
    with pytest.raises(porient.CancelledError):
        porient.ransac_fundamental(x1, x2, progress=lambda it, bound, inl: it >= 3)
    with pytest.raises(porient.TooFewError):
        porient.ransac_fundamental(x1[:6], x2[:6])
    with pytest.raises(porient.InvalidArgumentError):
        porient.ransac_fundamental(x1, x2, threshold=-1)
    bad = x1.copy()
    bad[4, 0] = np.nan
    with pytest.raises(porient.NonFiniteError):
        porient.ransac_fundamental(bad, x2)
    with pytest.raises(ValueError):
        porient.ransac_fundamental(x1, x2[:10])


def test_ransac_essential_against_opencv():
    rng = np.random.default_rng(21)
    n, n_in = 400, 240
    K, _, Ps, (x1, x2) = scene(rng, n, n_in)
    E, info = porient.ransac_essential(x1, x2, K, K)
    assert abs(np.linalg.norm(E) - np.sqrt(2)) < 1e-9
    assert info["inliers"][:n_in].mean() >= 0.93
    Ki = np.linalg.inv(K)
    F = Ki.T @ E @ Ki
    Ecv, _ = cv2.findEssentialMat(x1, x2, K, cv2.RANSAC, 0.999, 1.0)
    Fcv = Ki.T @ Ecv[:3].T @ Ki  # OpenCV's E is the transpose too
    rms = np.sqrt(np.mean(sampson(F, x1[:n_in], x2[:n_in]) ** 2))
    rms_cv = np.sqrt(np.mean(sampson(Fcv, x1[:n_in], x2[:n_in]) ** 2))
    assert rms <= 1.02 * rms_cv


def test_ransac_dlt_and_trifocal():
    rng = np.random.default_rng(31)
    n, n_in = 300, 180
    _, X, Ps, xs = scene(rng, n, n_in, views=3)
    P, info = porient.ransac_dlt(xs[0], X)
    assert P.shape == (3, 4) and abs(np.linalg.norm(P) - 1) < 1e-12
    # against the true camera: reprojection of the noise-free points
    Xh = np.hstack([X, np.ones((n, 1))])
    y, yt = (P @ Xh.T).T, (Ps[0] @ Xh.T).T
    err = np.linalg.norm(y[:n_in, :2] / y[:n_in, 2:] - yt[:n_in, :2] / yt[:n_in, 2:], axis=1)
    assert np.sqrt(np.mean(err ** 2)) < 0.2
    assert info["inliers"][:n_in].mean() >= 0.84 and info["inliers"][n_in:].sum() <= 2
    T, tinfo = porient.ransac_trifocal(xs[0], xs[1], xs[2], threshold=2.0)
    assert T.shape == (3, 3, 3)
    assert tinfo["inliers"][:n_in].mean() >= 0.84 and tinfo["inliers"][n_in:].sum() <= 2
    assert tinfo["rms"] < 1.5


def test_python_plugin_model_line():
    """The plug-in point with Python callables: a 2D line through 2 points."""
    rng = np.random.default_rng(41)
    n, n_in = 200, 120
    t = rng.uniform(-100, 100, n_in)
    pts = np.vstack([np.c_[t, 0.5 * t + 3] + 0.5 * rng.standard_normal((n_in, 2)),
                     rng.uniform(-100, 100, (n - n_in, 2))])

    def minimal(idx):
        a, b = pts[idx[0]], pts[idx[1]]
        l = np.cross(np.r_[a, 1], np.r_[b, 1])
        s = np.hypot(l[0], l[1])
        return [] if s == 0 else [l / s]

    def residual(l, i):
        return float((l[0] * pts[i, 0] + l[1] * pts[i, 1] + l[2]) ** 2)

    def refit(idx, w, cur):
        p, ww = pts[idx], w / w.sum()
        c = ww @ p
        d = p - c
        S = (d * ww[:, None]).T @ d
        nrm = np.linalg.eigh(S)[1][:, 0]
        if nrm @ cur[:2] < 0:
            nrm = -nrm
        return np.r_[nrm, -nrm @ c]

    l, info = porient.ransac(n, 2, 3, minimal, residual, refit=refit, threshold=1.0,
                             max_iterations=200)
    assert info["inliers"][:n_in].mean() > 0.9 and info["inliers"][n_in:].sum() <= 3
    assert abs(abs(l[:2] @ np.array([0.5, -1]) / np.sqrt(1.25)) - 1) < 1e-4
    l2 = porient.robust_refine(n, 3, residual, refit, l + [0, 0, 1.5], c=2.0, sample_size=2)
    assert abs(abs(l2[2]) - abs(l[2])) < 0.2

    # the batch hook: the same values in one call per run of observations, so the same run
    calls = []

    def residuals(l, i0, count):
        calls.append(count)
        p = pts[i0:i0 + count]
        return (l[0] * p[:, 0] + l[1] * p[:, 1] + l[2]) ** 2

    lb, binfo = porient.ransac(n, 2, 3, minimal, residual, refit=refit, threshold=1.0,
                               max_iterations=200, residuals=residuals)
    assert calls and max(calls) <= 64
    assert np.array_equal(lb, l) and np.array_equal(binfo["inliers"], info["inliers"])
    arrays = ("inliers", "residuals")
    assert np.array_equal(binfo["residuals"], info["residuals"])
    assert {k: v for k, v in binfo.items() if k not in arrays} == \
        {k: v for k, v in info.items() if k not in arrays}
    calls.clear()
    lb2 = porient.robust_refine(n, 3, residual, refit, l + [0, 0, 1.5], c=2.0, sample_size=2,
                                residuals=residuals)
    assert calls and np.array_equal(lb2, l2)


def test_refine_builtin_models():
    rng = np.random.default_rng(51)
    n, n_in = 300, 240
    K, X, Ps, xs = scene(rng, n, n_in, views=3)
    x1, x2, x3 = xs
    # F from a contaminated least-squares start comes back with Cauchy IRLS
    Fcv, _ = cv2.findFundamentalMat(x1[:n_in + 3], x2[:n_in + 3], cv2.FM_8POINT)
    F = porient.refine_fundamental(x1, x2, Fcv.T, c=1.0, iterations=30)
    Fall, _ = cv2.findFundamentalMat(x1[:n_in], x2[:n_in], cv2.FM_8POINT)
    rms = np.sqrt(np.mean(sampson(F, x1[:n_in], x2[:n_in]) ** 2))
    rms_all = np.sqrt(np.mean(sampson(Fall.T, x1[:n_in], x2[:n_in]) ** 2))
    assert rms <= 1.02 * rms_all
    E, _ = porient.ransac_essential(x1, x2, K, K, mestimator=porient.MEST_NONE)
    E2 = porient.refine_essential(x1, x2, K, K, E)
    assert abs(np.linalg.norm(E2) - np.sqrt(2)) < 1e-9
    P, _ = porient.ransac_dlt(x1, X, mestimator=porient.MEST_NONE)
    P2 = porient.refine_dlt(x1, X, P)
    assert P2.shape == (3, 4) and np.all(np.isfinite(P2))
    T, _ = porient.ransac_trifocal(x1, x2, x3, threshold=2.0, mestimator=porient.MEST_NONE)
    T2 = porient.refine_trifocal(x1, x2, x3, T)
    assert T2.shape == (3, 3, 3)
    with pytest.raises(porient.InvalidArgumentError):
        porient.refine_fundamental(x1, x2, F, c=0)


def test_workspace_size():
    """po_robust_workspace_size: positive, growing with n (at least the per-observation
    arrays), and with the number of models a caller's solver may return."""
    a, b = porient.workspace_size(100), porient.workspace_size(1000)
    assert 0 < a < b
    assert b - a >= 900 * 8  # at least one double (or index) per observation more
    one = porient.workspace_size(500, sample_size=2, model_dim=3, max_models=1)
    ten = porient.workspace_size(500, sample_size=2, model_dim=3, max_models=10)
    assert 0 < one <= ten


def many_to_one(rng, view, views=2):
    """60 true correspondences (σ = 0.5 px), 100 points of the other image(s) all matched to
    the point of true match 0 in image `view`, 40 uniform outliers (issue 12, §3)."""
    K, X, Ps, xs = scene(rng, 200, 60, views=views)
    xs[view][60:160] = xs[view][0]
    return K, X, Ps, xs


def eight_point(x1, x2):
    """Hartley's normalised 8-point F (x1ᵀ F x2 = 0) in numpy: the all-inlier yardstick."""
    def norm(x):
        m = x.mean(0)
        s = np.sqrt(2) / np.sqrt(np.mean(np.sum((x - m) ** 2, 1)))
        return np.array([[s, 0, -s * m[0]], [0, s, -s * m[1]], [0, 0, 1]])
    T1, T2 = norm(x1), norm(x2)
    a = (T1 @ np.c_[x1, np.ones(len(x1))].T).T
    b = (T2 @ np.c_[x2, np.ones(len(x2))].T).T
    A = np.einsum("ni,nj->nij", a, b).reshape(len(a), 9)
    F = np.linalg.svd(A)[2][-1].reshape(3, 3)
    U, s, Vt = np.linalg.svd(F)
    return T1.T @ (U @ np.diag([s[0], s[1], 0]) @ Vt) @ T2


def epipole_distance(F, q, view):
    """Distance in pixels of the epipole of F in image view + 1 (numpy SVD: F e2 = 0, Fᵀ e1 =
    0) from the point q."""
    U, _, Vt = np.linalg.svd(F)
    e = U[:, 2] if view == 0 else Vt[2]
    return np.inf if e[2] == 0 else np.linalg.norm(e[:2] / e[2] - q)


@pytest.mark.parametrize("view", [0, 1])
def test_many_to_one_fundamental_essential(view):
    """The F of po_ransac_fundamental and the E of po_ransac_essential on 10 seeded
    many-to-one scenes: true-inlier Sampson RMS below twice the all-inlier estimate's, the
    epipole more than 50 px from the repeated point, fewer than 10 of the 100 marked. Without
    the degeneracy tests, F takes the epipole on the repeated point in most scenes."""
    wrong = {"F": 0, "E": 0, "F without degeneracy": 0}
    for seed in range(10):
        K, _, _, (x1, x2) = many_to_one(np.random.default_rng(100 + 10 * view + seed), view)
        q = (x1, x2)[view][0]
        rms_all = np.sqrt(np.mean(sampson(eight_point(x1[:60], x2[:60]), x1[:60], x2[:60]) ** 2))
        Ki = np.linalg.inv(K)
        for name in wrong:
            if name == "E":
                E, info = porient.ransac_essential(x1, x2, K, K)
                F = Ki.T @ E @ Ki
            else:
                F, info = porient.ransac_fundamental(x1, x2, degeneracy=name == "F")
            rms = np.sqrt(np.mean(sampson(F, x1[:60], x2[:60]) ** 2))
            assert info["n_inliers"] == info["inliers"].sum()
            if (rms >= 2 * rms_all or epipole_distance(F, q, view) <= 50
                    or info["inliers"][60:160].sum() >= 10):
                wrong[name] += 1
    assert wrong["F"] == 0 and wrong["E"] == 0, wrong
    assert wrong["F without degeneracy"] >= 5, wrong


def test_many_to_one_trifocal_dlt():
    """T with the repeated point in image 3 (a T that transfers every pair there explains
    its 100 triplets), P with 100 object points on one image point (a rank-1 P projects them
    all there): 10 seeded scenes each, true-inlier transfer (reprojection) RMS below twice the
    all-inlier linear estimate's, fewer than 10 of the 100 marked."""
    for seed in range(10):
        _, X, _, xs = many_to_one(np.random.default_rng(200 + seed), 2, views=3)
        T, info = porient.ransac_trifocal(xs[0], xs[1], xs[2], threshold=2.0)
        Tall = porient.trifocal_linear(xs[0][:60], xs[1][:60], xs[2][:60])

        def transfer_rms(T):
            y = porient.trifocal_transfer(T, xs[0][:60], xs[1][:60])
            return np.sqrt(np.mean(np.sum((y - xs[2][:60]) ** 2, 1)))
        assert transfer_rms(T) < 2 * transfer_rms(Tall)
        assert info["inliers"][60:160].sum() < 10
        _, X, _, xs = many_to_one(np.random.default_rng(300 + seed), 0)
        P, info = porient.ransac_dlt(xs[0], X)
        Xh = np.c_[X[:60], np.ones(60)]

        def reproj_rms(P):
            y = (P @ Xh.T).T
            return np.sqrt(np.mean(np.sum((y[:, :2] / y[:, 2:] - xs[0][:60]) ** 2, 1)))
        assert reproj_rms(P) < 2 * reproj_rms(porient.dlt(xs[0][:60], X[:60]))
        assert info["inliers"][60:160].sum() < 10
