"""One image (EN §3–4, DE §3): projection of points and lines, rays and planes,
coordinate planes, the DLT from points, lines and both, and P → K, R, X0.

Conventions: P = λ K R [I | −X0] (3×4), Plücker lines L = X ∧ Y = (X4·Y − Y4·X ; X × Y);
see include/porient/one_image.h.
"""

import ctypes

import numpy as np

from ._lib import (InvalidArgumentError, c_double_p, c_int, c_size, check, fn, matrix, mat, points2,
                   points3, ptr, rows, vec)

__all__ = [
    "compose_krx", "project_points", "projection_centre", "line_projection_matrix",
    "project_line", "projection_ray", "projection_plane", "coordinate_planes",
    "line_conditions", "dlt", "dlt_lines", "dlt_points_lines", "refine_projection",
    "decompose_krx",
    "decompose_krx_ex", "KRX_PHOTOGRAMMETRIC",
]

KRX_PHOTOGRAMMETRIC = 1

_compose = fn("po_compose_krx", None, c_double_p, c_double_p, c_double_p, c_double_p)
_project = fn("po_project_points", None, c_double_p, c_size, c_double_p, c_double_p)
_centre = fn("po_projection_centre", c_int, c_double_p, c_double_p)
_pbar = fn("po_line_projection_matrix", None, c_double_p, c_double_p)
_pline = fn("po_project_line", None, c_double_p, c_double_p, c_double_p)
_ray = fn("po_projection_ray", None, c_double_p, c_double_p, c_double_p)
_plane = fn("po_projection_plane", None, c_double_p, c_double_p, c_double_p)
_cplanes = fn("po_coordinate_planes", None, c_double_p, c_double_p, c_double_p, c_double_p)
_lcond = fn("po_line_conditions", None, c_double_p, c_double_p, c_double_p, c_double_p)
_dlt = fn("po_dlt", c_int, c_size, c_double_p, c_double_p, c_double_p)
_dlt_lines = fn("po_dlt_lines", c_int, c_size, c_double_p, c_double_p, c_double_p)
_dlt_pl = fn("po_dlt_points_lines", c_int, c_size, c_double_p, c_double_p, c_size,
             c_double_p, c_double_p, c_double_p, c_double_p)
_refine = fn("po_refine_projection", c_int, c_size, c_double_p, c_double_p, c_double_p)
_decomp = fn("po_decompose_krx", c_int, c_double_p, c_double_p, c_double_p, c_double_p)
_decomp_ex = fn("po_decompose_krx_ex", c_int, c_double_p, ctypes.c_uint, c_double_p,
                c_double_p, c_double_p, c_double_p)


def _P(P):
    return mat(P, 3, 4, "P")


def _call_P(f, P, inputs, shapes, name=None):
    """The outputs of f(P, *inputs, *outputs) (one array, or a tuple of them), new arrays of
    the given shapes; the status checked when f has one (name given). P and the inputs are
    converted by the caller, in argument order."""
    outs = [np.empty(shape) for shape in shapes]
    status = f(ptr(P), *map(ptr, inputs), *map(ptr, outs))
    if name:
        check(status, name)
    return outs[0] if len(outs) == 1 else tuple(outs)


def compose_krx(K, R, X0):
    """P = K R [I | −X0] (DE (7))."""
    P = np.empty((3, 4))
    K, R = matrix(K, (3, 3), "K"), matrix(R, (3, 3), "R")
    _compose(ptr(K), ptr(R), ptr(vec(X0, 3, "X0")), ptr(P))
    return P


def project_points(P, X):
    """Homogeneous image points x = P X (n,3), unnormalised, of object points (n,3)/(n,4)."""
    X = points3(X)
    x = np.empty((X.shape[0], 3))
    _project(ptr(_P(P)), X.shape[0], ptr(X), ptr(x))
    return x


def projection_centre(P):
    """Homogeneous centre X0 (unit norm, X0[3] ≥ 0) with P X0 = 0."""
    return _call_P(_centre, _P(P), [], [4], "projection_centre")


def line_projection_matrix(P):
    """P̄ (3×6), rows 2∧3, 3∧1, 1∧2: P̄ (X ∧ Y) = (P X) × (P Y)."""
    return _call_P(_pbar, _P(P), [], [(3, 6)])


def project_line(P, L):
    """Image line l = P̄ L of a Plücker line L (6,)."""
    return _call_P(_pline, _P(P), [vec(L, 6, "L")], [3])


