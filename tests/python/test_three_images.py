"""Binding tests for EN §6, the trifocal tensor: values checked against independent numpy
code (Hartley & Zisserman's determinant form, a numpy linear estimate) and OpenCV's F."""

import numpy as np
import pytest

import porient

rng = np.random.default_rng(11)


def look_at(C, target, f=800.0):
    z = target - C
    z = z / np.linalg.norm(z)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    K = np.array([[f, 0.0, 320.0], [0.0, 1.02 * f, 240.0], [0.0, 0.0, 1.0]])
    return K @ np.vstack([x, y, z]) @ np.hstack([np.eye(3), -C[:, None]])


def scene(collinear=False):
    if collinear:
        d = np.array([1.0, 0.1, 0.3])
        Cs = [-1.0 * d, 0.4 * d, 1.3 * d]
    else:
        Cs = [rng.uniform(-2, 2, 3) for _ in range(3)]
    return [look_at(C, np.array([0.0, 0.0, 10.0]) + rng.uniform(-0.5, 0.5, 3)) for C in Cs]


def points(n):
    return np.hstack([rng.uniform(-3, 3, (n, 2)), rng.uniform(8, 12, (n, 1)), np.ones((n, 1))])


def project(P, X):
    x = X @ P.T
    return x / x[:, 2:]


def hz_tensor(P1, P2, P3):
    """H&Z (17.12): T_i^{qr} = (−1)^{i+1} det[~a^i; b^q; c^r]."""
    T = np.empty((3, 3, 3))
    for i in range(3):
        rows = np.delete(P1, i, axis=0)
        for q in range(3):
            for r in range(3):
                T[i, q, r] = (-1) ** i * np.linalg.det(np.vstack([rows, P2[q], P3[r]]))
    return T


def same_up_to_scale(A, B, tol):
    a, b = np.ravel(A) / np.linalg.norm(A), np.ravel(B) / np.linalg.norm(B)
    return min(np.linalg.norm(a - b), np.linalg.norm(a + b)) <= tol


def numpy_linear(x1, x2, x3):
    """A careful numpy linear estimate: Hartley conditioning per image (RMS distance √2),
    the 4 constraints a_sᵀ(Σ x1_i T_i) b_t of each point (a_s, b_t the lines through x2, x3
    parallel to the axes), the SVD null vector, de-conditioning."""
    def cond(x):
        c = x[:, :2].mean(0)
        s = np.sqrt(2.0 * len(x) / ((x[:, :2] - c) ** 2).sum())
        return np.array([[s, 0, -s * c[0]], [0, s, -s * c[1]], [0, 0, 1.0]])
    C = [cond(x) for x in (x1, x2, x3)]
    y1, y2, y3 = [(Ck @ x.T).T for Ck, x in zip(C, (x1, x2, x3))]
    n = len(x1)
    z, o = np.zeros(n), np.ones(n)
    a = [np.stack([z, -o, y2[:, 1]], 1), np.stack([o, z, -y2[:, 0]], 1)]
    b = [np.stack([z, -o, y3[:, 1]], 1), np.stack([o, z, -y3[:, 0]], 1)]
    A = np.concatenate([np.einsum("ni,nj,nk->nijk", y1, a_s, b_t).reshape(n, 27)
                        for a_s in a for b_t in b])
    Tc = np.linalg.svd(A, full_matrices=False)[2][-1].reshape(3, 3, 3)
    C2i, C3i = np.linalg.inv(C[1]), np.linalg.inv(C[2])
    T = np.einsum("ia,ijk,bj,ck->abc", C[0], Tc, C2i, C3i)
    return T / np.linalg.norm(T)


