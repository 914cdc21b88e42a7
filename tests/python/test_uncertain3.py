"""Binding tests of porient.uncertain3: the tests of uncertain relations (values by closed
forms, as in tests/geom/test_uncertain_tests.c, and a small Monte Carlo of the rate)."""

import numpy as np
import pytest

import porient

SIG = 0.5


def _euclid_cov(n: int, s: float) -> np.ndarray:
    c = np.zeros((n, n))
    c[: n - 1, : n - 1] = s * s * np.eye(n - 1)
    return c


def _line_of(a, ca, b, cb):
    sa, sb = porient.skew(a), porient.skew(b)
    return np.cross(a, b), sb @ ca @ sb.T + sa @ cb @ sa.T


def test_point_line2_value_and_rate():
    x, l = np.array([1.0, 2, 1]), np.array([0.0, 1, -2.5])
    assert porient.test_point_line2(x, _euclid_cov(3, SIG), l, None) == pytest.approx(
        0.25 / SIG**2, rel=1e-14)
    rng = np.random.default_rng(14)
    a, b, p = np.array([100.0, 200, 1]), np.array([180.0, 260, 1]), np.array([220.0, 290, 1])
    c = _euclid_cov(3, SIG)
    rej = 0
    n = 2000
    for _ in range(n):
        an, bn, pn = (v + np.r_[SIG * rng.standard_normal(2), 0] for v in (a, b, p))
        ln, cl = _line_of(an, c, bn, c)
        rej += porient.test_point_line2(pn, c, ln, cl) > 3.841458820694124
    assert 0.035 <= rej / n <= 0.065


def test_point_plane_and_line3():
    X = np.array([0.3, -2, 1.4, 1])
    assert porient.test_point_plane(X, _euclid_cov(4, SIG), [0, 0, 2, -2], None) == \
        pytest.approx(0.16 / SIG**2, rel=1e-14)
    P, Q = np.array([1.0, 0, 0, 1]), np.array([2.0, 2, 2, 1])
    L = porient.join_points3(P, Q)
    Y = P + 2 * (Q - P) / 3 + 0.8 * np.r_[0, np.sqrt(0.5), -np.sqrt(0.5), 0]
    assert porient.test_point_line3(Y, _euclid_cov(4, SIG), L, None) == pytest.approx(
        0.64 / SIG**2, rel=1e-12)


def test_lines_intersect_distance():
    M = porient.join_points3([0, 0, 0, 1], [1, 0, 0, 1])
    P, Q = np.array([2.0, 1, 0.5, 1]), np.array([0.0, 3, 1, 1])
    L = porient.join_points3(P, Q)
    AQ = porient.join_matrix_point(Q)
    cov_L = AQ @ _euclid_cov(4, SIG) @ AQ.T
    dist = (P[1] - 3 * P[2]) / np.sqrt(10)
    assert porient.test_lines_intersect(L, cov_L, M, None) == pytest.approx(
        dist**2 / SIG**2, rel=1e-12)
    with pytest.raises(porient.DegenerateError):
        porient.test_lines_intersect(L, cov_L, L, cov_L)


def test_points_equal2_euclidean():
    x, y = np.array([100.0, 50, 1]), np.array([100.4, 49.7, 1])
    cx = np.zeros((3, 3))
    cx[:2, :2] = [[0.3, 0.1], [0.1, 0.2]]
    cy = _euclid_cov(3, SIG)
    d = x[:2] - y[:2]
    ref = d @ np.linalg.solve(cx[:2, :2] + cy[:2, :2], d)
    assert porient.test_points_equal2(x, cx, y, cy) == pytest.approx(ref, rel=1e-2)


def test_bad_input():
    x, l, c = [1.0, 2, 1], [0.0, 1, -2.5], _euclid_cov(3, SIG)
    with pytest.raises(porient.InvalidArgumentError):
        porient.test_point_line2(x, None, l, None)  # both certain
    bad = c.copy()
    bad[0, 1] = 0.1
    with pytest.raises(porient.InvalidArgumentError):
        porient.test_point_line2(x, bad, l, None)  # not symmetric
    with pytest.raises(porient.InvalidArgumentError):
        porient.test_point_line2(x, -np.eye(3), l, None)  # negative definite
    bad = c.copy()
    bad[1, 1] = np.nan
    with pytest.raises(porient.NonFiniteError):
        porient.test_point_line2(x, bad, l, None)
    with pytest.raises(porient.InvalidArgumentError):
        porient.test_point_line2(x, np.eye(2), l, None)  # shape
    with pytest.raises(porient.DegenerateError):
        porient.test_points_equal2([0, 0, 0], c, x, c)


