"""Uncertain geometry: Förstner's tests of relations between uncertain entities (EN §2
primitives, Förstner 2000b cited in DE §1) and the precision of the three-image estimates.

Covariances are of the homogeneous vectors exactly as passed (any scale: the statistics do
not depend on it); None means the entity is certain. A test returns its statistic T, which
is χ²-distributed with the degrees of freedom its function names under the hypothesis: at
significance α = 5% reject when T > 3.841 (1 dof) or T > 5.991 (2 dof).
"""

from __future__ import annotations

import ctypes
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import c_double_p, c_int, check, fn, matrix, ptr, vec

__all__ = [
    "test_point_line2", "test_point_plane", "test_point_line3", "test_lines_intersect",
    "test_points_equal2",
]


def _test_fn(name: str) -> Any:
    return fn(name, c_int, c_double_p, c_double_p, c_double_p, c_double_p,
              ctypes.POINTER(ctypes.c_double))


_point_line2 = _test_fn("po_test_point_line2")
_point_plane = _test_fn("po_test_point_plane")
_point_line3 = _test_fn("po_test_point_line3")
_lines_intersect = _test_fn("po_test_lines_intersect")
_points_equal2 = _test_fn("po_test_points_equal2")


def _cov(c: ArrayLike | None, n: int, name: str) -> NDArray[np.float64] | None:
    return None if c is None else matrix(c, (n, n), name)


def _run(f: Any, a: ArrayLike, ca: ArrayLike | None, na: int, b: ArrayLike,
         cb: ArrayLike | None, nb: int, what: str) -> float:
    av, bv = vec(a, na, "first entity"), vec(b, nb, "second entity")
    cav, cbv = _cov(ca, na, "first covariance"), _cov(cb, nb, "second covariance")
    out = ctypes.c_double()
    check(f(ptr(av), ptr(cav), ptr(bv), ptr(cbv), ctypes.byref(out)), what)
    return float(out.value)


def test_point_line2(x: ArrayLike, cov_x: ArrayLike | None, l: ArrayLike,
                     cov_l: ArrayLike | None) -> float:
    """Test statistic of a 2D point x on a line l: d = xᵀl, T = d²/σd², χ² with 1 dof.

    Parameters
    ----------
    x : array_like, shape (3,)
        Homogeneous point; a Euclidean (u, v, 1) has the covariance diag(Σuv, 0).
    cov_x : array_like, shape (3, 3), or None
        Its covariance (None: certain).
    l : array_like, shape (3,)
        Homogeneous line, e.g. a × b of two measured points.
    cov_l : array_like, shape (3, 3), or None
        Its covariance, e.g. S(b) Σa S(b)ᵀ + S(a) Σb S(a)ᵀ.

    Returns
    -------
    float
        T, χ²(1) under the hypothesis (reject at 5% when T > 3.841).

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong; a covariance is not symmetric or not positive semi-definite; the
        covariances leave the constraint without variance (e.g. both entities certain).
    porient.NonFiniteError
        NaN or Inf in an entity or a covariance.
    porient.DegenerateError
        An entity is zero (or, for lines, the relation has no first-order test).
    """
    return _run(_point_line2, x, cov_x, 3, l, cov_l, 3, "test_point_line2")


def test_point_plane(X: ArrayLike, cov_X: ArrayLike | None, A: ArrayLike,
                     cov_A: ArrayLike | None) -> float:
    """Test statistic of a 3D point X on a plane A: d = XᵀA, χ² with 1 dof.

    Parameters
    ----------
    X : array_like, shape (4,)
        Homogeneous 3D point.
    cov_X : array_like, shape (4, 4), or None
        Its covariance.
    A : array_like, shape (4,)
        Homogeneous plane.
    cov_A : array_like, shape (4, 4), or None
        Its covariance.

    Returns
    -------
    float
        T, χ²(1) under the hypothesis.

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong; a covariance is not symmetric or not positive semi-definite; the
        covariances leave the constraint without variance (e.g. both entities certain).
    porient.NonFiniteError
        NaN or Inf in an entity or a covariance.
    porient.DegenerateError
        An entity is zero (or, for lines, the relation has no first-order test).
    """
    return _run(_point_plane, X, cov_X, 4, A, cov_A, 4, "test_point_plane")


def test_point_line3(X: ArrayLike, cov_X: ArrayLike | None, L: ArrayLike,
                     cov_L: ArrayLike | None) -> float:
    """Test statistic of a 3D point X on a Plücker line L, χ² with 2 dof.

    The plane X ∧ L is tested in the pencil of planes through L. The part of cov_L along
    L̄ (the normal of the Plücker quadric, which no line moves in) is projected out, so a
    covariance of rank 4, 5 or 6 gives the same test.

    Parameters
    ----------
    X : array_like, shape (4,)
        Homogeneous 3D point.
    cov_X : array_like, shape (4, 4), or None
        Its covariance.
    L : array_like, shape (6,)
        Plücker line (direction; moment), satisfying the Plücker condition.
    cov_L : array_like, shape (6, 6), or None
        Its covariance.

    Returns
    -------
    float
        T, χ²(2) under the hypothesis (reject at 5% when T > 5.991).

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong; a covariance is not symmetric or not positive semi-definite; the
        covariances leave the constraint without variance (e.g. both entities certain).
    porient.NonFiniteError
        NaN or Inf in an entity or a covariance.
    porient.DegenerateError
        An entity is zero (or, for lines, the relation has no first-order test).
    """
    return _run(_point_line3, X, cov_X, 4, L, cov_L, 6, "test_point_line3")


def test_lines_intersect(L: ArrayLike, cov_L: ArrayLike | None, M: ArrayLike,
                         cov_M: ArrayLike | None) -> float:
    """Test statistic of two Plücker lines intersecting: d = Lᵀ M̄, χ² with 1 dof.

    Parameters
    ----------
    L, M : array_like, shape (6,)
        Plücker lines.
    cov_L, cov_M : array_like, shape (6, 6), or None
        Their covariances (the Plücker normal component is projected out).

    Returns
    -------
    float
        T, χ²(1) under the hypothesis.

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong; a covariance is not symmetric or not positive semi-definite; the
        covariances leave the constraint without variance (e.g. both entities certain).
    porient.NonFiniteError
        NaN or Inf in an entity or a covariance.
    porient.DegenerateError
        An entity is zero (or, for lines, the relation has no first-order test).
    """
    return _run(_lines_intersect, L, cov_L, 6, M, cov_M, 6, "test_lines_intersect")


def test_points_equal2(x: ArrayLike, cov_x: ArrayLike | None, y: ArrayLike,
                       cov_y: ArrayLike | None) -> float:
    """Test statistic of two 2D points being identical: d = x × y reduced, χ² with 2 dof.

    Parameters
    ----------
    x, y : array_like, shape (3,)
        Homogeneous points.
    cov_x, cov_y : array_like, shape (3, 3), or None
        Their covariances.

    Returns
    -------
    float
        T, χ²(2) under the hypothesis; for Euclidean points to first order
        (u − v)ᵀ(Σu + Σv)⁻¹(u − v).

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong; a covariance is not symmetric or not positive semi-definite; the
        covariances leave the constraint without variance (e.g. both entities certain).
    porient.NonFiniteError
        NaN or Inf in an entity or a covariance.
    porient.DegenerateError
        An entity is zero (or, for lines, the relation has no first-order test).
    """
    return _run(_points_equal2, x, cov_x, 3, y, cov_y, 3, "test_points_equal2")
