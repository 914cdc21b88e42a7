"""Binding tests of the resection from lines and points (resection.h: po_resection_p3l,
po_resection_lines): exact scenes, noisy scenes against scipy.optimize.least_squares
started from the true pose (OpenCV has no PnL), degenerate and bad input."""

import numpy as np
import pytest

import porient

least_squares = pytest.importorskip("scipy.optimize").least_squares
Rotation = pytest.importorskip("scipy.spatial.transform").Rotation

K = np.array([[800.0, 0.0, 320.0], [0.0, 790.0, 240.0], [0.0, 0.0, 1.0]])


def view_points(rng, R, C, n):
    z = rng.uniform(4, 10, n)
    Xc = np.column_stack([z * rng.uniform(-0.35, 0.35, n), z * rng.uniform(-0.25, 0.25, n), z])
    return Xc @ R + C  # Rᵀ Xc + C


def pixels(R, C, X):
    u = (K @ (R @ (X - C).T)).T
    return u[:, :2] / u[:, 2:]


def scene(rng, nl, nx, sigma=0.0):
    """(R, C, l, L, x, X): nl lines through two points in view each (image lines through
    their images, each moved by sigma pixels) and nx points"""
    R = Rotation.random(random_state=rng).as_matrix()
    C = rng.uniform(-5, 5, 3)
    Y, Z = view_points(rng, R, C, nl), view_points(rng, R, C, nl)
    L = np.hstack([Z - Y, np.cross(Y, Z)])  # Y ∧ Z = (Z − Y ; Y × Z)
    y = pixels(R, C, Y) + sigma * rng.standard_normal((nl, 2))
    z = pixels(R, C, Z) + sigma * rng.standard_normal((nl, 2))
    one = np.ones((nl, 1))
    l = np.cross(np.hstack([y, one]), np.hstack([z, one]))
    X = view_points(rng, R, C, nx)
    x = pixels(R, C, X) + sigma * rng.standard_normal((nx, 2))
    return R, C, l, L, x, X


def rodrigues(w):
    t = np.linalg.norm(w)
    S = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    if t < 1e-12:
        return np.eye(3) + S
    return np.eye(3) + np.sin(t) / t * S + (1 - np.cos(t)) / t**2 * (S @ S)


def residuals(p, l, L, x, X):
    """the documented cost's residuals: pixels for points, c·sin θ for lines"""
    R = rodrigues(p[:3])
    C = p[3:]
    r = [(pixels(R, C, X) - x).ravel()] if len(X) else []
    c = np.sqrt(K[0, 0] * K[1, 1])
    d, m = L[:, :3], L[:, 3:]
    nA = (m + np.cross(d, C)) @ R.T  # the plane through C and L, camera frame
    nB = l @ K  # Kᵀ l per row
    s = np.linalg.norm(np.cross(nA, nB), axis=1) / (np.linalg.norm(nA, axis=1) *
                                                    np.linalg.norm(nB, axis=1))
    r.append(c * s)
    return np.concatenate(r)


def cost(R, C, l, L, x, X):
    p = np.concatenate([Rotation.from_matrix(R).as_rotvec(), C])
    return float(np.sum(residuals(p, l, L, x, X) ** 2))


@pytest.mark.parametrize("nl,nx", [(4, 0), (10, 0), (2, 2), (5, 5), (1, 3)])
def test_exact(nl, nx):
    rng = np.random.default_rng(10 * nl + nx)
    for _ in range(5):
        R, C, l, L, x, X = scene(rng, nl, nx)
        if nx:
            Re, Ce = porient.resection_lines(l, L, K, x, X)
        else:
            Re, Ce = porient.resection_lines(l, L, K)
        assert np.abs(Re - R).max() < 1e-9
        assert np.abs(Ce - C).max() < 1e-8


def test_p3l_exact():
    rng = np.random.default_rng(3)
    for _ in range(20):
        R, C, l, L, _, _ = scene(rng, 3, 0)
        sols = porient.resection_p3l(l @ K, L)
        assert 1 <= len(sols) <= 8
        err = min(max(np.abs(Rs - R).max(), np.abs(Cs - C).max()) for Rs, Cs in sols)
        assert err < 1e-8


@pytest.mark.parametrize("nl,nx", [(10, 0), (30, 0), (3, 3), (10, 10)])
def test_noisy_against_scipy(nl, nx):
    rng = np.random.default_rng(100 + nl + nx)
    for _ in range(3):
        R, C, l, L, x, X = scene(rng, nl, nx, sigma=0.5)
        Re, Ce = porient.resection_lines(l, L, K, x if nx else None, X if nx else None)
        p0 = np.concatenate([Rotation.from_matrix(R).as_rotvec(), C])
        ref = least_squares(residuals, p0, args=(l, L, x, X), method="lm", xtol=1e-12,
                            ftol=1e-12, gtol=1e-12, max_nfev=5000)
        Rr = rodrigues(ref.x[:3])
        ours, theirs = cost(Re, Ce, l, L, x, X), cost(Rr, ref.x[3:], l, L, x, X)
        assert ours <= theirs * (1 + 1e-6) + 1e-12
        assert np.abs(Re - Rr).max() < 1e-6
        assert np.abs(Ce - ref.x[3:]).max() < 1e-5


def test_degenerate_and_bad_input():
    rng = np.random.default_rng(7)
    R, C, l, L, x, X = scene(rng, 6, 2)
    # six parallel lines
    Lp = L.copy()
    Y = view_points(rng, R, C, 6)
    Lp[:, :3] = L[0, :3]
    Lp[:, 3:] = np.cross(Y, Y + L[0, :3])
    y, z = pixels(R, C, Y), pixels(R, C, Y + L[0, :3])
    lp = np.cross(np.column_stack([y, np.ones(6)]), np.column_stack([z, np.ones(6)]))
    with pytest.raises(porient.DegenerateError):
        porient.resection_lines(lp, Lp, K)
    with pytest.raises(porient.TooFewError, match="l, x"):
        porient.resection_lines(l[:2], L[:2], K)
    with pytest.raises(porient.InvalidArgumentError, match="lines"):
        porient.resection_lines(l[:3], L[:4], K)
    with pytest.raises(porient.InvalidArgumentError):
        porient.resection_lines(l, L, K, x)
    bad = L.copy()
    bad[2, 4] = np.nan
    with pytest.raises(porient.NonFiniteError, match="L"):
        porient.resection_lines(l, bad, K)
    with pytest.raises(porient.InvalidArgumentError, match="three"):
        porient.resection_p3l(l[:4] @ K, L[:4])
    with pytest.raises(porient.DegenerateError):
        porient.resection_p3l(l[:3] @ K, np.vstack([L[:2], np.zeros(6)]))
    # points only (three or more) go through the same function
    Re, Ce = porient.resection_lines(np.empty((0, 3)), np.empty((0, 6)), K,
                                     np.vstack([x, pixels(R, C, Y[:2])]), np.vstack([X, Y[:2]]))
    assert np.abs(Ce - C).max() < 1e-8