def projection_ray(P, x):
    """Plücker line of the projection ray of the image point x (the dual of P̄ᵀ x)."""
    return _call_P(_ray, _P(P), [points2(x)[0].copy()], [6])


def projection_plane(P, l):
    """Projection plane A = Pᵀ l of the image line l."""
    return _call_P(_plane, _P(P), [vec(l, 3, "l")], [4])


def coordinate_planes(P, x):
    """(A, B) = (u'·3 − w'·1, v'·3 − w'·2) of the image point x, DE (10)."""
    return _call_P(_cplanes, _P(P), [points2(x)[0].copy()], [4, 4])


def line_conditions(P, l):
    """(Ā, B̄) = (a'·3̄ − c'·1̄, b'·3̄ − c'·2̄) of the image line l, DE (12)."""
    return _call_P(_lcond, _P(P), [vec(l, 3, "l")], [6, 6])


def dlt(x, X):
    """P (3×4, ‖P‖ = 1) from n ≥ 6 image points (n,2)/(n,3) and object points (n,3)/(n,4):
    Hartley-conditioned DLT with full-SVD accuracy."""
    x, X = points2(x, "image points"), points3(X)
    if x.shape[0] != X.shape[0]:
        raise InvalidArgumentError("x and X must have the same number of rows", 1)
    P = np.empty((3, 4))
    check(_dlt(x.shape[0], ptr(x), ptr(X), ptr(P)), "dlt")
    return P


def dlt_lines(l, L):
    """P from n ≥ 9 image lines (n,3) and Plücker object lines (n,6)."""
    l, L = rows(l, 3, "image lines"), rows(L, 6, "object lines")
    if l.shape[0] != L.shape[0]:
        raise InvalidArgumentError("l and L must have the same number of rows", 1)
    P = np.empty((3, 4))
    check(_dlt_lines(l.shape[0], ptr(l), ptr(L), ptr(P)), "dlt_lines")
    return P


def dlt_points_lines(x, X, l, Y, Z, w=None):
    """P from points x ↔ X and image lines l with two object points Y, Z of each 3D line
    (lᵀ P Y = lᵀ P Z = 0); w optional per-line weights σ_point/σ_line."""
    if x is None or len(x) == 0:
        x, X = np.zeros((0, 3)), np.zeros((0, 4))
    else:
        x, X = points2(x, "image points"), points3(X)
    if l is None or len(l) == 0:
        l, YZ = np.zeros((0, 3)), np.zeros((0, 8))
    else:
        l = rows(l, 3, "image lines")
        YZ = np.ascontiguousarray(np.hstack([points3(Y), points3(Z)]))
    if x.shape[0] != X.shape[0] or l.shape[0] != YZ.shape[0]:
        raise InvalidArgumentError("row counts do not match", 1)
    wv = None if w is None else vec(w, l.shape[0], "w")
    P = np.empty((3, 4))
    check(_dlt_pl(x.shape[0], ptr(x) if x.size else None, ptr(X) if X.size else None,
                  l.shape[0], ptr(l) if l.size else None, ptr(YZ) if YZ.size else None,
                  ptr(wv), ptr(P)), "dlt_points_lines")
    return P


def refine_projection(x, X, P):
    """P minimising the reprojection error from the start P (Levenberg-Marquardt)."""
    x, X, Q = points2(x, "image points"), points3(X), _P(P)
    if x.shape[0] != X.shape[0]:
        raise InvalidArgumentError("x and X must have the same number of rows", 1)
    check(_refine(x.shape[0], ptr(x), ptr(X), ptr(Q)), "refine_projection")
    return Q


def decompose_krx(P):
    """(K, R, X0) with P = λ K R [I | −X0], K33 = 1, K11, K22 > 0, det R = +1."""
    return _call_P(_decomp, _P(P), [], [(3, 3), (3, 3), 3], "decompose_krx")


def decompose_krx_ex(P, photogrammetric=False):
    """(K, R, X0, λ); photogrammetric=True gives c < 0 (K11, K22 < 0) and
    R' = diag(−1, −1, 1) R, the camera looking along −z."""
    K, R, X0, lam = np.empty((3, 3)), np.empty((3, 3)), np.empty(3), ctypes.c_double()
    check(_decomp_ex(ptr(_P(P)), KRX_PHOTOGRAMMETRIC if photogrammetric else 0, ptr(K),
                     ptr(R), ptr(X0), ctypes.byref(lam)), "decompose_krx_ex")
    return K, R, X0, lam.value
