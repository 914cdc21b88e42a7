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
