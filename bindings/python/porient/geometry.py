"""EN §2: homogeneous points, lines, planes; Plücker lines; join and meet."""

from __future__ import annotations

import ctypes
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import c_double_p, c_int, c_size, check, fn, ptr, rows, vec

__all__ = [
    "join_points2", "meet_lines2", "join_points3", "meet_planes", "join_point_line",
    "meet_line_plane", "line_dual", "line_plucker", "join_matrix_point", "join_matrix_line",
    "skew", "normalize", "normalize_euclidean", "incident_point_line2", "incident_point_plane",
    "incident_point_line3", "lines_intersect", "conditioning2", "conditioning3",
]


def _binary(name: str, na: int, nb: int,
            nout: int) -> Callable[[ArrayLike, ArrayLike], NDArray[np.float64]]:
    f = fn(name, None, c_double_p, c_double_p, c_double_p)

    def call(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
        a, b, out = vec(a, na, "first"), vec(b, nb, "second"), np.empty(nout)
        f(ptr(a), ptr(b), ptr(out))
        return out

    return call


_join_points2 = _binary("po_join_points2", 3, 3, 3)
_meet_lines2 = _binary("po_meet_lines2", 3, 3, 3)
_join_points3 = _binary("po_join_points3", 4, 4, 6)
_meet_planes = _binary("po_meet_planes", 4, 4, 6)
_join_point_line = _binary("po_join_point_line", 4, 6, 4)
_meet_line_plane = _binary("po_meet_line_plane", 6, 4, 4)


def join_points2(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Line l = x ∧ y = x × y through two 2D points (3-vectors).

    Parameters
    ----------
    a : array_like, shape (3,)
        Homogeneous 2D point x.
    b : array_like, shape (3,)
        Homogeneous 2D point y.

    Returns
    -------
    l : ndarray, shape (3,)
        Homogeneous line (unnormalised); zero if x ∝ y.

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 3 elements or b does not have 3 ("first", "second" in the
        message).
    """
    return _join_points2(a, b)


def meet_lines2(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Point x = l ∩ m = l × m of two 2D lines.

    Parameters
    ----------
    a : array_like, shape (3,)
        Homogeneous 2D line l.
    b : array_like, shape (3,)
        Homogeneous 2D line m.

    Returns
    -------
    x : ndarray, shape (3,)
        Homogeneous point (unnormalised; x3 = 0 for parallel lines).

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 3 elements or b does not have 3 ("first", "second" in the
        message).
    """
    return _meet_lines2(a, b)


def join_points3(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Plücker line L = X ∧ Y = (X4·Y − Y4·X ; X × Y), DE (1).

    Parameters
    ----------
    a : array_like, shape (4,)
        Homogeneous 3D point X.
    b : array_like, shape (4,)
        Homogeneous 3D point Y.

    Returns
    -------
    L : ndarray, shape (6,)
        Plücker line (L_h ; L_0): direction part first, then the moment.

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 4 elements or b does not have 4 ("first", "second" in the
        message).
    """
    return _join_points3(a, b)


def meet_planes(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Line L = A ∩ B of two planes (L̄ = A ∧ B).

    Parameters
    ----------
    a : array_like, shape (4,)
        Homogeneous plane A.
    b : array_like, shape (4,)
        Plane B.

    Returns
    -------
    L : ndarray, shape (6,)
        Plücker line of the intersection, in the order of join_points3.

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 4 elements or b does not have 4 ("first", "second" in the
        message).
    """
    return _meet_planes(a, b)


def join_point_line(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Plane A = X ∧ L through a point and a line.

    Parameters
    ----------
    a : array_like, shape (4,)
        Homogeneous 3D point X.
    b : array_like, shape (6,)
        Plücker line L.

    Returns
    -------
    A : ndarray, shape (4,)
        Homogeneous plane (zero if X lies on L).

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 4 elements or b does not have 6 ("first", "second" in the
        message).
    """
    return _join_point_line(a, b)


def meet_line_plane(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Point X = A ∩ L of a line and a plane.

    Parameters
    ----------
    a : array_like, shape (6,)
        Plücker line L.
    b : array_like, shape (4,)
        Plane A.

    Returns
    -------
    X : ndarray, shape (4,)
        Homogeneous point (zero if L lies in A).

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 6 elements or b does not have 4 ("first", "second" in the
        message).
    """
    return _meet_line_plane(a, b)


def _unary(name: str, nin: int, nout: int,
           shape: tuple[int, ...]) -> Callable[[ArrayLike], NDArray[np.float64]]:
    f = fn(name, None, c_double_p, c_double_p)

    def call(a: ArrayLike) -> NDArray[np.float64]:
        a, out = vec(a, nin), np.empty(nout)
        f(ptr(a), ptr(out))
        return out.reshape(shape)

    return call


_line_dual = _unary("po_line_dual", 6, 6, (6,))
_join_matrix_point = _unary("po_join_matrix_point", 4, 24, (6, 4))
_join_matrix_line = _unary("po_join_matrix_line", 6, 16, (4, 4))
_skew = _unary("po_skew", 3, 9, (3, 3))


def line_dual(a: ArrayLike) -> NDArray[np.float64]:
    """Dual line L̄ = (L4, L5, L6, L1, L2, L3).

    Parameters
    ----------
    a : array_like, shape (6,)
        Plücker line L.

    Returns
    -------
    Lbar : ndarray, shape (6,)
        The dual line (moment and direction parts swapped).

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 6 elements.
    """
    return _line_dual(a)


def join_matrix_point(a: ArrayLike) -> NDArray[np.float64]:
    """A(X), 6×4: X ∧ Y = A(X) Y.

    Parameters
    ----------
    a : array_like, shape (4,)
        Homogeneous 3D point X.

    Returns
    -------
    A : ndarray, shape (6, 4)
        The join matrix of X, row-major.

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 4 elements.
    """
    return _join_matrix_point(a)


def join_matrix_line(a: ArrayLike) -> NDArray[np.float64]:
    """B(L), 4×4 as printed in EN §2.

    Parameters
    ----------
    a : array_like, shape (6,)
        Plücker line L.

    Returns
    -------
    B : ndarray, shape (4, 4)
        The matrix B(L), row-major: X ∧ L = −B(L) X, A ∩ L = −B(L̄) A.

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 6 elements.
    """
    return _join_matrix_line(a)


def skew(a: ArrayLike) -> NDArray[np.float64]:
    """Skew-symmetric S(x) with S(x) y = x × y.

    Parameters
    ----------
    a : array_like, shape (3,)
        The 3-vector x.

    Returns
    -------
    S : ndarray, shape (3, 3)
        S(x), row-major.

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 3 elements.
    """
    return _skew(a)


_plucker = fn("po_line_plucker", ctypes.c_double, c_double_p)


def line_plucker(L: ArrayLike) -> float:
    """Plücker condition L1·L4 + L2·L5 + L3·L6 (zero for a valid line).

    Parameters
    ----------
    L : array_like, shape (6,)
        Plücker 6-vector (L_h ; L_0).

    Returns
    -------
    float
        L_h · L_0 (not normalised: it scales with ‖L‖²).

    Raises
    ------
    porient.InvalidArgumentError
        L does not have 6 elements.
    """
    return float(_plucker(ptr(vec(L, 6))))


_normalize = fn("po_normalize", c_int, c_size, c_double_p)
_normalize_e = fn("po_normalize_euclidean", c_int, c_size, c_double_p)


def normalize(v: ArrayLike) -> NDArray[np.float64]:
    """Spherically normalised copy v/‖v‖; raises DegenerateError for v = 0.

    Parameters
    ----------
    v : array_like
        Homogeneous vector of any length (flattened).

    Returns
    -------
    ndarray, shape (n,)
        v/‖v‖, a new array (v is not changed).

    Raises
    ------
    porient.DegenerateError
        v = 0.
    porient.NonFiniteError
        v has a NaN or infinite element.
    porient.InvalidArgumentError
        v is empty or has more than 64 elements.
    """
    a = np.array(v, dtype=np.float64).reshape(-1)
    check(_normalize(a.size, ptr(a)), "normalize", (("v", a),))
    return a


def normalize_euclidean(v: ArrayLike) -> NDArray[np.float64]:
    """Copy with last coordinate 1; raises DegenerateError for an element at infinity.

    Parameters
    ----------
    v : array_like
        Homogeneous vector of any length (flattened).

    Returns
    -------
    ndarray, shape (n,)
        v / v[-1], a new array.

    Raises
    ------
    porient.DegenerateError
        v[-1] = 0 (relative to ‖v‖): an element at infinity.
    porient.NonFiniteError
        v has a NaN or infinite element.
    porient.InvalidArgumentError
        v is empty or has more than 64 elements.
    """
    a = np.array(v, dtype=np.float64).reshape(-1)
    check(_normalize_e(a.size, ptr(a)), "normalize_euclidean", (("v", a),))
    return a


def _incidence(name: str, na: int,
               nb: int) -> Callable[[ArrayLike, ArrayLike, float], bool]:
    f = fn(name, c_int, c_double_p, c_double_p, ctypes.c_double)

    def call(a: ArrayLike, b: ArrayLike, tol: float = 1e-12) -> bool:
        return bool(f(ptr(vec(a, na)), ptr(vec(b, nb)), float(tol)))

    return call


_incident_point_line2 = _incidence("po_incident_point_line2", 3, 3)
_incident_point_plane = _incidence("po_incident_point_plane", 4, 4)
_incident_point_line3 = _incidence("po_incident_point_line3", 4, 6)
_lines_intersect = _incidence("po_lines_intersect", 6, 6)


def incident_point_line2(a: ArrayLike, b: ArrayLike, tol: float = 1e-12) -> bool:
    """True if |xᵀl|/(‖x‖‖l‖) ≤ tol.

    Parameters
    ----------
    a : array_like, shape (3,)
        Homogeneous 2D point x.
    b : array_like, shape (3,)
        Homogeneous 2D line l.
    tol : float, optional
        Tolerance on the normalised (scale-free) residual.

    Returns
    -------
    bool
        Whether the normalised residual is at most tol.

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 3 elements or b does not have 3.
    """
    return _incident_point_line2(a, b, tol)


def incident_point_plane(a: ArrayLike, b: ArrayLike, tol: float = 1e-12) -> bool:
    """True if |XᵀA|/(‖X‖‖A‖) ≤ tol.

    Parameters
    ----------
    a : array_like, shape (4,)
        Homogeneous 3D point X.
    b : array_like, shape (4,)
        Plane A.
    tol : float, optional
        Tolerance on the normalised (scale-free) residual.

    Returns
    -------
    bool
        Whether the normalised residual is at most tol.

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 4 elements or b does not have 4.
    """
    return _incident_point_plane(a, b, tol)


def incident_point_line3(a: ArrayLike, b: ArrayLike, tol: float = 1e-12) -> bool:
    """True if ‖X ∧ L‖/(‖X‖‖L‖) ≤ tol.

    Parameters
    ----------
    a : array_like, shape (4,)
        Homogeneous 3D point X.
    b : array_like, shape (6,)
        Plücker line L.
    tol : float, optional
        Tolerance on the normalised (scale-free) residual.

    Returns
    -------
    bool
        Whether the normalised residual is at most tol.

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 4 elements or b does not have 6.
    """
    return _incident_point_line3(a, b, tol)


def lines_intersect(a: ArrayLike, b: ArrayLike, tol: float = 1e-12) -> bool:
    """True if |LᵀM̄|/(‖L‖‖M‖) ≤ tol (the lines meet, or are parallel).

    Parameters
    ----------
    a : array_like, shape (6,)
        Plücker line L.
    b : array_like, shape (6,)
        Plücker line M.
    tol : float, optional
        Tolerance on the normalised (scale-free) residual.

    Returns
    -------
    bool
        Whether the normalised residual is at most tol.

    Raises
    ------
    porient.InvalidArgumentError
        a does not have 6 elements or b does not have 6.
    """
    return _lines_intersect(a, b, tol)


_cond2 = fn("po_conditioning2", c_int, c_size, c_double_p, c_double_p)
_cond3 = fn("po_conditioning3", c_int, c_size, c_double_p, c_double_p)


def conditioning2(x: ArrayLike) -> NDArray[np.float64]:
    """Hartley conditioning 3×3 T of image points (n,2)/(n,3): centroid 0, RMS distance √2.

    Parameters
    ----------
    x : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Image points, Euclidean or homogeneous (lists and float32 are converted).

    Returns
    -------
    T : ndarray, shape (3, 3)
        Similarity with T x of centroid 0 and RMS distance √2 from it, row-major.

    Raises
    ------
    porient.InvalidArgumentError
        x has another shape.
    porient.TooFewError
        n = 0, or every point is at infinity.
    porient.DegenerateError
        All points coincide.
    porient.NonFiniteError
        x has a NaN or infinite entry.
    """
    from ._lib import points2
    a = points2(x)
    T = np.empty((3, 3))
    check(_cond2(a.shape[0], ptr(a), ptr(T)), "conditioning2", (("x", a),))
    return T


def conditioning3(X: ArrayLike) -> NDArray[np.float64]:
    """Hartley conditioning 4×4 T of object points (n,3)/(n,4): centroid 0, RMS √3.

    Parameters
    ----------
    X : array_like, shape (n, 3), (n, 4) or (n, 1, 3)
        Object points, Euclidean or homogeneous.

    Returns
    -------
    T : ndarray, shape (4, 4)
        Similarity with T X of centroid 0 and RMS distance √3 from it, row-major.

    Raises
    ------
    porient.InvalidArgumentError
        X has another shape.
    porient.TooFewError
        n = 0, or every point is at infinity.
    porient.DegenerateError
        All points coincide.
    porient.NonFiniteError
        X has a NaN or infinite entry.
    """
    from ._lib import points3
    a = points3(X)
    T = np.empty((4, 4))
    check(_cond3(a.shape[0], ptr(a), ptr(T)), "conditioning3", (("X", a),))
    return T


del rows