@pytest.mark.parametrize("collinear", [False, True])
def test_from_projections_is_hz(collinear):
    P = scene(collinear)
    T = porient.trifocal_from_projections(*P)
    assert T.shape == (3, 3, 3)
    assert same_up_to_scale(T, hz_tensor(*P), 1e-12)
    # P1 = [I|0]: EN (5) with sign, T_i = r_i s4ᵀ − r4 s_iᵀ
    I34 = np.hstack([np.eye(3), np.zeros((3, 1))])
    T0 = porient.trifocal_from_projections(I34, P[1], P[2])
    E = np.stack([np.outer(P[1][:, i], P[2][:, 3]) - np.outer(P[1][:, 3], P[2][:, i])
                  for i in range(3)])
    np.testing.assert_allclose(T0, E, rtol=0, atol=1e-12 * abs(E).max())
    with pytest.raises(porient.NonFiniteError):
        porient.trifocal_from_projections(P[0], P[1] * np.nan, P[2])
    with pytest.raises(porient.InvalidArgumentError):
        porient.trifocal_from_projections(P[0], P[1][:2], P[2])


@pytest.mark.parametrize("collinear", [False, True])
def test_point_and_line_transfer(collinear):
    P = scene(collinear)
    T = porient.trifocal_from_projections(*P)
    X, Y = points(50), points(50)
    x = [project(Pk, X) for Pk in P]
    x3 = porient.trifocal_transfer(T, x[0][:, :2], x[1][:, :2])
    np.testing.assert_allclose(x3, x[2][:, :2], atol=1e-8)
    one = porient.trifocal_transfer(T, x[0][0], x[1][0])
    np.testing.assert_allclose(one, x[2][0, :2], atol=1e-8)
    y = [project(Pk, Y) for Pk in P]
    for n in range(10):
        l = [np.cross(a[n], b[n]) for a, b in zip(x, y)]
        l1 = porient.trifocal_transfer_line(T, l[1], l[2])
        assert same_up_to_scale(l1, l[0], 1e-12)
    # a line through camera 1's centre: the spec's exception
    C1 = np.linalg.svd(P[0])[2][-1]
    l = [np.cross(project(Pk, X[:1])[0], (Pk @ C1) / (Pk @ C1)[2]) for Pk in P]
    with pytest.raises(porient.DegenerateError):
        porient.trifocal_transfer_line(T, l[1], l[2])
    with pytest.raises(porient.NonFiniteError):
        porient.trifocal_transfer(T, [np.inf, 0], x[1][0])


def test_residuals():
    P = scene()
    T = porient.trifocal_from_projections(*P)
    X, Y = points(2), points(2)
    x, y = [project(Pk, X) for Pk in P], [project(Pk, Y) for Pk in P]
    l = [np.cross(a[0], b[0]) for a, b in zip(x, y)]
    r = porient.trifocal_residual_ppp(T, x[0][0], x[1][0], x[2][0])
    rbad = porient.trifocal_residual_ppp(T, x[0][0], x[1][0], x[2][0] + [2, -1, 0])
    assert r.shape == (4,) and abs(r).max() < 1e-9 * abs(rbad).max()
    rl = porient.trifocal_residual_lll(T, l[0], l[1], l[2])
    rlbad = porient.trifocal_residual_lll(T, l[0] + [0, 0, 300], l[1], l[2])
    assert abs(rl).max() < 1e-9 * abs(rlbad).max()
    assert abs(porient.trifocal_residual_pll(T, x[0][0], l[1], l[2])) < 1e-9 * abs(
        porient.trifocal_residual_pll(T, x[0][1], l[1], l[2]))
    d = porient.trifocal_residual_det_points(*P, x[0][0], x[1][0], x[2][0])
    dbad = porient.trifocal_residual_det_points(*P, x[0][0], x[1][0], x[2][0] + [2, -1, 0])
    assert abs(d).max() < 1e-9 * abs(dbad).max()
    dl = porient.trifocal_residual_det_lines(*P, *l)
    dlbad = porient.trifocal_residual_det_lines(*P, l[0] + [0, 0, 300], l[1], l[2])
    assert abs(dl).max() < 1e-9 * abs(dlbad).max()