def _scene(rng, n):
    """Three cameras of a box of points around (0, 0, 10), pixels."""
    def cam(c):
        z = -c / np.linalg.norm(c)
        x = np.cross([0.0, 1, 0], z)
        x /= np.linalg.norm(x)
        R = np.vstack([x, np.cross(z, x), z])
        K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
        return K @ R @ np.hstack([np.eye(3), -c.reshape(3, 1)])
    centres = [np.array([0.0, 0, 0]), np.array([1.5, 0.3, 0.5]), np.array([-1.2, 1.0, 0.2])]
    target = np.array([0.0, 0, 10])
    Ps = [cam(c - target) for c in centres]
    for P, c in zip(Ps, centres):
        P[:, 3] = -P[:, :3] @ c
    X = np.hstack([rng.uniform(-3, 3, (n, 2)), rng.uniform(8, 12, (n, 1)), np.ones((n, 1))])
    xs = [(P @ X.T).T for P in Ps]
    return Ps, X, [x[:, :2] / x[:, 2:] for x in xs]


def test_trifocal_covariances():
    rng = np.random.default_rng(141)
    Ps, X, xs = _scene(rng, 20)
    noisy = [x + 0.5 * rng.standard_normal(x.shape) for x in xs]
    T, P2, P3, _ = porient.trifocal_optimal(*noisy)
    cov_T, s0 = porient.trifocal_optimal_covariance(*noisy, P2, P3, sigma=0.5)
    assert cov_T.shape == (27, 27)
    assert 0.3 < s0 < 2.0
    sv = np.linalg.svd(cov_T, compute_uv=False)
    assert sv[18] < 1e-8 * sv[0]
    assert abs(T.reshape(-1) @ cov_T @ T.reshape(-1)) < 1e-10 * sv[0]  # T in the null space
    c = np.diag([0.25, 0.25])
    x3, cov_x3 = porient.trifocal_transfer_covariance(T, noisy[0][0], noisy[1][0], cov_T, c, c)
    np.testing.assert_allclose(x3, porient.trifocal_transfer(T, noisy[0][0], noisy[1][0]),
                               rtol=1e-12)
    assert cov_x3.shape == (2, 2) and np.all(np.linalg.eigvalsh(cov_x3) > 0)
    # x1 alone: J Σ Jᵀ by central differences of trifocal_transfer
    h = 1e-4
    J = np.zeros((2, 2))
    for i in range(2):
        d = np.zeros(2)
        d[i] = h
        J[:, i] = (porient.trifocal_transfer(T, noisy[0][0] + d, noisy[1][0]) -
                   porient.trifocal_transfer(T, noisy[0][0] - d, noisy[1][0])) / (2 * h)
    _, c1 = porient.trifocal_transfer_covariance(T, noisy[0][0], noisy[1][0], None, c, None)
    np.testing.assert_allclose(c1, J @ c @ J.T, rtol=1e-6)
    with pytest.raises(porient.InvalidArgumentError):
        porient.trifocal_optimal_covariance(*noisy, P2, P3, sigma=0.0)
    with pytest.raises(porient.TooFewError):
        porient.trifocal_optimal_covariance(*(x[:6] for x in noisy), P2, P3)
    with pytest.raises(porient.InvalidArgumentError):
        porient.trifocal_transfer_covariance(T, noisy[0][0], noisy[1][0], None, -c, None)


def test_segments_vce_finds_the_noise_ratio():
    rng = np.random.default_rng(142)
    Ps, X, xs = _scene(rng, 30)
    # segments: pieces of 3D lines between pairs of random points
    Y = np.hstack([rng.uniform(-3, 3, (25, 2)), rng.uniform(8, 12, (25, 1)), np.ones((25, 1))])
    Z = np.hstack([rng.uniform(-3, 3, (25, 2)), rng.uniform(8, 12, (25, 1)), np.ones((25, 1))])
    segs = []
    for P in Ps:
        a, b = (P @ Y.T).T, (P @ Z.T).T
        s = np.hstack([a[:, :2] / a[:, 2:], b[:, :2] / b[:, 2:]])
        segs.append(s + 1.0 * rng.standard_normal(s.shape))  # σ = 1 px on the end points
    noisy = [x + 0.3 * rng.standard_normal(x.shape) for x in xs]  # σ = 0.3 px on the points
    T, P2, P3, rms, f = porient.trifocal_optimal_segments_vce(*noisy, segs)
    assert T.shape == (3, 3, 3) and f.shape == (2,)
    # the factors estimate σp² = 0.09 and σs² = 1 (the distance across the line only: each
    # end point's noise normal to its line, variance σ²)
    assert 0.05 < f[0] < 0.15
    assert 0.6 < f[1] < 1.5
    with pytest.raises(ValueError):
        porient.trifocal_optimal_segments_vce(*noisy, segs[:2])


