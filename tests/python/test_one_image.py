"""Binding tests for EN §3–4 (camera and one image): identities, a numpy full-SVD DLT,
OpenCV's decomposeProjectionMatrix, real VGG data."""

import os
import pathlib

import numpy as np
import pytest

import porient

rng = np.random.default_rng(11)
DATA = pathlib.Path(os.environ.get("PORIENT_TEST_DATA",
                                   pathlib.Path(__file__).resolve().parents[1] / "data"))


def random_rotation():
    q = rng.normal(size=4)
    return porient.rotation_from_quaternion(q)


def random_camera(lam=1.0):
    K = porient.calibration_from_params(rng.uniform(500, 1500), rng.uniform(-0.02, 0.02),
                                        rng.uniform(-0.05, 0.05), 320 + rng.uniform(-20, 20),
                                        240 + rng.uniform(-20, 20))
    d = rng.normal(size=3)
    X0 = 6 * d / np.linalg.norm(d)
    z = -X0 / np.linalg.norm(X0)
    x = np.cross([0.3, 0.1, 1.0], z)
    x /= np.linalg.norm(x)
    R = np.array([x, np.cross(z, x), z])
    return K, R, X0, lam * porient.compose_krx(K, R, X0)


def project(P, X):
    u = np.c_[X, np.ones(len(X))] @ P.T
    return u[:, :2] / u[:, 2:]


def rms(P, X, x):
    return np.sqrt(((project(P, X) - x) ** 2).sum(1).mean())


def numpy_dlt(x, X):
    """Independent reference: Hartley conditioning and the full SVD of the 2n×12 matrix."""
    def cond(p):
        c = p.mean(0)
        s = np.sqrt(p.shape[1] * len(p) / ((p - c) ** 2).sum())
        T = np.eye(p.shape[1] + 1)
        T[:-1, :-1] *= s
        T[:-1, -1] = -s * c
        return T
    T, S = cond(x), cond(X)
    xc, Xc = np.c_[x, np.ones(len(x))] @ T.T, np.c_[X, np.ones(len(X))] @ S.T
    A = np.zeros((2 * len(x), 12))
    A[0::2, 0:4] = -Xc
    A[0::2, 8:] = xc[:, :1] * Xc
    A[1::2, 4:8] = -Xc
    A[1::2, 8:] = xc[:, 1:2] * Xc
    P = np.linalg.inv(T) @ np.linalg.svd(A, full_matrices=False)[2][-1].reshape(3, 4) @ S
    return P / np.linalg.norm(P)


def same_up_to_scale(a, b, tol):
    a, b = np.ravel(a) / np.linalg.norm(a), np.ravel(b) / np.linalg.norm(b)
    return min(np.linalg.norm(a - b), np.linalg.norm(a + b)) <= tol


# ---- camera ----

def test_calibration_round_trip():
    K = porient.calibration_from_params(1200, 0.01, -0.03, 310, 250)
    np.testing.assert_allclose(K, [[1200, 12, 310], [0, 1200 * 0.97, 250], [0, 0, 1]])
    np.testing.assert_allclose(porient.calibration_to_params(-2 * K), [1200, 0.01, -0.03, 310, 250])
    with pytest.raises(porient.DegenerateError):
        porient.calibration_from_params(0)
    with pytest.raises(porient.DegenerateError):
        porient.calibration_to_params(np.ones((3, 3)))


def test_rotations():
    o, p, k = 0.4, -0.3, 2.0
    R = porient.rotation_from_opk(o, p, k)
    Rx = np.array([[1, 0, 0], [0, np.cos(o), -np.sin(o)], [0, np.sin(o), np.cos(o)]])
    Ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    Rz = np.array([[np.cos(k), -np.sin(k), 0], [np.sin(k), np.cos(k), 0], [0, 0, 1]])
    np.testing.assert_allclose(R, (Rx @ Ry @ Rz).T, atol=1e-15)
    np.testing.assert_allclose(porient.rotation_to_opk(R), [o, p, k], atol=1e-12)
    q = porient.rotation_to_quaternion(R)
    assert q[0] >= 0 and abs(np.linalg.norm(q) - 1) < 1e-15
    np.testing.assert_allclose(porient.rotation_from_quaternion(q), R, atol=1e-14)
    r = porient.rotation_to_axis_angle(R)
    np.testing.assert_allclose(porient.rotation_from_axis_angle(r), R, atol=1e-14)
    # Rodrigues against OpenCV
    cv2 = pytest.importorskip("cv2")
    np.testing.assert_allclose(cv2.Rodrigues(r)[0], R, atol=1e-12)
    with pytest.raises(porient.InvalidArgumentError):
        porient.rotation_to_opk(np.diag([1.0, 1, -1]))


# ---- projection ----

