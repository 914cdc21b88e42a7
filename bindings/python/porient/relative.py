"""EN §5.1–5.2, the calibrated pair: essential matrix, 5-point and linear estimation,
relative orientation, triangulation.

Convention: P1 = [I|0], P2 = R [I|−T] in reduced coordinates n = K⁻¹ x, E = S(T) Rᵀ and
n1ᵀ E n2 = 0. OpenCV's essential matrix is the TRANSPOSE (x2ᵀ E_cv x1 = 0): compare with
``cv2.findEssentialMat(x1, x2, ...)[0].T``; ``cv2.recoverPose`` gives the same R and
t = −R T. Image points are (n,2) Euclidean or (n,3) homogeneous arrays.
"""

from __future__ import annotations

import ctypes

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import (InvalidArgumentError, c_double_p, c_int, c_int_p, c_size, check, fn, matrix,
                   points2, ptr, same_rows, too_few, vec)

__all__ = [
    "essential_from_orientation", "essential_from_fundamental", "fundamental_from_essential",
    "essential_project", "essential_5pt", "essential_8pt", "relative_orientation",
    "triangulate", "triangulate_optimal", "triangulate_points",
]

_e_from_o = fn("po_essential_from_orientation", c_int, c_double_p, c_double_p, c_double_p)
_e_from_f = fn("po_essential_from_fundamental", c_int, c_double_p, c_double_p, c_double_p,
               c_double_p)
_f_from_e = fn("po_fundamental_from_essential", c_int, c_double_p, c_double_p, c_double_p,
               c_double_p)
_project = fn("po_essential_project", c_int, c_double_p, c_double_p)
_e5 = fn("po_essential_5pt", c_int, c_double_p, c_double_p, c_double_p, c_int_p)
_e8 = fn("po_essential_8pt", c_int, c_size, c_double_p, c_double_p, c_double_p)
_ro = fn("po_relative_orientation", c_int, c_double_p, c_size, c_double_p, c_double_p,
         c_double_p, c_double_p)
_tri = fn("po_triangulate", c_int, c_double_p, c_double_p, c_double_p, c_double_p, c_double_p)
_tri_opt = fn("po_triangulate_optimal", c_int, c_double_p, c_double_p, c_double_p, c_double_p,
              c_double_p, c_double_p, c_double_p)
_tri_n = fn("po_triangulate_points", c_int, c_double_p, c_double_p, c_size, c_double_p,
            c_double_p, c_int, c_double_p, ctypes.POINTER(c_size))


