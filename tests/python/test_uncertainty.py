"""Issue 14: the uncertainty companions of porient (porient.uncertainty), checked against
numerical Jacobians of the estimators and by small Monte Carlo runs (the C tests run the
≥ 1000-trial ones)."""

from __future__ import annotations

import numpy as np
import pytest

import porient as po


def _camera() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    K = po.calibration_from_params(800.0, 0.002, 0.01, 320.0, 240.0)
    R = po.rotation_from_opk(0.1, -0.2, 0.3)
    X0 = -R.T @ np.array([0.0, 0.0, 10.0])
    return K, R, X0


def _resection_scene(n: int, seed: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    K, R, X0 = _camera()
    P = po.compose_krx(K, R, X0)
    X = np.random.default_rng(seed).uniform(-2, 2, (n, 3))
    x = po.project_points(P, X)
    x = x[:, :2] / x[:, 2:]
    return x, X, po.dlt(x, X)


def _pair_scene(n: int, seed: int = 2):
    K = po.calibration_from_params(800.0, 0.0, 0.0, 320.0, 240.0)
    R = po.rotation_from_opk(0.05, -0.1, 0.08)
    b = np.array([1.0, 0.2, 0.1])
    P1 = po.compose_krx(K, np.eye(3), np.zeros(3))
    P2 = po.compose_krx(K, R, b)
    rng = np.random.default_rng(seed)
    X = np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(6, 12, n)])
    x1 = po.project_points(P1, X)
    x2 = po.project_points(P2, X)
    return K, R, b / np.linalg.norm(b), P1, P2, X, x1[:, :2] / x1[:, 2:], x2[:, :2] / x2[:, 2:]


def _align(a: np.ndarray, ref: np.ndarray) -> np.ndarray:
    return a if np.sum(a * ref) >= 0 else -a


def test_dlt_covariance_is_the_propagation_through_dlt() -> None:
    x, X, P = _resection_scene(12)
    C, s0 = po.dlt_covariance(x, X, P, sigma=0.5)
    assert C.shape == (12, 12) and s0 < 1e-6
    h, J = 1e-3, []
    for i in range(x.size):
        xp, xm = x.copy(), x.copy()
        xp.flat[i] += h
        xm.flat[i] -= h
        J.append((_align(po.dlt(xp, X), P) - _align(po.dlt(xm, X), P)).ravel() / (2 * h))
    Jm = np.array(J).T
    Cn = 0.25 * Jm @ Jm.T
    assert np.max(np.abs(C - Cn)) < 1e-6 * np.max(np.abs(Cn))
    assert np.linalg.matrix_rank(C, tol=1e-10 * np.max(np.abs(C))) == 11
    assert np.allclose(C @ P.ravel(), 0, atol=1e-12 * np.max(np.abs(C)))


def test_dlt_and_decomposition_monte_carlo() -> None:
    x, X, P = _resection_scene(30, seed=3)
    K, R, X0 = _camera()
    q0 = np.concatenate([po.calibration_to_params(K), po.rotation_to_opk(R), X0])
    rng = np.random.default_rng(4)
    d2, d2q, s2 = [], [], []
    for _ in range(200):
        xn = x + 0.5 * rng.standard_normal(x.shape)
        Pe = po.dlt(xn, X)
        C, s0 = po.dlt_covariance(xn, X, Pe, sigma=0.5)
        d = _align(Pe, P).ravel() - P.ravel()
        d2.append(d @ np.linalg.pinv(C, rcond=1e-10) @ d)
        Q = po.decompose_krx_covariance(Pe, C)
        Ke, Re, X0e = po.decompose_krx(Pe)
        dq = np.concatenate([po.calibration_to_params(Ke), po.rotation_to_opk(Re), X0e]) - q0
        d2q.append(dq @ np.linalg.solve(Q, dq))
        s2.append(s0 * s0)
    assert 0.8 < np.mean(d2) / 11 < 1.2
    assert 0.8 < np.mean(d2q) / 11 < 1.2
    assert abs(np.mean(s2) - 1) < 0.1


def test_refine_projection_covariance_bound() -> None:
    x, X, P = _resection_scene(20, seed=5)
    C, _ = po.refine_projection_covariance(x, X, P, sigma=0.5)
    Cd, _ = po.dlt_covariance(x, X, P, sigma=0.5)
    # the ML bound is below the direct estimate's covariance (Cramér–Rao)
    w = np.linalg.eigvalsh(Cd - C)
    assert w.min() > -1e-9 * w.max()