def test_projection_identities():
    K, R, X0, P = random_camera()
    C = porient.projection_centre(P)
    np.testing.assert_allclose(C[:3] / C[3], X0, atol=1e-10)
    X, Y = rng.uniform(-1, 1, (2, 3))
    L = porient.join_points3(np.r_[X, 1], np.r_[Y, 1])
    x, y = porient.project_points(P, [X, Y])
    np.testing.assert_allclose(porient.project_line(P, L), np.cross(x, y), rtol=1e-10)
    np.testing.assert_allclose(porient.line_projection_matrix(P) @ L, np.cross(x, y), rtol=1e-10)
    ray = porient.projection_ray(P, x)
    assert porient.incident_point_line3(C, ray) and porient.incident_point_line3(np.r_[X, 1], ray)
    A = porient.projection_plane(P, np.cross(x, y))
    assert porient.incident_point_plane(np.r_[Y, 1], A) and porient.incident_point_plane(C, A)
    Ac, Bc = porient.coordinate_planes(P, x)
    assert abs(Ac @ np.r_[X, 1]) < 1e-10 * np.linalg.norm(Ac) * 2
    assert abs(Bc @ np.r_[X, 1]) < 1e-10 * np.linalg.norm(Bc) * 2
    Al, Bl = porient.line_conditions(P, np.cross(x, y))
    assert abs(Al @ L) < 1e-10 * np.linalg.norm(Al) * np.linalg.norm(L)
    assert abs(Bl @ L) < 1e-10 * np.linalg.norm(Bl) * np.linalg.norm(L)


# ---- DLT ----

@pytest.mark.parametrize("n", [6, 20, 1000])
def test_dlt_matches_numpy_full_svd(n):
    for _ in range(10):
        _, _, _, P = random_camera()
        X = rng.uniform(-1, 1, (n, 3))
        x = project(P, X)
        assert same_up_to_scale(porient.dlt(x, X), P, 1e-10)
        xn = x + rng.normal(scale=0.5, size=x.shape)
        Pd, Pn = porient.dlt(xn, X), numpy_dlt(xn, X)
        assert abs(rms(Pd, X, xn) - rms(Pn, X, xn)) <= 1e-3 * rms(Pn, X, xn)
        assert same_up_to_scale(Pd, Pn, 1e-7)
        Pr = porient.refine_projection(xn, X, Pd)
        assert rms(Pr, X, xn) <= rms(Pd, X, xn) * (1 + 1e-12)


def test_dlt_errors():
    _, _, _, P = random_camera()
    X = rng.uniform(-1, 1, (10, 3))
    x = project(P, X)
    with pytest.raises(porient.TooFewError):
        porient.dlt(x[:5], X[:5])
    Xp = X.copy()
    Xp[:, 2] = 0.5
    with pytest.raises(porient.DegenerateError):
        porient.dlt(project(P, Xp), Xp)
    xb = x.copy()
    xb[3, 0] = np.nan
    with pytest.raises(porient.NonFiniteError):
        porient.dlt(xb, X)
    with pytest.raises(porient.InvalidArgumentError):
        porient.dlt(x[:9], X)


def test_dlt_lines_and_points_lines():
    _, _, _, P = random_camera()
    E = rng.uniform(-1, 1, (12, 2, 3))
    L = np.array([porient.join_points3(np.r_[a, 1], np.r_[b, 1]) for a, b in E])
    l = np.array([np.cross(*porient.project_points(P, e)) for e in E])
    assert same_up_to_scale(porient.dlt_lines(l, L), P, 1e-9)
    with pytest.raises(porient.TooFewError):
        porient.dlt_lines(l[:8], L[:8])
    X = rng.uniform(-1, 1, (3, 3))
    Pc = porient.dlt_points_lines(project(P, X), X, l[:4], E[:4, 0], E[:4, 1])
    assert same_up_to_scale(Pc, P, 1e-10)
    Pl = porient.dlt_points_lines(None, None, l[:6], E[:6, 0], E[:6, 1], w=np.ones(6))
    assert same_up_to_scale(Pl, P, 1e-10)


# ---- decomposition ----

def check_against_opencv(cv2, P, K, R, X0):
    """OpenCV's decomposeProjectionMatrix gives P's left 3×3 = Kc Rc with Kc11, Kc22 > 0 and
    Kc33 = λ (any sign). Where Kc33 > 0 (a positive diagonal) our K = Kc/Kc33 and R = Rc;
    where Kc33 < 0 the same factorisation with D = diag(−1, −1, 1): K = Kc D / Kc33,
    R = D Rc (OpenCV's Rc is then proper too). The centre is homogeneous in both."""
    Kc, Rc, Cc = cv2.decomposeProjectionMatrix(P)[:3]
    assert Kc[0, 0] > 0 and Kc[1, 1] > 0 and abs(np.linalg.det(Rc) - 1) < 1e-9
    D = np.diag([1.0, 1, 1]) if Kc[2, 2] > 0 else np.diag([-1.0, -1, 1])
    np.testing.assert_allclose(K, Kc @ D / Kc[2, 2], rtol=1e-9, atol=1e-7)
    np.testing.assert_allclose(R, D @ Rc, atol=1e-9)
    np.testing.assert_allclose(X0, Cc[:3, 0] / Cc[3, 0], rtol=1e-8, atol=1e-9)

