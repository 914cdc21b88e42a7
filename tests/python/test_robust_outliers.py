"""Issue 12 §4: po_ransac_fundamental at high and structured outlier rates, against OpenCV's
USAC_MAGSAC (10⁶ iterations, 1 px, 0.999), judged by the Sampson distance of the TRUE matches
under each F (not by the inlier count, which a false consensus inflates). Real matches: SIFT
(OpenCV) between the rectified Middlebury motorcycle pair that scikit-image's wheel ships,
whose true matches follow from its ground-truth disparity (epipolar lines are the rows).
Synthetic: uniform and structured outliers (many-to-one, repeated texture, near the epipolar
line, a second motion, a plane under another motion). Everything seeded; no timing here
(speed: porient-bench robust)."""

import numpy as np
import pytest

import porient
from test_robust import sampson  # Sampson distances in the library's convention

cv2 = pytest.importorskip("cv2")


def rms(F, x1, x2):
    return float(np.sqrt(np.mean(sampson(F, x1, x2) ** 2)))


def magsac(x1, x2):
    """OpenCV's USAC_MAGSAC F in porient's convention (OpenCV's is the transpose)."""
    Fcv, _ = cv2.findFundamentalMat(x1, x2, cv2.USAC_MAGSAC, 1.0, 0.999, 1000000)
    assert Fcv is not None and Fcv.shape == (3, 3)
    return Fcv.T


# ---- real matches: the Middlebury motorcycle pair of scikit-image ----

def motorcycle_matches():
    """SIFT nearest-neighbour matches of the motorcycle pair: x1, x2, Lowe's ratio, and
    which are true (also for tools/robust-real.py)."""
    data = pytest.importorskip("skimage.data")
    left, right, disp = data.stereo_motorcycle()
    g1 = cv2.cvtColor(left, cv2.COLOR_RGB2GRAY)
    g2 = cv2.cvtColor(right, cv2.COLOR_RGB2GRAY)
    sift = cv2.SIFT_create(nfeatures=2000)
    k1, d1 = sift.detectAndCompute(g1, None)
    k2, d2 = sift.detectAndCompute(g2, None)
    knn = cv2.BFMatcher(cv2.NORM_L2).knnMatch(d1, d2, k=2)
    x1 = np.array([k1[m[0].queryIdx].pt for m in knn])
    x2 = np.array([k2[m[0].trainIdx].pt for m in knn])
    ratio = np.array([m[0].distance / m[1].distance for m in knn])
    # true matches: on the same row (the pair is rectified) at the ground-truth disparity
    c = np.clip(np.round(x1).astype(int), 0, [disp.shape[1] - 1, disp.shape[0] - 1])
    d = disp[c[:, 1], c[:, 0]]
    true = (np.abs(x1[:, 1] - x2[:, 1]) < 1.5) & np.isfinite(d) & \
        (np.abs(x1[:, 0] - x2[:, 0] - d) < 3)
    return x1, x2, ratio, true


@pytest.fixture(scope="module")
def motorcycle():
    return motorcycle_matches()


def motorcycle_case(motorcycle, ratio_max, outliers, seed):
    """The matches of ratio < ratio_max; with outliers set, true matches dropped at random
    (seeded) until that share of the matches is outliers: real outliers (raw nearest
    neighbours: many-to-one, repeated texture, matches on the right row at the wrong
    disparity) at a chosen rate."""
    x1, x2, ratio, true = motorcycle
    sel = ratio < ratio_max
    t_idx, o_idx = np.flatnonzero(sel & true), np.flatnonzero(sel & ~true)
    if outliers is not None:
        rng = np.random.default_rng(seed)
        n_in = int(round(len(o_idx) * (1 - outliers) / outliers))
        t_idx = rng.choice(t_idx, min(n_in, len(t_idx)), replace=False)
    idx = np.sort(np.r_[t_idx, o_idx])
    return x1[idx], x2[idx], true[idx]