def test_decompose_krx_covariance_numerical() -> None:
    x, X, P = _resection_scene(20, seed=6)
    C, _ = po.dlt_covariance(x, X, P, sigma=0.5)
    Q = po.decompose_krx_covariance(P, C)

    def params(Pm: np.ndarray) -> np.ndarray:
        K, R, X0 = po.decompose_krx(Pm)
        return np.concatenate([po.calibration_to_params(K), po.rotation_to_opk(R), X0])

    J = np.empty((11, 12))
    for j in range(12):
        h = 1e-4 * abs(P.flat[j]) + 1e-9
        Pp, Pm = P.copy(), P.copy()
        Pp.flat[j] += h
        Pm.flat[j] -= h
        J[:, j] = (params(Pp) - params(Pm)) / (2 * h)
    Qn = J @ C @ J.T
    s = np.sqrt(np.outer(np.diag(Qn), np.diag(Qn)))
    assert np.all(np.abs(Q - Qn) <= 1e-6 * s)


def test_fundamental_covariance_and_test() -> None:
    K, R, T, P1, P2, X, x1, x2 = _pair_scene(40)
    F = po.fundamental_8pt(x1, x2)
    C, s0 = po.fundamental_covariance(x1, x2, F, sigma=0.5)
    assert C.shape == (9, 9) and s0 < 1e-6
    assert np.linalg.matrix_rank(C, tol=1e-9 * np.max(np.abs(C))) == 7
    rng = np.random.default_rng(7)
    rej, d2 = 0, []
    for _ in range(200):
        a = x1 + 0.5 * rng.standard_normal(x1.shape)
        b = x2 + 0.5 * rng.standard_normal(x2.shape)
        Fe = po.fundamental_8pt(a, b)
        Ce, _ = po.fundamental_covariance(a, b, Fe, sigma=0.5)
        d = _align(Fe, F).ravel() - F.ravel()
        d2.append(d @ np.linalg.pinv(Ce, rcond=1e-9) @ d)
        Xn = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(6, 12), 1.0])
        p, q = P1 @ Xn, P2 @ Xn
        p = p[:2] / p[2] + 0.5 * rng.standard_normal(2)
        q = q[:2] / q[2] + 0.5 * rng.standard_normal(2)
        rej += po.test_epipolar(Fe, p, q, cov_F=Ce, sigma=0.5) > po.CHI2_1_95
    assert 0.8 < np.mean(d2) / 7 < 1.2
    assert rej < 25  # 5 % of 200 = 10 expected


def test_epipolar_line_covariance_formula() -> None:
    K, R, T, P1, P2, X, x1, x2 = _pair_scene(20)
    F = po.fundamental_8pt(x1, x2)
    C, _ = po.fundamental_covariance(x1, x2, F, sigma=0.5)
    x = np.array([x1[0, 0], x1[0, 1], 1.0])
    Sx = np.diag([0.25, 0.25, 0.0])
    l2, Cl = po.epipolar_line_covariance(F, x, cov_F=C, cov_x1=Sx)
    J = np.kron(x, np.eye(3))  # ∂(Fᵀ x)/∂ vec F
    assert np.allclose(l2, F.T @ x)
    assert np.allclose(Cl, J @ C @ J.T + F.T @ Sx @ F, rtol=1e-9, atol=1e-15)
    l2b, Cl2 = po.epipolar_line_covariance(F, x)
    assert np.allclose(l2b, l2) and not Cl2.any()