def test_decompose_round_trip_and_opencv():
    cv2 = pytest.importorskip("cv2")
    for lam in (2.5, -0.7):
        K, R, X0, P = random_camera(lam)
        K2, R2, X2 = porient.decompose_krx(P)
        np.testing.assert_allclose(K2, K, rtol=1e-10, atol=1e-9)
        np.testing.assert_allclose(R2, R, atol=1e-10)
        np.testing.assert_allclose(X2, X0, atol=1e-10)
        _, _, _, l2 = porient.decompose_krx_ex(P)
        assert abs(l2 - lam) < 1e-10 * abs(lam)
        check_against_opencv(cv2, P, K2, R2, X2)
    Kp, Rp, _, lp = porient.decompose_krx_ex(P, photogrammetric=True)
    assert Kp[0, 0] < 0 and Kp[1, 1] < 0 and abs(np.linalg.det(Rp) - 1) < 1e-12
    np.testing.assert_allclose(lp * porient.compose_krx(Kp, Rp, X2), P, atol=1e-9)
    with pytest.raises(porient.DegenerateError):
        porient.decompose_krx(np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 1]]))


def _vgg(setdir, prefix, views):
    p3d = np.loadtxt(DATA / "vgg" / setdir / "3D" / f"{prefix}p3d")
    nv = np.array([[-1 if t == "*" else int(t) for t in line.split()]
                   for line in open(DATA / "vgg" / setdir / "2D" / f"{prefix}nview-corners")])
    for v in range(views):
        P = np.loadtxt(DATA / "vgg" / setdir / "3D" / f"{prefix}{v:03d}.P")
        C = np.loadtxt(DATA / "vgg" / setdir / "2D" / f"{prefix}{v:03d}.corners")
        m = nv[:, v] >= 0
        yield P, p3d[m], C[nv[m, v]]


@pytest.mark.parametrize("setdir,prefix,views", [("model_house", "house.", 10),
                                                  ("corridor", "bt.", 11)])
def test_vgg_real_data(setdir, prefix, views):
    cv2 = pytest.importorskip("cv2")
    for P, X, x in _vgg(setdir, prefix, views):
        Pd, Pn = porient.dlt(x, X), numpy_dlt(x, X)
        # the linear DLT equals the numpy full-SVD one on real data
        assert abs(rms(Pd, X, x) - rms(Pn, X, x)) <= 1e-3 * rms(Pn, X, x)
        # refined, it reproduces the given (bundle-adjusted) camera's RMS within 1 %
        Pr = porient.refine_projection(x, X, Pd)
        assert abs(rms(Pr, X, x) - rms(P, X, x)) <= 0.01 * rms(P, X, x)
        K, R, X0, lam = porient.decompose_krx_ex(P)
        assert lam < 0 and abs(np.linalg.det(R) - 1) < 1e-12
        check_against_opencv(cv2, P, K, R, X0)


def test_vgg_corridor_lines_help():
    """DESIGN.md: lines must help, or at least never hurt. Ten points of a Corridor view
    alone against the same ten points with all the view's lines (the 3D lines known by
    their two end points): the combined DLT reprojects all points better in every view."""
    d = DATA / "vgg" / "corridor"
    l3d = np.loadtxt(d / "3D" / "bt.l3d")
    nvl = np.array([[-1 if s == "*" else int(s) for s in line.split()]
                    for line in open(d / "2D" / "bt.nview-lines")])
    r = np.random.default_rng(1)
    for v, (P, X, x) in enumerate(_vgg("corridor", "bt.", 11)):
        seg = np.loadtxt(d / "2D" / f"bt.{v:03d}.lines")[:, :4]
        m = nvl[:, v] >= 0
        S, L3 = seg[nvl[m, v]], l3d[m]
        one = np.ones((len(S), 1))
        l = np.cross(np.hstack([S[:, :2], one]), np.hstack([S[:, 2:4], one]))
        res = []
        for _ in range(10):
            idx = r.choice(len(X), 10, replace=False)
            Pp = porient.dlt(x[idx], X[idx])
            Pl = porient.dlt_points_lines(x[idx], X[idx], l, L3[:, :3], L3[:, 3:])
            res.append((rms(Pp, X, x), rms(Pl, X, x)))
        med = np.median(np.array(res), 0)
        assert med[1] < med[0], (v, med)
        # and with all points the lines do not hurt
        Pa = porient.dlt_points_lines(x, X, l, L3[:, :3], L3[:, 3:])
        assert rms(Pa, X, x) <= 1.02 * rms(porient.dlt(x, X), X, x)