@pytest.mark.parametrize("collinear", [False, True])
def test_linear_matches_numpy_reference(collinear):
    P = scene(collinear)
    T = porient.trifocal_from_projections(*P)
    X = points(40)
    x = [project(Pk, X) for Pk in P]
    # exact data: 7 points, and the numpy reference
    assert same_up_to_scale(porient.trifocal_linear(*[a[:7] for a in x]), T, 1e-9)
    # noisy data: porient's linear estimate from points is the numpy one
    xn = [a + np.hstack([rng.normal(0, 0.5, (40, 2)), np.zeros((40, 1))]) for a in x]
    Tp = porient.trifocal_linear(*[a[:, :2] for a in xn])
    Tn = numpy_linear(*xn)
    assert same_up_to_scale(Tp, Tn, 1e-8)
    assert abs(np.linalg.norm(Tp) - 1) < 1e-12


def test_linear_lines_and_mixed():
    P = scene()
    T = porient.trifocal_from_projections(*P)
    X, Y, Z = points(20), points(20), points(20)
    x = [project(Pk, X) for Pk in P]
    l = [np.cross(project(Pk, Y), project(Pk, Z)) for Pk in P]
    assert same_up_to_scale(porient.trifocal_linear(lines=[a[:13] for a in l]), T, 1e-9)
    assert same_up_to_scale(
        porient.trifocal_linear(*[a[:4] for a in x], lines=[a[:5] for a in l]), T, 1e-9)
    Ta = porient.trifocal_algebraic(*x, lines=l)
    assert same_up_to_scale(Ta, T, 1e-9)
    with pytest.raises(porient.TooFewError):
        porient.trifocal_linear(*[a[:6] for a in x])
    with pytest.raises(porient.TooFewError):
        porient.trifocal_linear(lines=[a[:12] for a in l])
    with pytest.raises(porient.NonFiniteError):
        porient.trifocal_linear(x[0] * np.nan, x[1], x[2])
    with pytest.raises(ValueError):
        porient.trifocal_linear(x[0], x[1][:5], x[2])


def test_algebraic_is_consistent_and_extraction():
    P = scene()
    X = points(40)
    x = [project(Pk, X) + np.hstack([rng.normal(0, 0.5, (40, 2)), np.zeros((40, 1))])
         for Pk in P]
    Ta = porient.trifocal_algebraic(*x)
    P2, P3 = porient.trifocal_projections(Ta)
    I34 = np.hstack([np.eye(3), np.zeros((3, 1))])
    assert same_up_to_scale(porient.trifocal_from_projections(I34, P2, P3), Ta, 1e-9)
    Tl = porient.trifocal_linear(*x)
    P2, P3 = porient.trifocal_projections(Tl)
    assert not same_up_to_scale(porient.trifocal_from_projections(I34, P2, P3), Tl, 1e-6)


def test_epipoles_and_fundamental_against_opencv():
    cv2 = pytest.importorskip("cv2")
    P = scene()
    T = porient.trifocal_from_projections(*P)
    C1 = np.linalg.svd(P[0])[2][-1]
    e2, e3 = porient.trifocal_epipoles(T)
    assert same_up_to_scale(e2, P[1] @ C1, 1e-10)
    assert same_up_to_scale(e3, P[2] @ C1, 1e-10)
    F12, F13 = porient.trifocal_fundamental(T)
    X = points(30)
    x = [project(Pk, X) for Pk in P]
    assert abs(np.einsum("ni,ij,nj->n", x[0], F12, x[1])).max() < 1e-8
    # OpenCV's F satisfies x2ᵀ F_cv x1 = 0: F_cv = F12ᵀ
    Fcv, _ = cv2.findFundamentalMat(x[0][:, :2], x[1][:, :2], cv2.FM_8POINT)
    assert same_up_to_scale(Fcv, F12.T, 1e-6)
    Fcv3, _ = cv2.findFundamentalMat(x[0][:, :2], x[2][:, :2], cv2.FM_8POINT)
    assert same_up_to_scale(Fcv3, F13.T, 1e-6)
    P2, P3 = porient.trifocal_projections(T)
    I34 = np.hstack([np.eye(3), np.zeros((3, 1))])
    assert same_up_to_scale(porient.trifocal_from_projections(I34, P2, P3), T, 1e-10)
    with pytest.raises(porient.DegenerateError):
        porient.trifocal_epipoles(np.zeros((3, 3, 3)))
    with pytest.raises(porient.InvalidArgumentError):
        porient.trifocal_projections(np.zeros(26))


