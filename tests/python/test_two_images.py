"""Binding tests for EN §5.1–5.2 (x1ᵀ F x2 = 0; OpenCV's F is the transpose)."""

import os

import numpy as np
import pytest

import porient

cv2 = pytest.importorskip("cv2")

DATA = os.environ.get("PORIENT_TEST_DATA",
                      os.path.join(os.path.dirname(__file__), "..", "data"))


def rot(rng):
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def look_at(C, target, rng):
    z = target - C
    z /= np.linalg.norm(z)
    x = np.cross([0.0, 0.0, 1.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.vstack([x, y, z])
    a = rng.uniform(-0.2, 0.2)
    Rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    return Rz @ R


def scene(seed, n=100, sigma=0.0, f=(900.0, 1100.0)):
    rng = np.random.default_rng(seed)
    K = [np.array([[fi, 0, 320 + rng.uniform(-20, 20)], [0, fi, 240 + rng.uniform(-20, 20)],
                   [0, 0, 1]]) for fi in f]
    a = rng.uniform(0, 2 * np.pi)
    C = [np.array([6 * np.cos(a), 6 * np.sin(a), 0.5]),
         np.array([6 * np.cos(a + 0.6), 6 * np.sin(a + 0.6), -0.3])]
    R = [look_at(C[0], np.array([0.2, 0, 0]), rng), look_at(C[1], np.array([0, 0.2, 0]), rng)]
    P = [K[i] @ R[i] @ np.hstack([np.eye(3), -C[i][:, None]]) for i in range(2)]
    X = np.hstack([rng.uniform(-1, 1, (n, 3)), np.ones((n, 1))])
    x = []
    for Pi in P:
        u = X @ Pi.T
        x.append(u[:, :2] / u[:, 2:] + sigma * rng.normal(size=(n, 2)))
    return K, R, C, P, x[0], x[1]


def hz_F(P1, P2):
    """Hartley & Zisserman's F = [e2]x P2 P1⁺ (x2ᵀ F x1 = 0)."""
    C1 = np.linalg.svd(P1)[2][-1]
    e2 = P2 @ C1
    S = np.array([[0, -e2[2], e2[1]], [e2[2], 0, -e2[0]], [-e2[1], e2[0], 0]])
    return S @ P2 @ np.linalg.pinv(P1)


def same_up_to_scale(A, B, tol):
    a, b = np.ravel(A) / np.linalg.norm(A), np.ravel(B) / np.linalg.norm(B)
    return min(np.linalg.norm(a - b), np.linalg.norm(a + b)) < tol


def f32(x):
    """The points rounded to float32, which OpenCV converts them to: both estimators then
    see exactly the same input."""
    return np.asarray(x, dtype=np.float32).astype(np.float64)


def sampson_rms(F, x1, x2):
    return np.sqrt(np.mean(porient.sampson_distance(F, x1, x2) ** 2))


def test_fundamental_from_projections_and_orientation():
    K, R, C, P, x1, x2 = scene(1)
    F = porient.fundamental_from_projections(P[0], P[1])
    assert same_up_to_scale(F, hz_F(P[0], P[1]).T, 1e-10)
    G = porient.fundamental_from_orientation(K[0], R[0], K[1], R[1], C[1] - C[0])
    assert same_up_to_scale(F, G, 1e-12)
    assert np.max(porient.symmetric_epipolar_distance(F, x1, x2)) < 1e-8
    with pytest.raises(porient.DegenerateError):
        porient.fundamental_from_projections(P[0], P[0])
    with pytest.raises(porient.NonFiniteError):
        porient.fundamental_from_projections(P[0], np.full((3, 4), np.nan))
    with pytest.raises(porient.InvalidArgumentError):
        porient.fundamental_from_projections(P[0], np.ones(11))
    with pytest.raises(porient.DegenerateError):
        porient.fundamental_from_orientation(K[0], R[0], K[1], R[1], [0, 0, 0])


def test_epipoles_lines_cameras():
    K, R, C, P, x1, x2 = scene(2, n=20)
    F = porient.fundamental_from_projections(P[0], P[1])
    e1, e2 = porient.epipoles_from_fundamental(F)
    np.testing.assert_allclose(e1 @ F, 0, atol=1e-12)
    np.testing.assert_allclose(F @ e2, 0, atol=1e-12)
    p1, p2 = porient.epipoles_from_projections(P[0], P[1])
    assert same_up_to_scale(p1, P[0] @ np.append(C[1], 1), 1e-12)
    assert same_up_to_scale(p2, P[1] @ np.append(C[0], 1), 1e-12)
    assert same_up_to_scale(e1, p1, 1e-9) and same_up_to_scale(e2, p2, 1e-9)
    l1 = porient.epipolar_line1(F, x2)
    l2 = porient.epipolar_line2(F, x1)
    # OpenCV: lines in image 2 of points of image 1 with F_cv = Fᵀ
    lcv = cv2.computeCorrespondEpilines(x1.reshape(-1, 1, 2), 1, F.T).reshape(-1, 3)
    for a, b in zip(l2, lcv):
        assert same_up_to_scale(a, b, 1e-5)  # OpenCV works in float32
    h1 = np.hstack([x1, np.ones((20, 1))])
    h2 = np.hstack([x2, np.ones((20, 1))])
    assert np.max(np.abs(np.sum(l1 * h1, 1)) / np.linalg.norm(l1[:, :2], axis=1)) < 1e-8
    assert np.max(np.abs(np.sum(l2 * h2, 1)) / np.linalg.norm(l2[:, :2], axis=1)) < 1e-8
    Q1, Q2 = porient.cameras_from_fundamental(F)
    np.testing.assert_array_equal(Q1, np.hstack([np.eye(3), np.zeros((3, 1))]))
    assert same_up_to_scale(porient.fundamental_from_projections(Q1, Q2), F, 1e-10)
    with pytest.raises(porient.DegenerateError):
        porient.epipoles_from_fundamental(np.diag([1.0, 0, 0]))
    with pytest.raises(porient.DegenerateError):
        porient.cameras_from_fundamental(np.zeros((3, 3)))


def test_distances_against_opencv():
    K, R, C, P, x1, x2 = scene(3, n=50, sigma=1.0)
    F = porient.fundamental_from_projections(P[0], P[1])
    d = porient.sampson_distance(F, x1, x2)
    h1 = np.hstack([x1, np.ones((50, 1))])
    h2 = np.hstack([x2, np.ones((50, 1))])
    dcv = np.array([cv2.sampsonDistance(a.reshape(3, 1), b.reshape(3, 1), F.T)
                    for a, b in zip(h1, h2)])
    np.testing.assert_allclose(d ** 2, dcv, rtol=1e-9)
    # symmetric distance: the two point-line distances computed here
    l1, l2 = h2 @ F.T, h1 @ F
    d1 = np.abs(np.sum(l1 * h1, 1)) / np.linalg.norm(l1[:, :2], axis=1)
    d2 = np.abs(np.sum(l2 * h2, 1)) / np.linalg.norm(l2[:, :2], axis=1)
    np.testing.assert_allclose(porient.symmetric_epipolar_distance(F, x1, x2),
                               np.hypot(d1, d2), rtol=1e-10)
    with pytest.raises(porient.DegenerateError):
        porient.sampson_distance(F, [[1, 2, 0]], [[3, 4, 1]])
    with pytest.raises(porient.NonFiniteError):
        porient.symmetric_epipolar_distance(F, [[np.inf, 2]], [[3, 4]])


def test_8pt_exact_and_bad_input():
    K, R, C, P, x1, x2 = scene(4, n=8)
    F = porient.fundamental_8pt(x1, x2)
    assert same_up_to_scale(F, hz_F(P[0], P[1]).T, 1e-9)
    with pytest.raises(porient.TooFewError):
        porient.fundamental_8pt(x1[:7], x2[:7])
    with pytest.raises(porient.InvalidArgumentError):
        porient.fundamental_8pt(x1, x2[:7])
    bad = x1.copy()
    bad[3, 0] = np.nan
    with pytest.raises(porient.NonFiniteError):
        porient.fundamental_8pt(bad, x2)
    with pytest.raises(porient.DegenerateError):
        porient.fundamental_8pt(np.tile(x1[:4], (3, 1)), np.tile(x2[:4], (3, 1)))


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("n", [8, 20, 200])
def test_8pt_noisy_no_worse_than_opencv(seed, n):
    K, R, C, P, x1, x2 = scene(10 + seed, n=n, sigma=1.0)
    x1, x2 = f32(x1), f32(x2)
    F = porient.fundamental_8pt(x1, x2)
    Fcv, _ = cv2.findFundamentalMat(x1, x2, cv2.FM_8POINT)
    ours, theirs = sampson_rms(F, x1, x2), sampson_rms(Fcv.T, x1, x2)
    # the same conditioned linear estimate (measured: equal to ~1e-12 relative)
    assert ours <= theirs * (1 + 1e-9)


def test_7pt_against_opencv():
    K, R, C, P, x1, x2 = scene(5, n=7)
    Fs = porient.fundamental_7pt(x1, x2)
    assert len(Fs) in (1, 3)
    Ftrue = hz_F(P[0], P[1]).T
    assert sum(same_up_to_scale(F, Ftrue, 1e-8) for F in Fs) == 1
    for F in Fs:
        assert np.max(porient.symmetric_epipolar_distance(F, x1, x2)) < 1e-6
    Fcv, _ = cv2.findFundamentalMat(x1, x2, cv2.FM_7POINT)
    cvs = [Fcv[3 * k:3 * k + 3].T for k in range(Fcv.shape[0] // 3)]
    assert len(cvs) == len(Fs)
    for G in cvs:  # every OpenCV root is one of ours
        assert any(same_up_to_scale(F, G, 1e-5) for F in Fs)
    with pytest.raises(porient.InvalidArgumentError):
        porient.fundamental_7pt(x1[:6], x2[:6])
    with pytest.raises(porient.DegenerateError):
        porient.fundamental_7pt(np.vstack([x1[:6], x1[:1]]), np.vstack([x2[:6], x2[:1]]))


def test_focal_lengths():
    K, R, C, P, x1, x2 = scene(6, f=(850.0, 1250.0))
    F = porient.fundamental_from_projections(P[0], P[1])
    f1, f2 = porient.focal_lengths_from_fundamental(F, K[0][:2, 2], K[1][:2, 2])
    assert abs(f1 / 850 - 1) < 1e-6 and abs(f2 / 1250 - 1) < 1e-6
    with pytest.raises(porient.NonFiniteError):
        porient.focal_lengths_from_fundamental(F, [np.nan, 0], [0, 0])


def load_vgg(name, prefix):
    base = os.path.join(DATA, "vgg", name)
    nv = np.genfromtxt(os.path.join(base, "2D", prefix + "nview-corners"), dtype=str)
    idx = np.where(nv == "*", "-1", nv).astype(int)
    P, X = [], []
    for v in range(idx.shape[1]):
        P.append(np.loadtxt(os.path.join(base, "3D", f"{prefix}{v:03d}.P")))
        X.append(np.loadtxt(os.path.join(base, "2D", f"{prefix}{v:03d}.corners")))
    return P, X, idx


@pytest.mark.parametrize("name,prefix", [("model_house", "house."), ("corridor", "bt.")])
def test_real_data_pairs(name, prefix):
    P, X, idx = load_vgg(name, prefix)
    ratios = []
    for i in range(len(P) - 1):
        for j in range(i + 1, min(i + 3, len(P))):
            m = (idx[:, i] >= 0) & (idx[:, j] >= 0)
            if m.sum() < 30:
                continue
            x1, x2 = f32(X[i][idx[m, i]]), f32(X[j][idx[m, j]])
            F = porient.fundamental_8pt(x1, x2)
            Fcv, _ = cv2.findFundamentalMat(x1, x2, cv2.FM_8POINT)
            Fp = porient.fundamental_from_projections(P[i], P[j])
            ours, theirs, given = (sampson_rms(G, x1, x2) for G in (F, Fcv.T, Fp))
            assert ours <= theirs * (1 + 1e-9), (i, j, ours, theirs)
            # close to the F of the given cameras (a bundle adjustment over all views, not a
            # per-pair optimum): measured ratios 0.94–1.12 (the largest for house 5–7 with
            # 43 points), mean ≈ 1.01
            assert 0.85 * given < ours < 1.15 * given, (i, j, ours, given)
            ratios.append(ours / given)
    assert np.mean(ratios) < 1.04


def conditioned_8pt_rows(x1, x2):
    """Mean-distance conditioning T1, T2 and the conditioned 8-point design A (n×9)."""
    def cond(x):
        c = x.mean(0)
        s = np.sqrt(2) / np.mean(np.linalg.norm(x - c, axis=1))
        return np.array([[s, 0, -s * c[0]], [0, s, -s * c[1]], [0, 0, 1]])
    T1, T2 = cond(x1), cond(x2)
    a = np.hstack([x1, np.ones((len(x1), 1))]) @ T1.T
    b = np.hstack([x2, np.ones((len(x2), 1))]) @ T2.T
    return T1, T2, np.einsum("ni,nj->nij", a, b).reshape(-1, 9)


def rank2_unconditioned(f, T1, T2):
    """The nearest rank-2 matrix of the conditioned vector f, unconditioned, unit norm."""
    U, s, Vt = np.linalg.svd(f.reshape(3, 3))
    F = T1.T @ (U @ np.diag([s[0], s[1], 0]) @ Vt) @ T2
    return F / np.linalg.norm(F)


def numpy_8pt(x1, x2):
    """The same algorithm with LAPACK (numpy): mean-distance conditioning, eigh of AᵀA,
    rank 2 by SVD — the reference for the library's own 9×9 and 3×3 kernels."""
    T1, T2, A = conditioned_8pt_rows(x1, x2)
    return rank2_unconditioned(np.linalg.eigh(A.T @ A)[1][:, 0], T1, T2)


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("n", [8, 50, 5000])
def test_8pt_kernels_match_lapack(seed, n):
    K, R, C, P, x1, x2 = scene(40 + seed, n=n, sigma=0.5)
    assert same_up_to_scale(porient.fundamental_8pt(x1, x2), numpy_8pt(x1, x2), 1e-9)


def svd_8pt(x1, x2):
    """numpy_8pt with the SVD of A itself instead of eigh of AᵀA (issue 12 §2)."""
    T1, T2, A = conditioned_8pt_rows(x1, x2)
    return rank2_unconditioned(np.linalg.svd(A)[2][-1], T1, T2)


def far_correspondence(x1, x2, F, far, which, angle):
    """The last correspondence replaced by an exact one `far` times the mean distance from
    the centroid in image 1 (which & 1), image 2 (which & 2) or both; x1ᵀ F x2 = 0."""
    x1, x2 = x1.copy(), x2.copy()
    c1, c2 = x1.mean(0), x2.mean(0)
    d1 = np.mean(np.linalg.norm(x1 - c1, axis=1))
    d2 = np.mean(np.linalg.norm(x2 - c2, axis=1))
    x1[-1] = c1 + (far if which & 1 else 0.3) * d1 * np.array([np.cos(angle), np.sin(angle)])
    l2 = F.T @ np.r_[x1[-1], 1.0]
    n = l2[:2] / np.hypot(l2[0], l2[1])
    x2[-1] = c2 - (l2[:2] @ c2 + l2[2]) / np.hypot(l2[0], l2[1]) * n
    if which & 2:
        x2[-1] += far * d2 * np.array([-n[1], n[0]])
    return x1, x2


@pytest.mark.parametrize("which", [1, 2, 3])
@pytest.mark.parametrize("far", [10.0, 1e2, 1e3, 1e4])
def test_8pt_one_far_correspondence(which, far):
    """Issue 12 §2: exact data, one correspondence far from the others (in image 1, 2 or
    both). The normal equations squared the condition number: Sampson RMS up to 10⁷ times
    the SVD's and PO_EDEGENERATE far in both images; now ≤ 10 times (+ rounding)."""
    for seed in range(8):
        K, R, C, P, x1, x2 = scene(70 + seed, n=20)
        x1, x2 = far_correspondence(x1, x2, hz_F(P[0], P[1]).T, far, which, 0.7 * seed)
        F = porient.fundamental_8pt(x1, x2)
        # the floor: rounding, 1e-11 px, and ε of the far point's coordinates
        floor = 1e-11 + 1e-15 * max(np.abs(x1).max(), np.abs(x2).max())
        assert sampson_rms(F, x1, x2) <= 10 * sampson_rms(svd_8pt(x1, x2), x1, x2) + floor
        E = porient.essential_8pt(x1, x2)  # the same 8-point (E then projected)
        assert np.isfinite(E).all()


def test_epipolar_lines_batch_shapes_epipole_and_bad_rows():
    """epipolar_line1/2 in one call of po_epipolar_lines1/2: every input shape gives the
    products F x / Fᵀ x written out here; a point on the epipole gets a vanishing line, no
    error; the caller's arrays are not written; a NaN row is named."""
    rng = np.random.default_rng(16)
    F = rng.standard_normal((3, 3))
    u, s, vt = np.linalg.svd(F)
    F = u @ np.diag([s[0], s[1], 0.0]) @ vt  # rank 2: e1 = u[:, 2], e2 = vt[2]
    x = rng.uniform(-500, 500, (7, 2))
    xh = np.hstack([x, np.ones((7, 1))])
    keep = xh.copy()
    for arg in (x, xh, x.reshape(-1, 1, 2), x.tolist(), x.astype(np.float32), xh[0]):
        h = np.asarray(arg, dtype=np.float64).reshape(-1, np.shape(arg)[-1])
        h = h if h.shape[1] == 3 else np.hstack([h, np.ones((len(h), 1))])
        np.testing.assert_allclose(porient.epipolar_line1(F, arg), h @ F.T, rtol=1e-12,
                                   atol=1e-9)
        np.testing.assert_allclose(porient.epipolar_line2(F.T.copy().T, arg), h @ F,
                                   rtol=1e-12, atol=1e-9)  # F not C-contiguous
    assert np.array_equal(xh, keep)
    assert porient.epipolar_line1(F, np.empty((0, 2))).shape == (0, 3)
    on = np.vstack([xh, 4.0 * vt[2]])
    l1 = porient.epipolar_line1(F, on)
    assert np.linalg.norm(l1[-1]) < 1e-12 * np.linalg.norm(F) * 4.0
    l2 = porient.epipolar_line2(F, np.vstack([xh, -3.0 * u[:, 2]]))
    assert np.linalg.norm(l2[-1]) < 1e-12 * np.linalg.norm(F) * 3.0
    bad = x.copy()
    bad[3, 1] = np.nan
    with pytest.raises(porient.NonFiniteError, match=r"epipolar_line2: x1: row 3"):
        porient.epipolar_line2(F, bad)
    with pytest.raises(porient.InvalidArgumentError, match=r"F must have shape \(3,3\)"):
        porient.epipolar_line1(F[:2], x)


def test_epipolar_line_of_one_point():
    """A single point (shape (2,) or (3,)) goes through po_epipolar_line1/2 and gives the same
    (1, 3) line as the batch of one row; a NaN is named."""
    F = np.array([[1e-6, -3e-4, 0.02], [2e-4, 5e-6, -0.3], [-0.01, 0.25, 1.0]])
    for x in ([120.0, 45.5], [240.0, 91.0, 2.0]):
        h = np.append(x, 1.0) if len(x) == 2 else np.asarray(x)
        for f, want in ((porient.epipolar_line1, F @ h), (porient.epipolar_line2, F.T @ h)):
            one = f(F, x)
            assert one.shape == (1, 3)
            np.testing.assert_allclose(one[0], want, rtol=1e-13, atol=1e-15)
            np.testing.assert_array_equal(one, f(F, np.atleast_2d(x)))
    with pytest.raises(porient.NonFiniteError):
        porient.epipolar_line1(F, [np.nan, 1.0])



def test_epipolar_lines_euclidean_rows_bit_for_bit():
    """Euclidean (n,2) rows go as they are to po_epipolar_lines1/2_dim (dim = 2): the lines
    equal bit for bit those of the homogenised (n,3) rows, for a C-contiguous array, a strided
    view (xh[:, :2]) and a Fortran-ordered copy; the caller's array is not written."""
    rng = np.random.default_rng(1616)
    F = rng.standard_normal((3, 3))
    x = rng.uniform(-800, 800, (25, 2))
    xh = np.hstack([x, np.ones((25, 1))])
    keep = x.copy()
    for f in (porient.epipolar_line1, porient.epipolar_line2):
        want = f(F, xh)
        for arg in (x, xh[:, :2], np.asfortranarray(x)):
            np.testing.assert_array_equal(f(F, arg), want)
    assert np.array_equal(x, keep)
    bad = x.copy()
    bad[11, 0] = np.inf
    with pytest.raises(porient.NonFiniteError, match=r"epipolar_line1: x2: row 11"):
        porient.epipolar_line1(F, bad)
