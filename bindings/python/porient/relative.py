"""EN §5.1–5.2, the calibrated pair: essential matrix, 5-point and linear estimation,
relative orientation, triangulation.

Convention: P1 = [I|0], P2 = R [I|−T] in reduced coordinates n = K⁻¹ x, E = S(T) Rᵀ and
n1ᵀ E n2 = 0. OpenCV's essential matrix is the TRANSPOSE (x2ᵀ E_cv x1 = 0): compare with
``cv2.findEssentialMat(x1, x2, ...)[0].T``; ``cv2.recoverPose`` gives the same R and
t = −R T. Image points are (n,2) Euclidean or (n,3) homogeneous arrays.
"""

import ctypes

import numpy as np

from ._lib import InvalidArgumentError, c_double_p, c_int, c_int_p, c_size, check, fn, matrix, \
    points2, ptr, vec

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


def essential_from_orientation(R, T):
    """E = S(T) Rᵀ (EN (3)) for P1 = [I|0], P2 = R [I|−T]; n1ᵀ E n2 = 0.
    OpenCV's E for the same pair (t = −R T) is E.T."""
    R, T, E = matrix(R, (3, 3), "R"), vec(T, 3, "T"), np.empty(9)
    check(_e_from_o(ptr(R), ptr(T), ptr(E)), "essential_from_orientation")
    return E.reshape(3, 3)


def essential_from_fundamental(F, K1, K2):
    """E = K1ᵀ F K2 (F with x1ᵀ F x2 = 0)."""
    F, K1, K2 = (matrix(a, (3, 3), s) for a, s in ((F, "F"), (K1, "K1"), (K2, "K2")))
    E = np.empty(9)
    check(_e_from_f(ptr(F), ptr(K1), ptr(K2), ptr(E)), "essential_from_fundamental")
    return E.reshape(3, 3)


def fundamental_from_essential(E, K1, K2):
    """F = K1⁻ᵀ E K2⁻¹, unit Frobenius norm (x1ᵀ F x2 = 0)."""
    E, K1, K2 = (matrix(a, (3, 3), s) for a, s in ((E, "E"), (K1, "K1"), (K2, "K2")))
    F = np.empty(9)
    check(_f_from_e(ptr(E), ptr(K1), ptr(K2), ptr(F)), "fundamental_from_essential")
    return F.reshape(3, 3)


def essential_project(M):
    """Nearest essential matrix U diag(1,1,0) Vᵀ of a 3×3 matrix (norm √2, largest entry
    positive)."""
    M, E = matrix(M, (3, 3), "M"), np.empty(9)
    check(_project(ptr(M), ptr(E)), "essential_project")
    return E.reshape(3, 3)


def _pair(x1, x2, n=None):
    a, b = points2(x1, "x1"), points2(x2, "x2")
    if a.shape != b.shape:
        raise InvalidArgumentError(f"x1 {a.shape} and x2 {b.shape} differ", 1)
    if n is not None and a.shape[0] != n:
        raise InvalidArgumentError(f"exactly {n} correspondences needed, got {a.shape[0]}", 1)
    return a, b


def essential_5pt(x1, x2):
    """Essential matrices from exactly five reduced correspondences (Nistér): a list of 0…10
    (3,3) arrays, each of norm √2 with n1ᵀ E n2 = 0 (OpenCV's are their transposes)."""
    a, b = _pair(x1, x2, 5)
    E, ns = np.empty(90), c_int(0)
    check(_e5(ptr(a), ptr(b), ptr(E), ctypes.byref(ns)), "essential_5pt")
    return [E[9 * k:9 * k + 9].reshape(3, 3).copy() for k in range(ns.value)]


def essential_8pt(x1, x2):
    """Essential matrix from n ≥ 8 reduced correspondences: conditioned linear estimate,
    projected onto singular values (1, 1, 0)."""
    a, b = _pair(x1, x2)
    E = np.empty(9)
    check(_e8(a.shape[0], ptr(a), ptr(b), ptr(E)), "essential_8pt")
    return E.reshape(3, 3)


def relative_orientation(E, x1, x2):
    """(R, T) from E and n reduced correspondences: EN §5.2's three steps and cheirality.
    P2 = R [I|−T], T unit (camera 2's centre in camera 1's frame; OpenCV's t = −R T).
    Raises CheiralityError when no candidate puts more than two thirds of the points in
    front of both cameras."""
    E = matrix(E, (3, 3), "E")
    a, b = _pair(x1, x2)
    R, T = np.empty(9), np.empty(3)
    check(_ro(ptr(E), a.shape[0], ptr(a), ptr(b), ptr(R), ptr(T)), "relative_orientation")
    return R.reshape(3, 3), T


def triangulate_points(P1, P2, x1, x2, optimal=False):
    """(X, ndegenerate): (n,4) homogeneous points (unit norm, X4 ≥ 0) of n correspondences,
    linear or optimal (Lindstrom); degenerate rows are zero and counted."""
    P1, P2 = matrix(P1, (3, 4), "P1"), matrix(P2, (3, 4), "P2")
    a, b = _pair(x1, x2)
    X, nd = np.empty((a.shape[0], 4)), c_size(0)
    check(_tri_n(ptr(P1), ptr(P2), a.shape[0], ptr(a), ptr(b), int(bool(optimal)), ptr(X),
                 ctypes.byref(nd)), "triangulate_points")
    return X, int(nd.value)


def triangulate(P1, P2, x1, x2):
    """Linear homogeneous triangulation: a (4,) point for one pair of image points, or (n,4)
    for (n,2)/(n,3) arrays (rows of degenerate points are zero)."""
    if np.ndim(x1) == 1 and np.ndim(x2) == 1:
        P1, P2 = matrix(P1, (3, 4), "P1"), matrix(P2, (3, 4), "P2")
        a, b = points2(x1, "x1")[0], points2(x2, "x2")[0]
        X = np.empty(4)
        check(_tri(ptr(P1), ptr(P2), ptr(a), ptr(b), ptr(X)), "triangulate")
        return X
    return triangulate_points(P1, P2, x1, x2, False)[0]


def triangulate_optimal(P1, P2, x1, x2):
    """Optimal triangulation (Lindstrom's niter2 correction, then linear). For one pair of
    points: (X, x1c, x2c) with the corrected image points; for arrays: the (n,4) points."""
    if np.ndim(x1) == 1 and np.ndim(x2) == 1:
        P1, P2 = matrix(P1, (3, 4), "P1"), matrix(P2, (3, 4), "P2")
        a, b = points2(x1, "x1")[0].copy(), points2(x2, "x2")[0].copy()
        X, c1, c2 = np.empty(4), np.empty(3), np.empty(3)
        check(_tri_opt(ptr(P1), ptr(P2), ptr(a), ptr(b), ptr(X), ptr(c1), ptr(c2)),
              "triangulate_optimal")
        return X, c1, c2
    return triangulate_points(P1, P2, x1, x2, True)[0]