def test_orientation_with_known_K():
    P = scene()
    K = [np.array([[800.0, 0, 320], [0, 816.0, 240], [0, 0, 1]]) for _ in P]
    X = points(30)
    x = [project(Pk, X) for Pk in P]
    T = porient.trifocal_from_projections(*P)
    R2, X02, R3, X03 = porient.trifocal_orientation(T, *K, x[0], x[1])
    Rw = [np.linalg.inv(Kk) @ Pk[:, :3] for Kk, Pk in zip(K, P)]  # world -> camera rotations
    C = [np.linalg.svd(Pk)[2][-1] for Pk in P]
    C = [c[:3] / c[3] for c in C]
    b = np.linalg.norm(C[1] - C[0])
    np.testing.assert_allclose(R2, Rw[1] @ Rw[0].T, atol=1e-9)
    np.testing.assert_allclose(R3, Rw[2] @ Rw[0].T, atol=1e-9)
    np.testing.assert_allclose(X02, Rw[0] @ (C[1] - C[0]) / b, atol=1e-9)
    np.testing.assert_allclose(X03, Rw[0] @ (C[2] - C[0]) / b, atol=1e-9)
    # from noisy points through the consistent tensor: close to the truth
    xn = [a + np.hstack([rng.normal(0, 0.3, (30, 2)), np.zeros((30, 1))]) for a in x]
    Ta = porient.trifocal_algebraic(*xn)
    R2n, X02n, R3n, X03n = porient.trifocal_orientation(Ta, *K, xn[0], xn[1])
    assert np.linalg.norm(R2n - R2) < 0.05 and np.linalg.norm(X03n - X03) < 0.1
    with pytest.raises(porient.TooFewError):
        porient.trifocal_orientation(T, *K, x[0][:0], x[1][:0])


def test_euclidean_with_known_K():
    P = scene(collinear=True)
    K = [np.array([[800.0, 0, 320], [0, 816.0, 240], [0, 0, 1]]) for _ in P]
    X = points(40)
    x = [project(Pk, X) for Pk in P]
    T = porient.trifocal_from_projections(*P)
    Te, R2, X02, R3, X03 = porient.trifocal_euclidean(*x, *K)
    assert same_up_to_scale(Te, T, 1e-9)
    assert abs(np.linalg.norm(X02) - 1) < 1e-12 and abs(np.linalg.det(R3) - 1) < 1e-12
    Xh = points(200)
    xh = [project(Pk, Xh) for Pk in P]
    def err(T):
        return np.median(np.linalg.norm(porient.trifocal_transfer(T, xh[0], xh[1]) -
                                        xh[2][:, :2], axis=1))
    # the 11-parameter tensor transfers better than the 18-parameter algebraic one, on
    # average over noise draws (single draws can go either way, about 1 in 6)
    ee, ea = [], []
    for _ in range(6):
        xn = [a + np.hstack([rng.normal(0, 1.0, (40, 2)), np.zeros((40, 1))]) for a in x]
        Te, *_ = porient.trifocal_euclidean(*xn, *K)
        ee.append(err(Te))
        ea.append(err(porient.trifocal_algebraic(*xn)))
    assert np.mean(ee) < np.mean(ea)
    with pytest.raises(porient.InvalidArgumentError):
        porient.trifocal_euclidean(*x, K[0], K[1], np.eye(2))


def _conditioned_design(x):
    """Hartley conditioning C_k per image and the unweighted constraint rows (4 per point,
    as po_trifocal_linear builds them for points alone) in conditioned coordinates."""
    C = []
    for xk in x:
        u = xk[:, :2] / xk[:, 2:]
        c = u.mean(0)
        s = np.sqrt(2.0 / ((u - c) ** 2).sum(1).mean())
        C.append(np.array([[s, 0, -s * c[0]], [0, s, -s * c[1]], [0, 0, 1.0]]))
    y = [(Ck @ (xk / xk[:, 2:]).T).T for Ck, xk in zip(C, x)]
    rows = []
    for y1, y2, y3 in zip(*y):
        a = [np.array([0, -y2[2], y2[1]]), np.array([y2[2], 0, -y2[0]])]
        b = [np.array([0, -y3[2], y3[1]]), np.array([y3[2], 0, -y3[0]])]
        rows += [np.kron(y1, np.kron(a_s, b_t)) for a_s in a for b_t in b]
    return C, np.array(rows)


