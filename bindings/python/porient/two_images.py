"""EN §5.1–5.2: the fundamental matrix of an image pair, x1ᵀ F x2 = 0 (DE (17)).

This F is the TRANSPOSE of Hartley & Zisserman's and OpenCV's (x2ᵀ F_cv x1 = 0): compare
with ``cv2.findFundamentalMat(x1, x2)[0].T``. Image points are (n,2) Euclidean or (n,3)
homogeneous arrays; matrices come back as (3,3) / (3,4) numpy arrays.
"""

import ctypes

import numpy as np

from ._lib import InvalidArgumentError, c_double_p, c_int, c_int_p, c_size, check, fn, matrix, \
    points2, ptr, vec

__all__ = [
    "fundamental_from_projections", "fundamental_from_orientation",
    "epipoles_from_fundamental", "epipoles_from_projections", "epipolar_line1",
    "epipolar_line2", "cameras_from_fundamental", "sampson_distance",
    "symmetric_epipolar_distance", "fundamental_8pt", "fundamental_7pt",
    "focal_lengths_from_fundamental",
]

_f_from_p = fn("po_fundamental_from_projections", c_int, c_double_p, c_double_p, c_double_p)
_f_from_o = fn("po_fundamental_from_orientation", c_int, c_double_p, c_double_p, c_double_p,
               c_double_p, c_double_p, c_double_p)
_ep_f = fn("po_epipoles_from_fundamental", c_int, c_double_p, c_double_p, c_double_p)
_ep_p = fn("po_epipoles_from_projections", c_int, c_double_p, c_double_p, c_double_p,
           c_double_p)
_line1 = fn("po_epipolar_line1", c_int, c_double_p, c_double_p, c_double_p)
_line2 = fn("po_epipolar_line2", c_int, c_double_p, c_double_p, c_double_p)
_cams = fn("po_cameras_from_fundamental", c_int, c_double_p, c_double_p, c_double_p)
_sampson = fn("po_sampson_distance", c_int, c_double_p, c_double_p, c_double_p, c_double_p)
_symm = fn("po_symmetric_epipolar_distance", c_int, c_double_p, c_double_p, c_double_p,
           c_double_p)
_f8 = fn("po_fundamental_8pt", c_int, c_size, c_double_p, c_double_p, c_double_p)
_f7 = fn("po_fundamental_7pt", c_int, c_double_p, c_double_p, c_double_p, c_int_p)
_focal = fn("po_focal_lengths_from_fundamental", c_int, c_double_p, c_double_p, c_double_p,
            c_double_p, c_double_p)


def fundamental_from_projections(P1, P2):
    """F (3,3, unit norm) of two cameras by the determinant form of EN §5.1; x1ᵀ F x2 = 0
    (OpenCV's / Hartley–Zisserman's F is F.T)."""
    P1, P2, F = matrix(P1, (3, 4), "P1"), matrix(P2, (3, 4), "P2"), np.empty(9)
    check(_f_from_p(ptr(P1), ptr(P2), ptr(F)), "fundamental_from_projections")
    return F.reshape(3, 3)


def fundamental_from_orientation(K1, R1, K2, R2, T):
    """F = K1⁻ᵀ R1 S(T) R2ᵀ K2⁻¹ (EN (3)) for P1 = K1 R1 [I|0], P2 = K2 R2 [I|−T];
    unit norm, x1ᵀ F x2 = 0 (OpenCV's F is F.T)."""
    args = [matrix(a, (3, 3), s) for a, s in ((K1, "K1"), (R1, "R1"), (K2, "K2"), (R2, "R2"))]
    args.append(vec(T, 3, "T"))
    F = np.empty(9)
    check(_f_from_o(*(ptr(a) for a in args), ptr(F)), "fundamental_from_orientation")
    return F.reshape(3, 3)


def epipoles_from_fundamental(F):
    """(e1, e2): unit null vectors with e1ᵀ F = 0 (image 1) and F e2 = 0 (image 2)."""
    F, e1, e2 = matrix(F, (3, 3), "F"), np.empty(3), np.empty(3)
    check(_ep_f(ptr(F), ptr(e1), ptr(e2)), "epipoles_from_fundamental")
    return e1, e2


def epipoles_from_projections(P1, P2):
    """(e1, e2) = (P1 X02, P2 X01): the images of the other camera's centre, unit norm."""
    P1, P2, e1, e2 = matrix(P1, (3, 4), "P1"), matrix(P2, (3, 4), "P2"), np.empty(3), np.empty(3)
    check(_ep_p(ptr(P1), ptr(P2), ptr(e1), ptr(e2)), "epipoles_from_projections")
    return e1, e2