# ---- one observation far from the others (issue 12 §2: normal equations) ----

def far_lateral(R, X0, far, angle):
    """A point `far` units out along the image plane of the camera R, X0 at the depth of the
    origin: in front, imaged ever farther out (a point near the principal plane)."""
    return X0 + (R[2] @ -X0) * R[2] + far * (np.cos(angle) * R[0] + np.sin(angle) * R[1])


@pytest.mark.parametrize("far", [10.0, 1e2, 1e3, 1e4])
def test_dlt_one_far_point_or_line(far):
    """Issue 12 §2: exact data, one object point (one line) far from the others. po_dlt's
    normal equations gave up to 10⁵ times the reprojection RMS of the SVD of the same system
    and PO_EDEGENERATE at 10⁴, po_dlt_points_lines PO_EDEGENERATE at 10³ (rank test σ11 <
    1e-6 σ1); now ≤ 10 times the SVD's (+ rounding: 1e-11 px and 1e-15 of the largest
    coordinate), and the lines' and the mixed estimate exact to rounding."""
    for seed in range(6):
        K, R, X0, P = random_camera()
        X = rng.uniform(-1, 1, (13, 3))
        X[-1] = far_lateral(R, X0, far, seed)
        x = project(P, X)
        floor = 1e-11 + 1e-15 * np.abs(x).max()
        assert rms(porient.dlt(x, X), X, x) <= 10 * rms(numpy_dlt(x, X), X, x) + floor
        # lines: the last through two far points
        E = rng.uniform(-1, 1, (12, 2, 3))
        E[-1] = [far_lateral(R, X0, far, seed), far_lateral(R, X0, far, seed + 0.01)]
        L = np.array([porient.join_points3(np.r_[a, 1], np.r_[b, 1]) for a, b in E])
        l = np.array([np.cross(*porient.project_points(P, e)) for e in E])
        # (po_dlt_lines factors its rows by QR already: P̄ is the SVD's; P from P̄ adds its
        # own rounding)
        assert same_up_to_scale(porient.dlt_lines(l, L), P, 1e-8)
        # points and lines, the far point among 6 points with 4 ordinary lines
        Pm = porient.dlt_points_lines(x[-6:], X[-6:], l[:4], E[:4, 0], E[:4, 1])
        assert rms(Pm, X[-6:], x[-6:]) <= 1e-12 * np.abs(x).max()


def test_dlt_points_lines_vce():
    """po_dlt_points_lines_vce: exact data gives P; points alone the one factor Ω/(2n − 11)
    of the reprojection errors (numpy); lines three times noisier than the points get the
    larger factor."""
    _, _, _, P = random_camera()
    X = rng.uniform(-1, 1, (30, 3))
    E = rng.uniform(-1, 1, (40, 2, 3))
    a = np.array([project(P, e) for e in E])  # (40, 2, 2) end points
    l = np.array([np.cross(np.r_[p, 1], np.r_[q, 1]) for p, q in a])
    Pe, f = porient.dlt_points_lines_vce(project(P, X), X, l, E[:, 0], E[:, 1])
    assert same_up_to_scale(Pe, P, 1e-9)
    x = project(P, X) + rng.normal(0, 0.5, (30, 2))
    Pp, fp = porient.dlt_points_lines_vce(x, X, None, None, None)
    omega = ((project(Pp, X) - x) ** 2).sum()
    assert fp[0] == fp[1]
    assert abs(fp[0] - omega / (2 * 30 - 11)) < 1e-9 * fp[0]
    assert same_up_to_scale(Pp, porient.dlt_points_lines(x, X, None, None, None), 1e-12)
    an = a + rng.normal(0, 1.5, a.shape)
    ln = np.array([np.cross(np.r_[p, 1], np.r_[q, 1]) for p, q in an])
    _, fn = porient.dlt_points_lines_vce(x, X, ln, E[:, 0], E[:, 1])
    assert fn[1] > 3 * fn[0]
    with pytest.raises(porient.TooFewError):
        porient.dlt_points_lines_vce(x[:2], X[:2], l[:2], E[:2, 0], E[:2, 1])
    with pytest.raises(porient.NonFiniteError):
        porient.dlt_points_lines_vce(x * np.nan, X, l, E[:, 0], E[:, 1])
    with pytest.raises(porient.InvalidArgumentError):
        porient.dlt_points_lines_vce(x[:5], X, l, E[:, 0], E[:, 1])