def test_triangulate_and_relative_orientation() -> None:
    K, R, T, P1, P2, X, x1, x2 = _pair_scene(20)
    Xe, CX = po.triangulate_covariance(P1, P2, x1[0], x2[0], sigma=0.5)
    assert np.allclose(Xe, X[0])
    # ML bound: (Σ Jᵀ J)⁻¹ σ²
    def jac(P: np.ndarray) -> np.ndarray:
        y = P @ np.append(Xe, 1.0)
        return (P[:2, :3] - np.outer(y[:2] / y[2], P[2, :3])) / y[2]
    N = sum(jac(P).T @ jac(P) for P in (P1, P2)) / 0.25
    assert np.allclose(CX, np.linalg.inv(N), rtol=1e-8)
    Ki = np.linalg.inv(K)
    n1 = (Ki @ np.column_stack([x1, np.ones(len(x1))]).T).T
    n2 = (Ki @ np.column_stack([x2, np.ones(len(x2))]).T).T
    E = po.essential_8pt(n1, n2)
    CE, _ = po.essential_covariance(n1, n2, E, 0.5 / 800)
    assert np.linalg.matrix_rank(CE, tol=1e-9 * np.max(np.abs(CE))) == 5
    Re, Te = po.relative_orientation(E, n1, n2)
    C, B, s0 = po.relative_orientation_covariance(n1, n2, Re, Te, 0.5 / 800)
    assert C.shape == (5, 5) and B.shape == (2, 3)
    assert np.allclose(B @ B.T, np.eye(2)) and np.allclose(B @ Te, 0)
    assert np.all(np.linalg.eigvalsh(C) > 0)


def test_robust_info_has_sigma0_and_covariance() -> None:
    x, X, P = _resection_scene(40, seed=8)
    xn = x + 0.5 * np.random.default_rng(9).standard_normal(x.shape)
    xn[:4] += 40.0  # outliers
    Pe, info = po.ransac_dlt(xn, X, threshold=2.0)
    assert info["covariance"].shape == (12, 12)
    assert 0.3 < info["sigma0"] < 0.8  # the noise, 0.5 px
    K, R, T, P1, P2, Xs, x1, x2 = _pair_scene(40)
    rng = np.random.default_rng(10)
    F, info = po.ransac_fundamental(x1 + 0.5 * rng.standard_normal(x1.shape),
                                    x2 + 0.5 * rng.standard_normal(x2.shape), threshold=2.0)
    assert info["covariance"].shape == (9, 9) and 0.2 < info["sigma0"] < 0.9


def test_bad_input() -> None:
    x, X, P = _resection_scene(10)
    with pytest.raises(po.InvalidArgumentError):
        po.dlt_covariance(x, X, P, sigma=0.0)
    with pytest.raises(po.TooFewError):
        po.dlt_covariance(x[:5], X[:5], P)
    with pytest.raises(po.NonFiniteError):
        po.dlt_covariance(x, X, P, sigma=float("nan"))
    cov = np.tile(np.eye(2), (10, 1, 1))
    cov[3] = [[1.0, 1.0], [1.0, 1.0]]  # singular
    with pytest.raises(po.InvalidArgumentError):
        po.dlt_covariance(x, X, P, cov=cov)
    Xp = np.column_stack([X[:, :2], np.zeros(10)])  # coplanar
    with pytest.raises(po.DegenerateError):
        po.dlt_covariance(x, Xp, P)
    C, _ = po.dlt_covariance(x, X, P)
    C[0, 1] += 1e-3
    with pytest.raises(po.InvalidArgumentError):
        po.decompose_krx_covariance(P, C)
    with pytest.raises(po.InvalidArgumentError):
        po.fundamental_covariance(x, x[:9], np.eye(3))
    with pytest.raises(po.InvalidArgumentError):
        po.dlt_covariance(x, X, P, cov=np.eye(2))


def _f_scene(rng: np.random.Generator, n: int):
    K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
    a = np.array([0.05, -0.1, 0.08])
    th = np.linalg.norm(a)
    S = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]]) / th
    R = np.eye(3) + np.sin(th) * S + (1 - np.cos(th)) * S @ S
    P1 = K @ np.hstack([np.eye(3), np.zeros((3, 1))])
    P2 = K @ R @ np.hstack([np.eye(3), -np.array([[1.0], [0.2], [0.1]])])
    X = np.column_stack([rng.uniform(-2, 2, (n, 2)), rng.uniform(6, 12, n), np.ones(n)])
    x1, x2 = (P1 @ X.T).T, (P2 @ X.T).T
    return po.fundamental_from_projections(P1, P2), x1[:, :2] / x1[:, 2:], x2[:, :2] / x2[:, 2:]


