"""porient.opencv against cv2 itself on the same data (issue 16): the conversions of F, E
and poses, find_fundamental against cv2.findFundamentalMat's conventions, recover_pose
against cv2.recoverPose (R, t and the mask, value for value)."""

import numpy as np
import pytest

import porient
from porient import opencv as pcv

cv2 = pytest.importorskip("cv2")

K = np.array([[800.0, 0, 320], [0, 790, 240], [0, 0, 1]])


def scene(seed, n=60, mismatches=0, noise=0.0):
    rng = np.random.default_rng(seed)
    R = porient.rotation_from_opk(0.05, -0.2, 0.1)
    T = np.array([1.0, 0.1, 0.05])
    T /= np.linalg.norm(T)
    X = rng.uniform([-2, -2, 4], [2, 2, 8], (n, 3))  # depths 4-8 base lengths: all < 50
    x1 = (X @ K.T)
    x1 = x1[:, :2] / x1[:, 2:]
    Y = (X - T) @ R.T
    x2 = Y @ K.T
    x2 = x2[:, :2] / x2[:, 2:]
    x1 += rng.normal(0, noise, x1.shape)
    x2 += rng.normal(0, noise, x2.shape)
    if mismatches:  # some matches swapped: a few triangulate behind a camera
        idx = rng.choice(n, mismatches, replace=False)
        x2[idx] = x2[np.roll(idx, 1)]
    return R, T, x1, x2


def test_conversions_round_trip_and_meaning():
    R, T, x1, x2 = scene(1)
    F = porient.fundamental_from_orientation(K, np.eye(3), K, R, T)
    Fcv = pcv.fundamental_to_cv(F)
    h1, h2 = np.c_[x1, np.ones(len(x1))], np.c_[x2, np.ones(len(x2))]
    assert np.abs(np.einsum("ij,jk,ik->i", h2, Fcv, h1)).max() < 1e-9  # x2ᵀ F_cv x1 = 0
    assert np.array_equal(pcv.fundamental_from_cv(Fcv), F)
    E = porient.essential_from_orientation(R, T)
    Rc, t = pcv.pose_to_cv(R, T)
    assert np.allclose(pcv.essential_to_cv(E), _skew(t.ravel()) @ Rc, atol=1e-12)  # [t]x R
    R2, T2 = pcv.pose_from_cv(Rc, t)
    assert np.allclose(R2, R) and np.allclose(T2, T, atol=1e-15)
    X0 = np.array([0.3, -1.0, 2.0])
    rvec, tvec = pcv.rvec_tvec_from_pose(R, X0)
    Rcv, _ = cv2.Rodrigues(rvec)
    assert np.allclose(Rcv, R, atol=1e-12) and rvec.shape == tvec.shape == (3, 1)
    Rb, X0b = pcv.pose_from_rvec_tvec(rvec, tvec)
    assert np.allclose(Rb, R, atol=1e-12) and np.allclose(X0b, X0, atol=1e-12)
    P = porient.compose_krx(K, R, X0)
    x, _ = cv2.projectPoints(np.array([[0.5, 0.2, 7.0]]), rvec, tvec, K, None)
    xp = P @ [0.5, 0.2, 7.0, 1]
    assert np.allclose(x.ravel(), xp[:2] / xp[2], atol=1e-9)


def _skew(t):
    return np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])


def test_find_fundamental_is_shaped_like_cv2():
    R, T, x1, x2 = scene(2, n=200, mismatches=40, noise=0.3)
    a, b = x1.reshape(-1, 1, 2).astype(np.float32), x2.reshape(-1, 1, 2).astype(np.float32)
    Fp, mask = pcv.find_fundamental(a, b, threshold=1.0, confidence=0.999)
    Fc, mc = cv2.findFundamentalMat(a, b, cv2.FM_RANSAC, 1.0, 0.999)
    assert Fp.shape == Fc.shape == (3, 3)
    assert mask.shape == mc.shape == (200, 1) and mask.dtype == mc.dtype == np.uint8
    assert set(np.unique(mask)) <= {0, 1}
    # both F_cv in OpenCV's orientation: x2ᵀ F x1 small on the true matches of both masks
    good = (mask.ravel() == 1) & (mc.ravel() == 1)
    assert good.sum() > 120
    h1, h2 = np.c_[x1, np.ones(200)][good], np.c_[x2, np.ones(200)][good]
    for F in (Fp, Fc / np.linalg.norm(Fc)):
        d = porient.sampson_distance(pcv.fundamental_from_cv(F), h1, h2)
        assert np.median(d) < 0.5
    assert np.isclose(np.linalg.norm(Fp), 1.0)


@pytest.mark.parametrize("seed,mismatches", [(3, 0), (4, 6), (5, 10)])
def test_recover_pose_equals_cv2(seed, mismatches):
    R, T, x1, x2 = scene(seed, mismatches=mismatches, noise=0.2)
    E = porient.essential_from_orientation(R, T)
    Ecv = pcv.essential_to_cv(E)
    Rp, tp, mp = pcv.recover_pose(Ecv, x1, x2, K)
    n, Rc, tc, mc = cv2.recoverPose(Ecv, x1, x2, K)
    assert Rp.shape == (3, 3) and tp.shape == tc.shape == (3, 1)
    assert np.allclose(Rp, Rc, atol=1e-9) and np.allclose(tp, tc, atol=1e-9)
    assert mp.shape == mc.shape and mp.dtype == mc.dtype
    assert np.array_equal(mp, mc), (np.flatnonzero(mp != mc), n)
    assert np.allclose(Rp, R, atol=1e-12) and np.allclose(tp.ravel(), -R @ T, atol=1e-12)


def test_recover_pose_bad_input():
    R, T, x1, x2 = scene(6)
    Ecv = pcv.essential_to_cv(porient.essential_from_orientation(R, T))
    with pytest.raises(porient.InvalidArgumentError, match=r"K must have shape \(3,3\)"):
        pcv.recover_pose(Ecv, x1, x2, K.ravel())
    with pytest.raises(ValueError, match="same number"):
        pcv.recover_pose(Ecv, x1, x2[:-1], K)
    with pytest.raises(ValueError, match="distance_threshold"):
        pcv.recover_pose(Ecv, x1, x2, K, distance_threshold=0)