def _conditioned(T, C):
    """T̃_ijk = Σ C1⁻¹_ai C2_jb C3_kc T_abc, unit norm (the inverse of de-conditioning)."""
    Tc = np.einsum("ai,jb,kc,abc->ijk", np.linalg.inv(C[0]), C[1], C[2], np.reshape(T, (3, 3, 3)))
    return Tc.ravel() / np.linalg.norm(Tc)


def _one_pass(A, Tc):
    """H&Z Alg. 16.2 without the iteration: the epipoles of the linear tensor Tc, then the
    18 camera entries minimising ‖A E a‖ subject to ‖E a‖ = 1."""
    T = Tc.reshape(3, 3, 3)
    u = np.array([np.linalg.svd(T[i].T)[2][-1] for i in range(3)])  # uᵀ T_i = 0
    v = np.array([np.linalg.svd(T[i])[2][-1] for i in range(3)])    # T_i v = 0
    e2, e3 = np.linalg.svd(u)[2][-1], np.linalg.svd(v)[2][-1]
    E = np.zeros((27, 18))
    for i in range(3):
        for j in range(3):
            for k in range(3):
                E[9 * i + 3 * j + k, 3 * i + j] = e3[k]
                E[9 * i + 3 * j + k, 9 + 3 * i + k] = -e2[j]
    U, s, _ = np.linalg.svd(E)
    Up = U[:, :np.sum(s > 1e-10 * s[0])]
    y = np.linalg.svd(A @ Up)[2][-1]
    return Up @ y


def test_algebraic_iterates_over_the_epipoles():
    # (last in the file: it draws from the shared rng)
    # H&Z Alg. 16.2 with the final Levenberg–Marquardt over the epipoles: the algebraic
    # error of the result is below that of the single pass from the linear tensor's
    # epipoles (computed here independently), and the result is a consistent tensor
    for collinear in (False, True):
        P = scene(collinear)
        X = points(30)
        x = [project(Pk, X) + np.hstack([rng.normal(0, 1.0, (30, 2)), np.zeros((30, 1))])
             for Pk in P]
        C, A = _conditioned_design(x)
        t1 = _one_pass(A, _conditioned(porient.trifocal_linear(*x), C))
        Ta = porient.trifocal_algebraic(*x)
        ta = _conditioned(Ta, C)
        e1, ea = np.linalg.norm(A @ t1), np.linalg.norm(A @ ta)
        assert ea < e1 and ea >= np.linalg.svd(A)[1][-1]  # lower, not below the linear one
        I34 = np.hstack([np.eye(3), np.zeros((3, 1))])
        P2, P3 = porient.trifocal_projections(Ta)
        assert same_up_to_scale(porient.trifocal_from_projections(I34, P2, P3), Ta, 1e-9)


def _triangulated_cost(Ps, x):
    """Σ of squared reprojection errors (pixels²) with each point triangulated optimally by
    numpy: the linear DLT of the three views, then Gauss–Newton on the homogeneous X (unit
    norm, steps in its orthogonal complement, analytic Jacobian)."""
    total = 0.0
    for n in range(len(x[0])):
        A = np.vstack([np.outer(x[k][n, :2], Ps[k][2]) - Ps[k][:2] for k in range(3)])
        X = np.linalg.svd(A)[2][-1]
        obs = np.array([x[k][n, :2] for k in range(3)])

        def res_jac(X):
            y = np.array([P @ X for P in Ps])
            pi = y[:, :2] / y[:, 2:]
            J = np.vstack([(Ps[k][:2] - np.outer(pi[k], Ps[k][2])) / y[k, 2] for k in range(3)])
            return (pi - obs).ravel(), J

        for _ in range(10):
            r, J = res_jac(X)
            B = np.linalg.svd(X[None, :])[2][1:].T  # 4×3, orthogonal to X
            X = X - B @ np.linalg.lstsq(J @ B, r, rcond=None)[0]
            X /= np.linalg.norm(X)
        r = res_jac(X)[0]
        total += r @ r
    return total