def test_fundamental_covariance_weighted() -> None:
    rng = np.random.default_rng(21)
    F0, x1, x2 = _f_scene(rng, 30)
    y1 = x1 + 0.5 * rng.standard_normal(x1.shape)
    y2 = x2 + 0.5 * rng.standard_normal(x2.shape)
    F = po.fundamental_8pt(y1, y2)
    C0, s0 = po.fundamental_covariance(y1, y2, F, 0.5)
    C1, s1 = po.fundamental_covariance_weighted(y1, y2, np.ones(30), F, 0.5)
    # w ≡ 1: the same estimator up to the conditioning (RMS instead of the mean distance)
    np.testing.assert_allclose(C1, C0, rtol=0, atol=1e-2 * np.abs(C0).max())
    assert s1 == pytest.approx(s0, rel=1e-12)
    # weights scale: w ≡ 2 gives the same F, covariance and a σ0 of the weighted residuals
    C2, _ = po.fundamental_covariance_weighted(y1, y2, 2 * np.ones(30), F, 0.5)
    np.testing.assert_allclose(C2, C1, rtol=1e-9, atol=1e-12 * np.abs(C1).max())
    w = np.ones(30)
    w[3] = -1.0
    with pytest.raises(po.InvalidArgumentError):
        po.fundamental_covariance_weighted(y1, y2, w, F, 0.5)
    with pytest.raises(ValueError):
        po.fundamental_covariance_weighted(y1, y2, w[:5], F, 0.5)
    with pytest.raises(po.TooFewError):
        po.fundamental_covariance_weighted(y1, y2, np.r_[np.ones(7), np.zeros(23)], F, 0.5)


def test_ransac_fundamental_covariance_monte_carlo() -> None:
    """info's covariance is that of the returned F (the Tukey IRLS refit): 400 trials,
    50 matches at σ = 0.5 px, 15 of them moved 20–60 px across their epipolar lines."""
    rng = np.random.default_rng(22)
    F0, x1, x2 = _f_scene(rng, 50)
    d2, s02 = [], []
    for k in range(400):
        y1 = x1 + 0.5 * rng.standard_normal(x1.shape)
        y2 = x2 + 0.5 * rng.standard_normal(x2.shape)
        for i in range(35, 50):
            l = F0.T @ np.array([x1[i, 0], x1[i, 1], 1.0])
            y2[i] += rng.choice([-1, 1]) * rng.uniform(20, 60) * l[:2] / np.linalg.norm(l[:2])
        F, info = po.ransac_fundamental(y1, y2, threshold=1.5, seed=k)
        f = F.reshape(-1)
        d = f - F0.reshape(-1) * np.sign(F0.reshape(-1) @ f)
        _, s, Vt = np.linalg.svd(0.25 * info["covariance"])
        d2.append(sum((Vt[i] @ d) ** 2 / s[i] for i in range(7)))
        s02.append(info["sigma0"] ** 2 / 0.25)
    assert 0.9 <= np.mean(d2) / 7 <= 1.1
    assert abs(np.mean(s02) - 1.0) <= 0.07


def test_ransac_dlt_covariance_monte_carlo() -> None:
    """info's covariance is that of the returned P (the Tukey IRLS refit of the DLT): 400
    trials, 40 points at σ = 0.5 px, 8 of them moved 30–60 px."""
    x, X, P = _resection_scene(40, seed=23)
    rng = np.random.default_rng(24)
    p0 = P.reshape(-1) / np.linalg.norm(P)
    d2, s02 = [], []
    for k in range(400):
        xn = x + 0.5 * rng.standard_normal(x.shape)
        ang = rng.uniform(0, 2 * np.pi, 8)
        xn[:8] += rng.uniform(30, 60, (8, 1)) * np.column_stack([np.cos(ang), np.sin(ang)])
        Pe, info = po.ransac_dlt(xn, X, threshold=1.5, seed=k)
        p = Pe.reshape(-1)
        d = p - p0 * np.sign(p0 @ p)
        _, s, Vt = np.linalg.svd(0.25 * info["covariance"])
        d2.append(sum((Vt[i] @ d) ** 2 / s[i] for i in range(11)))
        s02.append(info["sigma0"] ** 2 / 0.25)
    assert 0.9 <= np.mean(d2) / 11 <= 1.1
    assert abs(np.mean(s02) - 1.0) <= 0.07
    w = np.ones(40)
    C1, _ = po.dlt_covariance_weighted(x, X, w, P, 0.5)
    C0, _ = po.dlt_covariance(x, X, P, 0.5)
    np.testing.assert_allclose(C1, C0, rtol=1e-9, atol=1e-12 * np.abs(C0).max())
    with pytest.raises(po.InvalidArgumentError):
        po.dlt_covariance_weighted(x, X, -w, P, 0.5)