@pytest.mark.parametrize("ratio_max,outliers,seed", [
    (1.0, None, 0),   # raw nearest neighbours: 2000 matches, 64% outliers
    (0.8, None, 0),   # Lowe's ratio test: 826, 20%
    (1.0, 0.7, 1),    # raw, true matches thinned to 70% outliers
    (1.0, 0.8, 2),    # and to 80%
    (0.8, 0.8, 3),    # ratio-tested, 80%: 211 matches
])
def test_fundamental_real_matches_vs_magsac(motorcycle, ratio_max, outliers, seed):
    """On real SIFT matches porient's F is within 5% of USAC_MAGSAC's true-match Sampson RMS
    (and of the rectified pair's exact F, whose error is the matches' own noise), and the
    run stops on a confirmed bound at the requested confidence."""
    x1, x2, true = motorcycle_case(motorcycle, ratio_max, outliers, seed)
    assert true.sum() >= 40 and (~true).sum() >= 40
    F, info = porient.ransac_fundamental(x1, x2, threshold=1.0)
    assert info["stop_reason"] == "confidence"
    assert info["confidence"] >= 0.999 and info["iterations"] <= info["cap"]
    err = rms(F, x1[true], x2[true])
    err_cv = rms(magsac(x1, x2), x1[true], x2[true])
    F_rect = np.array([[0.0, 0, 0], [0, 0, -1], [0, 1, 0]])  # x1ᵀ F x2 = y2 − y1
    err_exact = rms(F_rect, x1[true], x2[true])
    assert err <= 1.05 * err_cv
    assert err <= 1.2 * err_exact
    # the true matches are found: at most 5% of them beyond the threshold are lost
    assert info["inliers"][true].mean() >= 0.95


@pytest.mark.parametrize("ratio_max,seed", [
    (1.0, 0),   # raw, thinned to 90% outliers: 1419 matches, 142 true
    (1.0, 9),   # a thinning whose sampling-loop best lies in a basin of higher MSAC cost
    (1.0, 5),   # a run redone for a repeated point whose first F is the better (model_f.c)
    (1.0, 2),   # the best dethroned by a sample from a neighbouring basin is the better
    (0.8, 0),   # ratio-tested, 90%: 188 matches, 19 true
    (0.8, 4),   # a false consensus (101 inliers against 111) ends the sampling loop
    pytest.param(0.8, 6, marks=pytest.mark.xfail(strict=True, reason=(
        "1.13 times USAC_MAGSAC's error: the MSAC optimum at t itself (1.06-1.16 over "
        "twelve engine seeds), not a search failure; see the docstring"))),
])
def test_fundamental_real_matches_90_percent(motorcycle, ratio_max, seed):
    """At 90% real outliers porient's F is within 5% of USAC_MAGSAC's true-match Sampson
    RMS. The best of the sampling loop often lies in a neighbouring basin of the MSAC cost,
    which a polish of it does not leave; the repeated rounds of the final local optimisation
    reach the lower one (these two thinnings: 1.06 and 3.4 times USAC_MAGSAC's error with a
    single round of eight inner samples). Over thirty thinnings each (tools/robust-real.py),
    59 of 60 cases are within 5% (54 before the refit of runners-up in robust.c, rescue;
    57 before the final LO of a dethroned best, robust.c final_lo, raw seed 2: 1.28 → 0.98,
    and the first run's F kept after a many-to-one rerun, model_f.c poi_f_run, raw seed 5:
    1.17 → 0.98), and USAC_MAGSAC is more than 5% worse than porient on 29 of the 60.
    Ratio-tested seed 6 is not (1.13, xfail): 111 inliers of which 19 true, and the MSAC
    cost at t prefers porient's F (90.3 against 92.0 for USAC_MAGSAC's) over every engine
    seed; the cost averaged over thresholds in (0, t] prefers USAC_MAGSAC's, and scoring the
    final LO by it reaches 1.07. No bound against the exact F here: with 19 true matches
    both estimators are up to 1.3 times its error, and USAC_MAGSAC 3.5 times on some
    thinnings."""
    x1, x2, true = motorcycle_case(motorcycle, ratio_max, 0.9, seed)
    assert abs((~true).mean() - 0.9) < 0.01
    F, info = porient.ransac_fundamental(x1, x2, threshold=1.0)
    assert info["stop_reason"] == "confidence" and info["confidence"] >= 0.999
    err = rms(F, x1[true], x2[true])
    assert err <= 1.05 * rms(magsac(x1, x2), x1[true], x2[true])
    assert info["inliers"][true].mean() >= 0.9  # one of 19 beyond the threshold at most