@pytest.mark.parametrize("collinear", [False, True])
def test_optimal(collinear):
    P = scene(collinear)
    X = points(30)
    x = [project(Pk, X) for Pk in P]
    try:
        T, P2, P3, rms = porient.trifocal_optimal(*x)
    except porient.UnsupportedError:
        pytest.skip("built without malloc: trifocal_optimal is unsupported")
    assert T.shape == (3, 3, 3) and P2.shape == (3, 4) and P3.shape == (3, 4)
    assert same_up_to_scale(T, hz_tensor(*P), 1e-9)
    assert rms < 1e-9
    I34 = np.hstack([np.eye(3), np.zeros((3, 1))])
    assert same_up_to_scale(porient.trifocal_from_projections(I34, P2, P3), T, 1e-12)
    # noisy: the returned rms is that of the returned cameras with the points triangulated
    # optimally (numpy), and below that of the algebraic tensor's cameras
    x = [project(Pk, X) + np.hstack([rng.normal(0, 0.5, (30, 2)), np.zeros((30, 1))])
         for Pk in P]
    T, P2, P3, rms = porient.trifocal_optimal(*x)
    assert np.isclose(rms, np.sqrt(_triangulated_cost([I34, P2, P3], x) / 180), rtol=1e-9)
    Q2, Q3 = porient.trifocal_projections(porient.trifocal_algebraic(*x))
    assert rms <= np.sqrt(_triangulated_cost([I34, Q2, Q3], x) / 180)
    assert 0.2 < rms < 0.45  # expectation 0.5·√((90 − 18)/180) = 0.32, spread ≈ 8 %
    with pytest.raises(porient.TooFewError):
        porient.trifocal_optimal(x[0][:6], x[1][:6], x[2][:6])
    with pytest.raises(porient.DegenerateError):
        porient.trifocal_optimal(np.ones((10, 2)), x[1][:10], x[2][:10])
    bad = x[2].copy()
    bad[3, 0] = np.nan
    with pytest.raises(porient.NonFiniteError):
        porient.trifocal_optimal(x[0], x[1], bad)
    with pytest.raises(ValueError):
        porient.trifocal_optimal(x[0], x[1], x[2][:20])


def _segments(P, n, sigma=0.0):
    """n 3D segments Y–Z and, in each image, the end points of another piece of the line
    (t ∈ [−0.2, 0.4] and [0.6, 1.2]) with pixel noise sigma: three (n, 4) arrays"""
    Y, Z = points(n), points(n)
    out = []
    for Pk in P:
        ends = []
        for lo, hi in ((-0.2, 0.4), (0.6, 1.2)):
            t = rng.uniform(lo, hi, (n, 1))
            ends.append(project(Pk, Y + t * (Z - Y))[:, :2] + rng.normal(0, sigma, (n, 2))
                        if sigma else project(Pk, Y + t * (Z - Y))[:, :2])
        out.append(np.hstack(ends))
    return out


