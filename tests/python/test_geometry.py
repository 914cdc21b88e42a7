"""Binding tests for EN §2 (values checked by identities, as in the C tests)."""

import numpy as np
import pytest

import porient

rng = np.random.default_rng(7)


def test_version_and_errors():
    assert porient.version().count(".") == 2
    assert porient.strerror(0) == "success"
    assert issubclass(porient.DegenerateError, porient.Error)
    with pytest.raises(porient.DegenerateError) as e:
        porient.normalize([0, 0, 0])
    assert e.value.status == 4
    with pytest.raises(porient.NonFiniteError):
        porient.normalize([1, np.nan])
    with pytest.raises(porient.InvalidArgumentError):
        porient.join_points2([1, 2], [3, 4, 5])


def test_join_meet_2d():
    x, y = np.array([1.0, 2, 1]), np.array([3.0, -1, 1])
    l = porient.join_points2(x, y)
    np.testing.assert_allclose(l, np.cross(x, y))
    m = np.array([0.0, 1, -0.5])
    p = porient.normalize_euclidean(porient.meet_lines2(l, m))
    assert abs(p[1] - 0.5) < 1e-14
    assert porient.incident_point_line2(p, l)


def test_plucker_join_and_A_matrix():
    for _ in range(20):
        X, Y = rng.normal(size=4), rng.normal(size=4)
        L = porient.join_points3(X, Y)
        np.testing.assert_allclose(L[:3], X[3] * Y[:3] - Y[3] * X[:3], atol=1e-14)
        np.testing.assert_allclose(L[3:], np.cross(X[:3], Y[:3]), atol=1e-14)
        A = porient.join_matrix_point(X)
        np.testing.assert_allclose(A @ Y, L, atol=1e-14)
        np.testing.assert_allclose(A @ X, 0, atol=1e-14)
        assert np.linalg.matrix_rank(A) == 3
        assert abs(porient.line_plucker(L)) < 1e-13
        B, Bb = porient.join_matrix_line(L), porient.join_matrix_line(porient.line_dual(L))
        np.testing.assert_allclose(Bb @ B, 0, atol=1e-13)
        assert np.linalg.matrix_rank(B) == 2
        Z = rng.normal(size=4)
        Ap = porient.join_point_line(Z, L)
        np.testing.assert_allclose(Ap, -B @ Z, atol=1e-13)
        for P in (X, Y, Z):
            assert porient.incident_point_plane(P, Ap)


def test_meet_planes_and_line_plane():
    A, B, C = rng.normal(size=(3, 4))
    L = porient.meet_planes(A, B)
    X = porient.meet_line_plane(L, C)
    for plane in (A, B, C):
        assert abs(plane @ X) < 1e-13 * np.linalg.norm(X) * np.linalg.norm(plane)
    assert porient.incident_point_line3(X, L)
    M = porient.join_points3(X, rng.normal(size=4))
    assert porient.lines_intersect(L, M)
    assert not porient.lines_intersect(L, porient.join_points3(*rng.normal(size=(2, 4))), 1e-9)


def test_skew():
    x, y = rng.normal(size=3), rng.normal(size=3)
    np.testing.assert_allclose(porient.skew(x) @ y, np.cross(x, y), atol=1e-15)


def test_conditioning():
    x = rng.uniform(0, 700, size=(40, 2))
    T = porient.conditioning2(x)
    u = (T @ np.c_[x, np.ones(40)].T).T
    u = u[:, :2] / u[:, 2:]
    np.testing.assert_allclose(u.mean(axis=0), 0, atol=1e-12)
    assert abs(np.sqrt((u ** 2).sum(axis=1).mean()) - np.sqrt(2)) < 1e-12
    X = rng.uniform(-5, 5, size=(30, 3)) + 100
    T3 = porient.conditioning3(X)
    U = (T3 @ np.c_[X, np.ones(30)].T).T
    np.testing.assert_allclose(U[:, :3].mean(axis=0), 0, atol=1e-12)
    with pytest.raises(porient.DegenerateError):
        porient.conditioning2([[1, 2], [1, 2]])
    with pytest.raises(porient.TooFewError):
        porient.conditioning2(np.zeros((0, 2)))