# ---- synthetic scenes with uniform and structured outliers ----

K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])


def camera(C):
    C = np.asarray(C, dtype=float)
    z = np.array([0.0, 0, 12]) - C
    z /= np.linalg.norm(z)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    R = np.vstack([x, np.cross(z, x), z])
    return K @ R @ np.hstack([np.eye(3), -C[:, None]])


def project(P, X):
    x = (P @ np.hstack([X, np.ones((len(X), 1))]).T).T
    return x[:, :2] / x[:, 2:]


def structured_scene(rng, n, outliers, kind, sigma=0.5):
    """n matches, the first n_in true (0.5 px noise), then the outliers: a structured part
    of `kind` (at most 60% of n_in for the kinds consistent with one other geometry, so the
    true motion stays the largest consensus) and uniform ones for the rest."""
    n_in = int(round((1 - outliers) * n))
    n_out = n - n_in
    P1, P2 = camera([-2, 0, 0]), camera([2, 0.5, 0.3])
    X = rng.uniform([-4, -3, 9], [4, 3, 15], size=(n_in, 3))
    x1 = project(P1, X) + sigma * rng.standard_normal((n_in, 2))
    x2 = project(P2, X) + sigma * rng.standard_normal((n_in, 2))
    lo1, hi1, lo2, hi2 = x1.min(0), x1.max(0), x2.min(0), x2.max(0)
    n_s = min(n_out, int(0.6 * n_in)) if kind in ("repeated", "motion", "plane") else n_out
    if kind == "uniform":
        s1, s2 = rng.uniform(lo1, hi1, (n_s, 2)), rng.uniform(lo2, hi2, (n_s, 2))
    elif kind == "manytoone":  # raw nearest neighbours: many points to a few in image 2
        hubs = rng.uniform(lo2, hi2, (n_s // 4, 2))
        s1, s2 = rng.uniform(lo1, hi1, (n_s, 2)), hubs[rng.integers(0, len(hubs), n_s)]
    elif kind == "repeated":  # repeated texture: a true point matched to a shifted copy
        shifts = np.array([[25.0, 18], [-30, 12], [15, -22]])
        j = rng.integers(0, n_in, n_s)
        s1, s2 = x1[j], x2[j] + shifts[rng.integers(0, 3, n_s)]
    elif kind == "nearline":  # 3D points displaced by up to 1.5 m: near the epipolar line
        Xo = rng.uniform([-4, -3, 9], [4, 3, 15], size=(n_s, 3))
        s1, s2 = project(P1, Xo), project(P2, Xo + rng.uniform(-1.5, 1.5, (n_s, 3)))
    elif kind == "motion":  # a cluster under a second motion (a moving object)
        Xo = rng.uniform([-1.5, -1, 10], [1.5, 1, 12], size=(n_s, 3))
        s1, s2 = project(P1, Xo), project(camera([1.2, -0.8, 0.8]), Xo)
        s1 = s1 + sigma * rng.standard_normal(s1.shape)
        s2 = s2 + sigma * rng.standard_normal(s2.shape)
    else:  # "plane": a planar cluster under another motion (a homography's consensus)
        Xo = np.c_[rng.uniform(-3, 3, (n_s, 2)), np.full(n_s, 11.0)]
        s1, s2 = project(P1, Xo), project(camera([0.5, 1.5, -0.5]), Xo)
        s1 = s1 + sigma * rng.standard_normal(s1.shape)
        s2 = s2 + sigma * rng.standard_normal(s2.shape)
    u = n_out - n_s
    x1 = np.vstack([x1, s1, rng.uniform(lo1, hi1, (u, 2))])
    x2 = np.vstack([x2, s2, rng.uniform(lo2, hi2, (u, 2))])
    F_true = porient.fundamental_from_projections(P1, P2)
    return x1, x2, n_in, F_true


@pytest.mark.parametrize("kind", ["uniform", "repeated", "nearline", "motion", "plane"])
@pytest.mark.parametrize("outliers", [0.5, 0.7, 0.8])
def test_fundamental_structured_outliers_vs_magsac(kind, outliers):
    """Structured outliers at 50%, 70% and 80%: porient's true-inlier Sampson RMS is within 5% of
    USAC_MAGSAC's and within 10% of that of the fit to the true matches alone."""
    seeds = {"uniform": 1, "repeated": 2, "nearline": 3, "motion": 4, "plane": 5}
    rng = np.random.default_rng(100 * seeds[kind] + int(100 * outliers))
    x1, x2, n_in, _ = structured_scene(rng, 400, outliers, kind)
    F, info = porient.ransac_fundamental(x1, x2, threshold=1.0)
    assert info["stop_reason"] == "confidence"
    Fall, _ = porient.ransac_fundamental(x1[:n_in], x2[:n_in], threshold=1.0)
    err = rms(F, x1[:n_in], x2[:n_in])
    assert err <= 1.05 * rms(magsac(x1, x2), x1[:n_in], x2[:n_in])
    assert err <= 1.1 * rms(Fall, x1[:n_in], x2[:n_in])


def test_fundamental_many_to_one_half():
    """Many-to-one matches (a quarter as many points in image 2 as outliers, as raw nearest
    neighbours give) at 50%: the true F, as USAC_MAGSAC."""
    rng = np.random.default_rng(77)
    x1, x2, n_in, _ = structured_scene(rng, 400, 0.5, "manytoone")
    F, info = porient.ransac_fundamental(x1, x2, threshold=1.0)
    Fall, _ = porient.ransac_fundamental(x1[:n_in], x2[:n_in], threshold=1.0)
    err = rms(F, x1[:n_in], x2[:n_in])
    assert err <= 1.05 * rms(magsac(x1, x2), x1[:n_in], x2[:n_in])
    assert err <= 1.1 * rms(Fall, x1[:n_in], x2[:n_in])


def test_fundamental_plane_runner_up_80_percent():
    """80% outliers with a planar cluster under a second motion (48 points, 80 true): the
    false consensus of the plane (65 inliers, 45 on the plane) is found first and, locally
    optimised, has a lower MSAC cost than any minimal model from the true matches (34 to 66
    of the 80 inliers at σ = t/2). Without the refit of such runners-up the run ended at
    the cap with 25 times the true-inlier fit's error; now the true F, on a confirmed
    bound, as USAC_MAGSAC finds it."""
    rng = np.random.default_rng(1003)
    x1, x2, n_in, _ = structured_scene(rng, 400, 0.8, "plane")
    F, info = porient.ransac_fundamental(x1, x2, threshold=1.0)
    assert info["stop_reason"] == "confidence" and info["confidence"] >= 0.999
    Fall, _ = porient.ransac_fundamental(x1[:n_in], x2[:n_in], threshold=1.0)
    err = rms(F, x1[:n_in], x2[:n_in])
    assert err <= 1.1 * rms(Fall, x1[:n_in], x2[:n_in])
    assert err <= 1.05 * rms(magsac(x1, x2), x1[:n_in], x2[:n_in])
    assert info["inliers"][:n_in].mean() >= 0.9 and info["inliers"][n_in:].sum() <= 10


def test_fundamental_80_percent_default_cap():
    """80% uniform outliers with the default options: the automatic cap (sized by the
    confidence, 1.6·10⁶ samples for F) lets the adaptive bound end the run at the requested
    confidence with the right F; the former fixed cap of 10⁴ stops below it and says so."""
    rng = np.random.default_rng(8)
    x1, x2, n_in, _ = structured_scene(rng, 300, 0.8, "uniform")
    F, info = porient.ransac_fundamental(x1, x2)
    assert info["stop_reason"] == "confidence" and info["confidence"] >= 0.999
    assert info["cap"] == 1618995  # 3 log(0.001) / log(1 − 0.2⁷) = 1618994.8
    Fall, _ = porient.ransac_fundamental(x1[:n_in], x2[:n_in])
    assert rms(F, x1[:n_in], x2[:n_in]) <= 1.1 * rms(Fall, x1[:n_in], x2[:n_in])
    assert info["inliers"][:n_in].mean() >= 0.9
    F4, i4 = porient.ransac_fundamental(x1, x2, max_iterations=10000)
    assert i4["stop_reason"] == "max_iterations" and i4["iterations"] == 10000
    assert i4["cap"] == 10000 and i4["confidence"] < 0.5