def _line_cost(Ps, s):
    """Σ of squared end-point distances (pixels²) with each 3D line fitted optimally by
    numpy: the two smallest singular vectors of the three back-projected planes, then
    Gauss–Newton over two homogeneous points (steps orthogonal to their span, numerical
    Jacobian)."""
    total = 0.0
    for n in range(len(s[0])):
        a = [np.r_[s[k][n, :2], 1.0] for k in range(3)]
        b = [np.r_[s[k][n, 2:], 1.0] for k in range(3)]

        def res(L):
            r = []
            for k in range(3):
                li = np.cross(Ps[k] @ L[:, 0], Ps[k] @ L[:, 1])
                r += [li @ a[k] / np.hypot(*li[:2]), li @ b[k] / np.hypot(*li[:2])]
            return np.array(r)

        planes = np.array([Ps[k].T @ np.cross(a[k], b[k]) for k in range(3)])
        planes /= np.linalg.norm(planes, axis=1)[:, None]
        L = np.linalg.svd(planes)[2][2:].T  # 4×2
        for _ in range(15):
            E = np.linalg.svd(L.T)[2][2:].T  # 4×2, orthogonal to the span
            r0 = res(L)
            J = np.empty((6, 4))
            for q in range(4):
                d = np.zeros((4, 2))
                d[:, q // 2] = 1e-7 * E[:, q % 2]
                J[:, q] = (res(L + d) - res(L - d)) / 2e-7
            step = np.linalg.lstsq(J, -r0, rcond=None)[0]
            L = L + np.c_[E @ step[:2], E @ step[2:]]
            L = np.linalg.qr(L)[0]
        r = res(L)
        total += r @ r
    return total


@pytest.mark.parametrize("collinear", [False, True])
def test_optimal_segments(collinear):
    P = scene(collinear)
    X = points(10)
    x = [project(Pk, X) for Pk in P]
    s = _segments(P, 20)
    try:
        T, P2, P3, rms = porient.trifocal_optimal_segments(*x, segments=s)
    except porient.UnsupportedError:
        pytest.skip("built without malloc: trifocal_optimal_segments is unsupported")
    assert T.shape == (3, 3, 3) and P2.shape == (3, 4) and P3.shape == (3, 4)
    assert same_up_to_scale(T, hz_tensor(*P), 1e-9)
    assert rms < 1e-9
    I34 = np.hstack([np.eye(3), np.zeros((3, 1))])
    assert same_up_to_scale(porient.trifocal_from_projections(I34, P2, P3), T, 1e-12)
    # segments alone
    T, _, _, rms = porient.trifocal_optimal_segments(segments=s)
    assert same_up_to_scale(T, hz_tensor(*P), 1e-9) and rms < 1e-9
    # noisy: the returned rms is that of the returned cameras with the points and lines
    # fitted optimally by numpy (at the joint minimum the structure is optimal for them)
    x = [project(Pk, X) + np.hstack([rng.normal(0, 0.5, (10, 2)), np.zeros((10, 1))])
         for Pk in P]
    s = _segments(P, 20, 0.5)
    T, P2, P3, rms = porient.trifocal_optimal_segments(*x, segments=s)
    Ps = [I34, P2, P3]
    cost = _triangulated_cost(Ps, x) + _line_cost(Ps, s)
    assert np.isclose(rms, np.sqrt(cost / 180), rtol=1e-6)
    # below the cost at the start, the algebraic tensor of the points and lines
    lines = [np.cross(np.c_[q[:, :2], np.ones(20)], np.c_[q[:, 2:], np.ones(20)]) for q in s]
    Q2, Q3 = porient.trifocal_projections(porient.trifocal_algebraic(*x, lines=lines))
    start = _triangulated_cost([I34, Q2, Q3], x) + _line_cost([I34, Q2, Q3], s)
    assert rms <= np.sqrt(start / 180)
    assert 0.2 < rms < 0.45  # expectation 0.5·√((30 + 40 − 18)/180) = 0.27
    with pytest.raises(porient.TooFewError):
        porient.trifocal_optimal_segments(x[0][:4], x[1][:4], x[2][:4],
                                          segments=[q[:4] for q in s])
    bad = s[1].copy()
    bad[2, 3] = np.inf
    with pytest.raises(porient.NonFiniteError):
        porient.trifocal_optimal_segments(*x, segments=(s[0], bad, s[2]))
    bad[2] = [5.0, 6.0, 5.0, 6.0]  # zero length
    with pytest.raises(porient.DegenerateError):
        porient.trifocal_optimal_segments(*x, segments=(s[0], bad, s[2]))
    with pytest.raises(ValueError):
        porient.trifocal_optimal_segments(*x, segments=(s[0], s[1][:5], s[2]))
    with pytest.raises(ValueError):
        porient.trifocal_optimal_segments(*x, segments=(s[0], s[1]))


@pytest.mark.parametrize("far", [10.0, 1e2, 1e3, 1e4])
def test_linear_one_far_triplet(far):
    """Issue 12 §2: exact data, one triplet far from the others (along the image planes of
    cameras 1 and 2, in front of all three): no false PO_EDEGENERATE (its rank test on σ26
    gave one at 10⁴), and the transfer RMS ≤ 10 times that of numpy's SVD of the same
    conditioned system (+ rounding: 1e-11 px and 1e-15 of the largest coordinate)."""
    for _ in range(6):
        P = scene()
        X = points(12)
        d = np.cross(np.linalg.qr(P[0][:, :3].T)[0][:, 2], np.linalg.qr(P[1][:, :3].T)[0][:, 2])
        d = d / np.linalg.norm(d)
        X[-1, :3] += 3.0 * far * d
        if any((Pk @ X[-1])[2] * np.linalg.det(Pk[:, :3]) <= 0 for Pk in P):
            X[-1, :3] -= 6.0 * far * d
        x = [project(Pk, X) for Pk in P]

        def transfer_rms(T):
            t = porient.trifocal_transfer(T, x[0], x[1])
            return np.sqrt(np.mean(np.sum((t - x[2][:, :2]) ** 2, 1)))
        floor = 1e-11 + 1e-15 * np.abs(x[2]).max()
        assert transfer_rms(porient.trifocal_linear(*x)) <= \
            10 * transfer_rms(numpy_linear(*x)) + floor


def test_linear_vce_factors_follow_the_noise():
    """po_trifocal_linear_vce: exact data stays exact; the variance factors scale with the
    square of the noise (the same draws doubled: ×4 to first order), and noise on the lines'
    end points alone raised by 2 raises σ̂l²/σ̂p² by about 4."""
    P = scene()
    T = porient.trifocal_from_projections(*P)
    X, Y, Z = points(30), points(40), points(40)
    x = [project(Pk, X) for Pk in P]
    ya = [project(Pk, Y) for Pk in P]
    zb = [project(Pk, Z) for Pk in P]
    l = [np.cross(a, b) for a, b in zip(ya, zb)]
    Te, f = porient.trifocal_linear_vce(*x, lines=l)
    assert same_up_to_scale(Te, T, 1e-8)
    nx = [np.hstack([rng.normal(0, 0.3, (30, 2)), np.zeros((30, 1))]) for _ in P]
    na = [np.hstack([rng.normal(0, 0.3, (40, 2)), np.zeros((40, 1))]) for _ in P]
    nb = [np.hstack([rng.normal(0, 0.3, (40, 2)), np.zeros((40, 1))]) for _ in P]

    def run(sp, sl):
        xs = [a + sp * n for a, n in zip(x, nx)]
        ls = [np.cross(a + sl * m, b + sl * n) for a, b, m, n in zip(ya, zb, na, nb)]
        return porient.trifocal_linear_vce(*xs, lines=ls)

    _, f1 = run(1.0, 1.0)
    _, f2 = run(2.0, 2.0)
    _, f3 = run(1.0, 2.0)
    assert np.all(f1 > 0)
    assert np.allclose(f2 / f1, 4.0, rtol=0.1)
    assert 3.0 < (f3[1] / f3[0]) / (f1[1] / f1[0]) < 5.0
    Tp, fp = porient.trifocal_linear_vce(*[a + n for a, n in zip(x, nx)])
    assert fp[0] == fp[1] > 0
    assert same_up_to_scale(Tp, porient.trifocal_linear(*[a + n for a, n in zip(x, nx)]), 0.05)
    with pytest.raises(porient.TooFewError):
        porient.trifocal_linear_vce(*[a[:6] for a in x])
    with pytest.raises(porient.NonFiniteError):
        porient.trifocal_linear_vce(x[0] * np.nan, x[1], x[2])
    with pytest.raises(ValueError):
        porient.trifocal_linear_vce(x[0], x[1][:5], x[2])