def _lines(f, F, x, what):
    F, x = matrix(F, (3, 3), "F"), points2(x)
    out = np.empty_like(x)
    for i in range(x.shape[0]):
        check(f(ptr(F), ptr(x[i]), ptr(out[i])), what)
    return out


def epipolar_line1(F, x2):
    """Epipolar lines l1 = F x2 in image 1 of the points x2 ((n,2)/(n,3) -> (n,3))."""
    return _lines(_line1, F, x2, "epipolar_line1")


def epipolar_line2(F, x1):
    """Epipolar lines l2 = Fᵀ x1 in image 2 of the points x1 ((n,2)/(n,3) -> (n,3))."""
    return _lines(_line2, F, x1, "epipolar_line2")


def cameras_from_fundamental(F):
    """Canonical cameras (P1, P2) = ([I|0], [S(e2) Fᵀ | e2]), each (3,4)."""
    F, P1, P2 = matrix(F, (3, 3), "F"), np.empty(12), np.empty(12)
    check(_cams(ptr(F), ptr(P1), ptr(P2)), "cameras_from_fundamental")
    return P1.reshape(3, 4), P2.reshape(3, 4)


def _dist(f, F, x1, x2, what):
    F, x1, x2 = matrix(F, (3, 3), "F"), points2(x1, "x1"), points2(x2, "x2")
    if x1.shape != x2.shape:
        raise InvalidArgumentError("x1 and x2 must have the same number of points", 1)
    d = np.empty(x1.shape[0])
    out = ctypes.c_double()
    for i in range(x1.shape[0]):
        check(f(ptr(F), ptr(x1[i]), ptr(x2[i]), ctypes.byref(out)), what)
        d[i] = out.value
    return d


def sampson_distance(F, x1, x2):
    """Sampson distances (pixels, (n,)) of correspondences; squared they equal
    cv2.sampsonDistance with OpenCV's F = F.T."""
    return _dist(_sampson, F, x1, x2, "sampson_distance")


def symmetric_epipolar_distance(F, x1, x2):
    """√(d(x1, F x2)² + d(x2, Fᵀ x1)²) per correspondence (pixels, (n,))."""
    return _dist(_symm, F, x1, x2, "symmetric_epipolar_distance")


def _pair(x1, x2):
    x1, x2 = points2(x1, "x1"), points2(x2, "x2")
    if x1.shape != x2.shape:
        raise InvalidArgumentError("x1 and x2 must have the same number of points", 1)
    return x1, x2


def fundamental_8pt(x1, x2):
    """F (3,3) from n ≥ 8 correspondences (conditioned 8-point, rank 2); x1ᵀ F x2 = 0.
    OpenCV's cv2.findFundamentalMat(x1, x2, cv2.FM_8POINT) returns F.T (up to scale)."""
    x1, x2 = _pair(x1, x2)
    F = np.empty(9)
    check(_f8(x1.shape[0], ptr(x1), ptr(x2), ptr(F)), "fundamental_8pt")
    return F.reshape(3, 3)


def fundamental_7pt(x1, x2):
    """List of 1 or 3 solutions F (3,3) from exactly 7 correspondences; x1ᵀ F x2 = 0."""
    x1, x2 = _pair(x1, x2)
    if x1.shape[0] != 7:
        raise InvalidArgumentError("fundamental_7pt needs exactly 7 correspondences", 1)
    F, n = np.empty(27), ctypes.c_int(0)
    check(_f7(ptr(x1), ptr(x2), ptr(F), ctypes.byref(n)), "fundamental_7pt")
    return [F[9 * k:9 * k + 9].reshape(3, 3).copy() for k in range(n.value)]


def focal_lengths_from_fundamental(F, pp1, pp2):
    """(f1, f2), the principal distances (pixels) by Bougnoux's formula, for zero skew and
    unit aspect, principal points pp1, pp2 (x, y) in pixels."""
    F, pp1, pp2 = matrix(F, (3, 3), "F"), vec(pp1, 2, "pp1"), vec(pp2, 2, "pp2")
    f1, f2 = ctypes.c_double(), ctypes.c_double()
    check(_focal(ptr(F), ptr(pp1), ptr(pp2), ctypes.byref(f1), ctypes.byref(f2)),
          "focal_lengths_from_fundamental")
    return f1.value, f2.value