def test_tool_trifocal_prints_sigma0(tmp_path):
    """porient trifocal --method optimal: σ0 and the standard deviations of T."""
    import json
    from test_tool import run
    rng = np.random.default_rng(143)
    _, _, xs = _scene(rng, 25)
    noisy = [x + 0.5 * rng.standard_normal(x.shape) for x in xs]
    f = tmp_path / "trip.txt"
    np.savetxt(f, np.hstack(noisy))
    j = json.loads(run("trifocal", "--method", "optimal", "--json", f).stdout)
    cov_T, s0 = porient.trifocal_optimal_covariance(
        *noisy, *porient.trifocal_projections(np.array(j["T"]).reshape(3, 3, 3)), sigma=1.0)
    assert j["sigma0"] == pytest.approx(s0, rel=1e-6)
    assert 0.3 < j["sigma0"] < 0.8  # the noise, 0.5 px
    np.testing.assert_allclose(j["sd_T"], s0 * np.sqrt(np.diag(cov_T)), rtol=1e-5)
    text = run("trifocal", "--method", "optimal", f).stdout
    assert "# sigma0" in text


def test_trifocal_linear_covariance():
    rng = np.random.default_rng(144)
    _, _, xs = _scene(rng, 20)
    noisy = [x + 0.5 * rng.standard_normal(x.shape) for x in xs]
    T = porient.trifocal_linear(*noisy)
    cov_T, s0 = porient.trifocal_linear_covariance(*noisy, T, sigma=0.5)
    assert cov_T.shape == (27, 27)
    np.testing.assert_allclose(cov_T, cov_T.T, atol=1e-12 * np.abs(cov_T).max())
    assert abs(T.reshape(-1) @ cov_T @ T.reshape(-1)) < 1e-10 * np.abs(cov_T).max()
    assert 0.3 < s0 < 2.0
    covs = np.tile([0.25, 0, 0, 0.25], (20, 1))
    cov_b, s0b = porient.trifocal_linear_covariance(*noisy, T, 1.0, covs, covs, covs)
    np.testing.assert_allclose(cov_b, cov_T, rtol=1e-9, atol=1e-14 * np.abs(cov_T).max())
    with pytest.raises(porient.TooFewError):
        porient.trifocal_linear_covariance(*(x[:6] for x in noisy), T)


def test_trifocal_optimal_segments_covariance():
    rng = np.random.default_rng(145)
    Ps, X, xs = _scene(rng, 10)
    Y = np.hstack([rng.uniform(-3, 3, (12, 2)), rng.uniform(8, 12, (12, 1)), np.ones((12, 1))])
    Z = np.hstack([rng.uniform(-3, 3, (12, 2)), rng.uniform(8, 12, (12, 1)), np.ones((12, 1))])
    segs = []
    for P in Ps:
        a, b = (P @ Y.T).T, (P @ Z.T).T
        s = np.hstack([a[:, :2] / a[:, 2:], b[:, :2] / b[:, 2:]])
        segs.append(s + 0.5 * rng.standard_normal(s.shape))
    noisy = [x + 0.5 * rng.standard_normal(x.shape) for x in xs]
    T, P2, P3, _ = porient.trifocal_optimal_segments(*noisy, segs)
    cov_T, s0 = porient.trifocal_optimal_segments_covariance(*noisy, segs, P2, P3, sigma=0.5)
    assert cov_T.shape == (27, 27)
    assert 0.3 < s0 < 2.0
    assert abs(T.reshape(-1) @ cov_T @ T.reshape(-1)) < 1e-10 * np.abs(cov_T).max()
    # without segments: trifocal_optimal_covariance of the points
    T0, Q2, Q3, _ = porient.trifocal_optimal(*noisy)
    c0, s00 = porient.trifocal_optimal_covariance(*noisy, Q2, Q3, sigma=0.5)
    c1, s01 = porient.trifocal_optimal_segments_covariance(
        *noisy, [np.zeros((0, 4))] * 3, Q2, Q3, sigma=0.5)
    np.testing.assert_allclose(c1, c0, rtol=1e-12, atol=1e-12 * np.abs(c0).max())
    assert s01 == pytest.approx(s00, rel=1e-12)
    # sigma_seg scales the segments' share: doubling both doubles sd
    c2, s2 = porient.trifocal_optimal_segments_covariance(*noisy, segs, P2, P3, sigma=1.0,
                                                          sigma_seg=1.0)
    np.testing.assert_allclose(c2, 4 * cov_T, rtol=1e-8, atol=1e-10 * np.abs(c2).max())
    with pytest.raises(porient.InvalidArgumentError):
        porient.trifocal_optimal_segments_covariance(*noisy, segs, P2, P3, sigma_seg=0.0)
    with pytest.raises(porient.TooFewError):
        porient.trifocal_optimal_segments_covariance(*(x[:3] for x in noisy),
                                                     [q[:2] for q in segs], P2, P3)