def essential_from_orientation(R: ArrayLike, T: ArrayLike) -> NDArray[np.float64]:
    """E = S(T) Rᵀ (EN (3)) for P1 = [I|0], P2 = R [I|−T]; n1ᵀ E n2 = 0.
    OpenCV's E for the same pair (t = −R T) is E.T.

    Parameters
    ----------
    R : array_like, shape (3, 3)
        Rotation of camera 2 (P2 = R [I | −T]).
    T : array_like, shape (3,)
        Base: camera 2's centre in camera 1's frame, T ≠ 0.

    Returns
    -------
    E : ndarray, shape (3, 3)
        S(T) Rᵀ, n1ᵀ E n2 = 0, row-major.

    Raises
    ------
    porient.InvalidArgumentError
        R is not (3, 3) or T does not have 3 elements.
    porient.DegenerateError
        T = 0.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    R, T, E = matrix(R, (3, 3), "R"), vec(T, 3, "T"), np.empty(9)
    check(_e_from_o(ptr(R), ptr(T), ptr(E)), "essential_from_orientation", (("R", R), ("T", T)))
    return E.reshape(3, 3)


def essential_from_fundamental(F: ArrayLike, K1: ArrayLike, K2: ArrayLike) -> NDArray[np.float64]:
    """E = K1ᵀ F K2 (F with x1ᵀ F x2 = 0).

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix with x1ᵀ F x2 = 0 (the transpose of OpenCV's), any scale.
    K1, K2 : array_like, shape (3, 3)
        Calibration matrices of images 1 and 2.

    Returns
    -------
    E : ndarray, shape (3, 3)
        K1ᵀ F K2 (not normalised), n1ᵀ E n2 = 0.

    Raises
    ------
    porient.InvalidArgumentError
        An argument is not (3, 3).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    F, K1, K2 = (matrix(a, (3, 3), s) for a, s in ((F, "F"), (K1, "K1"), (K2, "K2")))
    E = np.empty(9)
    check(_e_from_f(ptr(F), ptr(K1), ptr(K2), ptr(E)), "essential_from_fundamental",
          (("F", F), ("K1", K1), ("K2", K2)))
    return E.reshape(3, 3)


def fundamental_from_essential(E: ArrayLike, K1: ArrayLike, K2: ArrayLike) -> NDArray[np.float64]:
    """F = K1⁻ᵀ E K2⁻¹, unit Frobenius norm (x1ᵀ F x2 = 0).

    Parameters
    ----------
    E : array_like, shape (3, 3)
        Essential matrix with n1ᵀ E n2 = 0.
    K1, K2 : array_like, shape (3, 3)
        Calibration matrices of images 1 and 2.

    Returns
    -------
    F : ndarray, shape (3, 3)
        K1⁻ᵀ E K2⁻¹, unit Frobenius norm, x1ᵀ F x2 = 0.

    Raises
    ------
    porient.InvalidArgumentError
        An argument is not (3, 3).
    porient.DegenerateError
        K1 or K2 is singular, or E = 0.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    E, K1, K2 = (matrix(a, (3, 3), s) for a, s in ((E, "E"), (K1, "K1"), (K2, "K2")))
    F = np.empty(9)
    check(_f_from_e(ptr(E), ptr(K1), ptr(K2), ptr(F)), "fundamental_from_essential",
          (("E", E), ("K1", K1), ("K2", K2)))
    return F.reshape(3, 3)


def essential_project(M: ArrayLike) -> NDArray[np.float64]:
    """Nearest essential matrix U diag(1,1,0) Vᵀ of a 3×3 matrix (norm √2, largest entry
    positive).

    Parameters
    ----------
    M : array_like, shape (3, 3)
        Any 3×3 matrix, e.g. a noisy essential matrix.

    Returns
    -------
    E : ndarray, shape (3, 3)
        The nearest essential matrix (Frobenius), singular values (1, 1, 0).

    Raises
    ------
    porient.InvalidArgumentError
        M is not (3, 3).
    porient.DegenerateError
        M = 0.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    M, E = matrix(M, (3, 3), "M"), np.empty(9)
    check(_project(ptr(M), ptr(E)), "essential_project", (("M", M),))
    return E.reshape(3, 3)


def _pair(x1: ArrayLike, x2: ArrayLike,
          n: int | None = None) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    a, b = points2(x1, "x1"), points2(x2, "x2")
    same_rows(("x1", a), ("x2", b))
    if n is not None and a.shape[0] != n:
        raise InvalidArgumentError(f"x1: {a.shape[0]} points, the {n}-point solver needs "
                                   f"exactly {n}", 1)
    return a, b


def essential_5pt(x1: ArrayLike, x2: ArrayLike) -> list[NDArray[np.float64]]:
    """Essential matrices from exactly five reduced correspondences (Nistér): a list of 0…10
    (3,3) arrays, each of norm √2 with n1ᵀ E n2 = 0 (OpenCV's are their transposes).

    Parameters
    ----------
    x1, x2 : array_like, shape (5, 2), (5, 3) or (5, 1, 2)
        Corresponding points in reduced coordinates n = K⁻¹ x of images 1 and 2 (not pixels).

    Returns
    -------
    list of ndarray, shape (3, 3)
        The 0 to 10 real solutions, each with n1ᵀ E n2 = 0 and ‖E‖ = √2.

    Raises
    ------
    porient.InvalidArgumentError
        x1 or x2 has another shape, or not exactly 5 correspondences.
    porient.DegenerateError
        The points are degenerate (e.g. coincident).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    a, b = _pair(x1, x2, 5)
    E, ns = np.empty(90), c_int(0)
    check(_e5(ptr(a), ptr(b), ptr(E), ctypes.byref(ns)), "essential_5pt", (("x1", a), ("x2", b)))
    return [E[9 * k:9 * k + 9].reshape(3, 3).copy() for k in range(ns.value)]


def essential_8pt(x1: ArrayLike, x2: ArrayLike) -> NDArray[np.float64]:
    """Essential matrix from n ≥ 8 reduced correspondences: conditioned linear estimate,
    projected onto singular values (1, 1, 0).

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding points in reduced coordinates n = K⁻¹ x of images 1 and 2 (not pixels).

    Returns
    -------
    E : ndarray, shape (3, 3)
        The essential matrix, n1ᵀ E n2 = 0, singular values (1, 1, 0).

    Raises
    ------
    porient.InvalidArgumentError
        x1 or x2 has another shape, or their row counts differ.
    porient.TooFewError
        n < 8.
    porient.DegenerateError
        The correspondences do not determine E (e.g. a critical configuration).
    """
    a, b = _pair(x1, x2)
    E = np.empty(9)
    check(_e8(a.shape[0], ptr(a), ptr(b), ptr(E)), "essential_8pt", (("x1", a), ("x2", b)),
          too_few("x1", a.shape[0], 8, "the 8-point algorithm"))
    return E.reshape(3, 3)


def relative_orientation(E: ArrayLike, x1: ArrayLike,
                         x2: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(R, T) from E and n reduced correspondences: EN §5.2's three steps and cheirality.
    P2 = R [I|−T], T unit (camera 2's centre in camera 1's frame; OpenCV's t = −R T).
    Raises CheiralityError when no candidate puts more than two thirds of the points in
    front of both cameras.

    Parameters
    ----------
    E : array_like, shape (3, 3)
        Essential matrix with n1ᵀ E n2 = 0 (OpenCV's E transposed).
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding points in reduced coordinates n = K⁻¹ x of images 1 and 2 (not pixels).

    Returns
    -------
    R : ndarray, shape (3, 3)
        Rotation of camera 2 (P2 = R [I | −T]).
    T : ndarray, shape (3,)
        Unit base, camera 2's centre in camera 1's frame.

    Raises
    ------
    porient.InvalidArgumentError
        E is not (3, 3), or x1, x2 have other shapes or different row counts.
    porient.TooFewError
        n = 0.
    porient.CheiralityError
        No candidate puts more than two thirds of the points in front of both cameras.
    porient.DegenerateError
        E is not of rank 2.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    E = matrix(E, (3, 3), "E")
    a, b = _pair(x1, x2)
    R, T = np.empty(9), np.empty(3)
    check(_ro(ptr(E), a.shape[0], ptr(a), ptr(b), ptr(R), ptr(T)), "relative_orientation",
          (("E", E), ("x1", a), ("x2", b)), too_few("x1", a.shape[0], 1, "the cheirality test"))
    return R.reshape(3, 3), T


def triangulate_points(P1: ArrayLike, P2: ArrayLike, x1: ArrayLike, x2: ArrayLike,
                       optimal: bool = False) -> tuple[NDArray[np.float64], int]:
    """(X, ndegenerate): (n,4) homogeneous points (unit norm, X4 ≥ 0) of n correspondences,
    linear or optimal (Lindstrom); degenerate rows are zero and counted.

    Parameters
    ----------
    P1, P2 : array_like, shape (3, 4)
        The projection matrices of images 1 and 2.
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points in images 1 and 2, Euclidean or homogeneous; row i of x1
        corresponds to row i of x2.
    optimal : bool, optional
        Correct the points first (Lindstrom's niter2) instead of the linear solution alone.

    Returns
    -------
    X : ndarray, shape (n, 4)
        Homogeneous object points, unit norm, X4 ≥ 0; the rows of degenerate points are zero.
    ndegenerate : int
        The number of zero rows.

    Raises
    ------
    porient.InvalidArgumentError
        P1 or P2 is not (3, 4), or x1, x2 have other shapes or different row counts.
    porient.TooFewError
        n = 0.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    P1, P2 = matrix(P1, (3, 4), "P1"), matrix(P2, (3, 4), "P2")
    a, b = _pair(x1, x2)
    X, nd = np.empty((a.shape[0], 4)), c_size(0)
    check(_tri_n(ptr(P1), ptr(P2), a.shape[0], ptr(a), ptr(b), int(bool(optimal)), ptr(X),
                 ctypes.byref(nd)), "triangulate_points",
          (("P1", P1), ("P2", P2), ("x1", a), ("x2", b)))
    return X, int(nd.value)


def triangulate(P1: ArrayLike, P2: ArrayLike, x1: ArrayLike, x2: ArrayLike) -> NDArray[np.float64]:
    """Linear homogeneous triangulation: a (4,) point for one pair of image points, or (n,4)
    for (n,2)/(n,3) arrays (rows of degenerate points are zero).

    Parameters
    ----------
    P1, P2 : array_like, shape (3, 4)
        The projection matrices of images 1 and 2.
    x1, x2 : array_like, shape (2,), (3,), (n, 2), (n, 3) or (n, 1, 2)
        One pair of corresponding image points, or n pairs.

    Returns
    -------
    X : ndarray, shape (4,) or (n, 4)
        Homogeneous object point(s), unit norm, X4 ≥ 0.

    Raises
    ------
    porient.InvalidArgumentError
        P1 or P2 is not (3, 4), or x1, x2 have other shapes or different row counts.
    porient.DegenerateError
        The single point is degenerate (on the base line, or the cameras coincide).
    porient.TooFewError
        Arrays with n = 0.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    if np.ndim(x1) == 1 and np.ndim(x2) == 1:
        P1, P2 = matrix(P1, (3, 4), "P1"), matrix(P2, (3, 4), "P2")
        a, b = points2(x1, "x1")[0], points2(x2, "x2")[0]
        X = np.empty(4)
        check(_tri(ptr(P1), ptr(P2), ptr(a), ptr(b), ptr(X)), "triangulate",
              (("P1", P1), ("P2", P2), ("x1", a), ("x2", b)))
        return X
    return triangulate_points(P1, P2, x1, x2, False)[0]


def triangulate_optimal(P1: ArrayLike, P2: ArrayLike, x1: ArrayLike, x2: ArrayLike
                        ) -> NDArray[np.float64] | tuple[NDArray[np.float64], NDArray[np.float64],
                                                          NDArray[np.float64]]:
    """Optimal triangulation (Lindstrom's niter2 correction, then linear). For one pair of
    points: (X, x1c, x2c) with the corrected image points; for arrays: the (n,4) points.

    Parameters
    ----------
    P1, P2 : array_like, shape (3, 4)
        The projection matrices of images 1 and 2.
    x1, x2 : array_like, shape (2,), (3,), (n, 2), (n, 3) or (n, 1, 2)
        One pair of corresponding image points, or n pairs.

    Returns
    -------
    X : ndarray, shape (4,) or (n, 4)
        Homogeneous object point(s), unit norm, X4 ≥ 0 (for arrays: the only result).
    x1c, x2c : ndarray, shape (3,)
        For one pair: the corrected homogeneous image points, x1cᵀ F x2c = 0.

    Raises
    ------
    porient.InvalidArgumentError
        P1 or P2 is not (3, 4), or x1, x2 have other shapes or different row counts.
    porient.DegenerateError
        The single point is degenerate.
    porient.TooFewError
        Arrays with n = 0.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    if np.ndim(x1) == 1 and np.ndim(x2) == 1:
        P1, P2 = matrix(P1, (3, 4), "P1"), matrix(P2, (3, 4), "P2")
        a, b = points2(x1, "x1")[0].copy(), points2(x2, "x2")[0].copy()
        X, c1, c2 = np.empty(4), np.empty(3), np.empty(3)
        check(_tri_opt(ptr(P1), ptr(P2), ptr(a), ptr(b), ptr(X), ptr(c1), ptr(c2)),
              "triangulate_optimal", (("P1", P1), ("P2", P2), ("x1", a), ("x2", b)))
        return X, c1, c2
    return triangulate_points(P1, P2, x1, x2, True)[0]
