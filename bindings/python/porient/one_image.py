"""One image (EN §3–4, DE §3): projection of points and lines, rays and planes,
coordinate planes, the DLT from points, lines and both, and P → K, R, X0.

Conventions: P = λ K R [I | −X0] (3×4), Plücker lines L = X ∧ Y = (X4·Y − Y4·X ; X × Y);
see include/porient/one_image.h.
"""

from __future__ import annotations

import ctypes
from typing import Any, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import (InvalidArgumentError, c_double_p, c_int, c_size, check, fn, matrix, mat, points2,
                   points3, ptr, rows, same_rows, too_few, vec)

__all__ = [
    "compose_krx", "project_points", "projection_centre", "line_projection_matrix",
    "project_line", "projection_ray", "projection_plane", "coordinate_planes",
    "line_conditions", "dlt", "dlt_lines", "dlt_points_lines", "dlt_points_lines_vce",
    "refine_projection",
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
_dlt_pl_vce = fn("po_dlt_points_lines_vce", c_int, c_size, c_double_p, c_double_p, c_size,
                 c_double_p, c_double_p, c_double_p, c_double_p)
_refine = fn("po_refine_projection", c_int, c_size, c_double_p, c_double_p, c_double_p)
_decomp = fn("po_decompose_krx", c_int, c_double_p, c_double_p, c_double_p, c_double_p)
_decomp_ex = fn("po_decompose_krx_ex", c_int, c_double_p, ctypes.c_uint, c_double_p,
                c_double_p, c_double_p, c_double_p)


def _P(P: ArrayLike) -> NDArray[np.float64]:
    return mat(P, 3, 4, "P")


def _call_P(f: Any, P: NDArray[np.float64], inputs: Sequence[NDArray[np.float64]],
            shapes: Sequence[Any], name: str | None = None) -> Any:
    """The outputs of f(P, *inputs, *outputs) (one array, or a tuple of them), new arrays of
    the given shapes; the status checked when f has one (name given). P and the inputs are
    converted by the caller, in argument order."""
    outs = [np.empty(shape) for shape in shapes]
    status = f(ptr(P), *map(ptr, inputs), *map(ptr, outs))
    if name:
        check(status, name)
    return outs[0] if len(outs) == 1 else tuple(outs)


def compose_krx(K: ArrayLike, R: ArrayLike, X0: ArrayLike) -> NDArray[np.float64]:
    """P = K R [I | −X0] (DE (7)).

    Parameters
    ----------
    K : array_like, shape (3, 3)
        Calibration matrix.
    R : array_like, shape (3, 3)
        Rotation world → camera.
    X0 : array_like, shape (3,)
        Projection centre in world coordinates.

    Returns
    -------
    P : ndarray, shape (3, 4)
        K R [I | −X0], row-major.

    Raises
    ------
    porient.InvalidArgumentError
        K or R is not (3, 3), or X0 does not have 3 elements.
    """
    P = np.empty((3, 4))
    K, R = matrix(K, (3, 3), "K"), matrix(R, (3, 3), "R")
    _compose(ptr(K), ptr(R), ptr(vec(X0, 3, "X0")), ptr(P))
    return P


def project_points(P: ArrayLike, X: ArrayLike) -> NDArray[np.float64]:
    """Homogeneous image points x = P X (n,3), unnormalised, of object points (n,3)/(n,4).

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, row-major, any scale.
    X : array_like, shape (n, 3), (n, 4) or (n, 1, 3)
        Object points, Euclidean or homogeneous.

    Returns
    -------
    x : ndarray, shape (n, 3)
        Homogeneous image points P X, not divided by their third coordinate.

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4), or X has another shape.
    """
    X = points3(X)
    x = np.empty((X.shape[0], 3))
    _project(ptr(_P(P)), X.shape[0], ptr(X), ptr(x))
    return x


def projection_centre(P: ArrayLike) -> NDArray[np.float64]:
    """Homogeneous centre X0 (unit norm, X0[3] ≥ 0) with P X0 = 0.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, row-major, any scale.

    Returns
    -------
    X0 : ndarray, shape (4,)
        Homogeneous centre, ‖X0‖ = 1, X0[3] ≥ 0 (X0[3] = 0: camera at infinity).

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4).
    porient.DegenerateError
        rank P < 3: no unique centre.
    porient.NonFiniteError
        P has a NaN or infinite entry.
    """
    return _call_P(_centre, _P(P), [], [4], "projection_centre")


def line_projection_matrix(P: ArrayLike) -> NDArray[np.float64]:
    """P̄ (3×6), rows 2∧3, 3∧1, 1∧2: P̄ (X ∧ Y) = (P X) × (P Y).

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, row-major, any scale.

    Returns
    -------
    Pbar : ndarray, shape (3, 6)
        The line projection matrix, row-major, for Plücker lines in join_points3's order.

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4).
    """
    return _call_P(_pbar, _P(P), [], [(3, 6)])


def project_line(P: ArrayLike, L: ArrayLike) -> NDArray[np.float64]:
    """Image line l = P̄ L of a Plücker line L (6,).

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, row-major, any scale.
    L : array_like, shape (6,)
        Plücker object line.

    Returns
    -------
    l : ndarray, shape (3,)
        Homogeneous image line (unnormalised).

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4), or L does not have 6 elements.
    """
    return _call_P(_pline, _P(P), [vec(L, 6, "L")], [3])


def projection_ray(P: ArrayLike, x: ArrayLike) -> NDArray[np.float64]:
    """Plücker line of the projection ray of the image point x (the dual of P̄ᵀ x).

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, row-major, any scale.
    x : array_like, shape (2,) or (3,)
        One image point, Euclidean or homogeneous.

    Returns
    -------
    L : ndarray, shape (6,)
        Plücker line of the ray through the projection centre and x (unnormalised).

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4), or x is not one point.
    """
    return _call_P(_ray, _P(P), [points2(x)[0].copy()], [6])


def projection_plane(P: ArrayLike, l: ArrayLike) -> NDArray[np.float64]:
    """Projection plane A = Pᵀ l of the image line l.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, row-major, any scale.
    l : array_like, shape (3,)
        Homogeneous image line.

    Returns
    -------
    A : ndarray, shape (4,)
        Homogeneous plane through the centre whose image is l.

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4), or l does not have 3 elements.
    """
    return _call_P(_plane, _P(P), [vec(l, 3, "l")], [4])


def coordinate_planes(P: ArrayLike,
                      x: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(A, B) = (u'·3 − w'·1, v'·3 − w'·2) of the image point x, DE (10).

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, row-major, any scale.
    x : array_like, shape (2,) or (3,)
        One image point, Euclidean or homogeneous.

    Returns
    -------
    A, B : ndarray, shape (4,)
        The two planes through the projection ray of x = (u', v', w'); 1, 2, 3 the rows of P.

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4), or x is not one point.
    """
    return _call_P(_cplanes, _P(P), [points2(x)[0].copy()], [4, 4])


def line_conditions(P: ArrayLike, l: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(Ā, B̄) = (a'·3̄ − c'·1̄, b'·3̄ − c'·2̄) of the image line l, DE (12).

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, row-major, any scale.
    l : array_like, shape (3,)
        Homogeneous image line.

    Returns
    -------
    Abar, Bbar : ndarray, shape (6,)
        Two dual Plücker lines: an object line L projects onto l = (a', b', c') iff
        Āᵀ L = B̄ᵀ L = 0 (1̄, 2̄, 3̄ the rows of P̄).

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4), or l does not have 3 elements.
    """
    return _call_P(_lcond, _P(P), [vec(l, 3, "l")], [6, 6])


def dlt(x: ArrayLike, X: ArrayLike) -> NDArray[np.float64]:
    """P (3×4, ‖P‖ = 1) from n ≥ 6 image points (n,2)/(n,3) and object points (n,3)/(n,4):
    Hartley-conditioned DLT with full-SVD accuracy.

    Parameters
    ----------
    x : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Image points, Euclidean or homogeneous (pixels, or the units of P).
    X : array_like, shape (n, 3), (n, 4) or (n, 1, 3)
        Object points, Euclidean or homogeneous.

    Returns
    -------
    P : ndarray, shape (3, 4)
        The projection matrix, Frobenius norm 1, x ≅ P X.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape, or the row counts differ.
    porient.TooFewError
        Fewer than 6 correspondences.
    porient.DegenerateError
        The configuration does not determine P (e.g. all object points on a plane, a
        rank-deficient system).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    x, X = points2(x, "x"), points3(X, "X")
    same_rows(("x", x), ("X", X))
    P = np.empty((3, 4))
    check(_dlt(x.shape[0], ptr(x), ptr(X), ptr(P)), "dlt", (("x", x), ("X", X)),
          too_few("x", x.shape[0], 6, "the DLT"))
    return P


def dlt_lines(l: ArrayLike, L: ArrayLike) -> NDArray[np.float64]:
    """P from n ≥ 9 image lines (n,3) and Plücker object lines (n,6).

    Parameters
    ----------
    l : array_like, shape (n, 3)
        Homogeneous image lines.
    L : array_like, shape (n, 6)
        Plücker object lines, row i the line whose image is l[i].

    Returns
    -------
    P : ndarray, shape (3, 4)
        The projection matrix, Frobenius norm 1.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape, or the row counts differ.
    porient.TooFewError
        Fewer than 9 line correspondences.
    porient.DegenerateError
        The configuration does not determine P (e.g. all object points on a plane, a
        rank-deficient system).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    l, L = rows(l, 3, "image lines"), rows(L, 6, "object lines")
    same_rows(("l", l), ("L", L), unit="lines")
    P = np.empty((3, 4))
    check(_dlt_lines(l.shape[0], ptr(l), ptr(L), ptr(P)), "dlt_lines", (("l", l), ("L", L)),
          too_few("l", l.shape[0], 9, "the DLT from lines", "lines"))
    return P


def _points_lines(x: ArrayLike | None, X: ArrayLike | None, l: ArrayLike | None,
                  Y: ArrayLike | None, Z: ArrayLike | None
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                             NDArray[np.float64]]:
    """x, X, l and [Y Z] (m×8) of dlt_points_lines and its VCE variant as contiguous
    arrays, the row counts checked. None or empty x (l): no points (no lines), zero-row
    arrays; X (Y, Z) of None is refused by points3."""
    if x is None or len(x) == 0:  # type: ignore[arg-type]
        x, X = np.zeros((0, 3)), np.zeros((0, 4))
    else:
        x, X = points2(x, "image points"), points3(X)  # type: ignore[arg-type]
    if l is None or len(l) == 0:  # type: ignore[arg-type]
        l, YZ = np.zeros((0, 3)), np.zeros((0, 8))
    else:
        l = rows(l, 3, "image lines")
        YZ = np.ascontiguousarray(np.hstack([points3(Y), points3(Z)]))  # type: ignore[arg-type]
    same_rows(("x", x), ("X", X))
    same_rows(("l", l), ("Y, Z", YZ), unit="lines")
    return x, X, l, YZ


def dlt_points_lines(x: ArrayLike | None, X: ArrayLike | None, l: ArrayLike | None,
                     Y: ArrayLike | None, Z: ArrayLike | None,
                     w: ArrayLike | None = None) -> NDArray[np.float64]:
    """P from points x ↔ X and image lines l with two object points Y, Z of each 3D line
    (lᵀ P Y = lᵀ P Z = 0); w optional per-line weights σ_point/σ_line.

    Parameters
    ----------
    x : array_like, shape (n, 2) or (n, 3), or None
        Image points (None or empty: lines only).
    X : array_like, shape (n, 3) or (n, 4), or None
        Object points of x.
    l : array_like, shape (m, 3), or None
        Homogeneous image lines (None or empty: points only).
    Y, Z : array_like, shape (m, 3) or (m, 4), or None
        Two object points on the 3D line of each l[i].
    w : array_like, shape (m,), optional
        Per-line weights σ_point/σ_line (default 1).

    Returns
    -------
    P : ndarray, shape (3, 4)
        The projection matrix, Frobenius norm 1.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape, or the row counts differ.
    porient.TooFewError
        Fewer than 11 constraints (2 a point, 2 a line), or fewer than 4 points and lines.
    porient.DegenerateError
        The configuration does not determine P (e.g. all object points on a plane, a
        rank-deficient system).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    x, X, l, YZ = _points_lines(x, X, l, Y, Z)
    wv = None if w is None else vec(w, l.shape[0], "w")
    P = np.empty((3, 4))
    check(_dlt_pl(x.shape[0], ptr(x) if x.size else None, ptr(X) if X.size else None,
                  l.shape[0], ptr(l) if l.size else None, ptr(YZ) if YZ.size else None,
                  ptr(wv), ptr(P)), "dlt_points_lines",
          (("x", x), ("X", X), ("l", l), ("Y, Z", YZ), ("w", wv)),
          f"x, l: {x.shape[0]} points and {l.shape[0]} lines, 2 constraints each, the DLT "
          "needs 11")
    return P


def dlt_points_lines_vce(x: ArrayLike | None, X: ArrayLike | None, l: ArrayLike | None,
                         Y: ArrayLike | None, Z: ArrayLike | None
                         ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """`porient.dlt_points_lines` with the lines' weight estimated from the data.

    Variance components (Förstner 1979): the variance factors of the points' reprojection
    errors and of the lines' point-to-line distances (pixels²) over their redundancy
    shares, the lines re-weighted by σ̂p/σ̂l until the weight settles.

    Parameters
    ----------
    x : array_like, shape (n, 2) or (n, 3), or None
        Image points (None or empty: lines only).
    X : array_like, shape (n, 3) or (n, 4), or None
        Object points of x.
    l : array_like, shape (m, 3), or None
        Image lines, each the cross product of its segment's end points (x, y, 1).
    Y, Z : array_like, shape (m, 3) or (m, 4), or None
        Two object points on the 3D line of each l[i].

    Returns
    -------
    P : ndarray, shape (3, 4)
        The projection matrix, Frobenius norm 1.
    factors : ndarray, shape (2,)
        σ̂p², σ̂l² (pixels²); one factor for both when only one kind is given.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape, or the row counts differ.
    porient.TooFewError
        Fewer than 11 constraints (2 a point, 2 a line), or fewer than 4 points and lines.
    porient.DegenerateError
        The configuration does not determine P, or a point projects to infinity.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    porient.OutOfMemoryError
        The weights could not be allocated.
    porient.UnsupportedError
        The library was built without malloc (points and lines together).
    """
    x, X, l, YZ = _points_lines(x, X, l, Y, Z)
    P, f = np.empty((3, 4)), np.empty(2)
    check(_dlt_pl_vce(x.shape[0], ptr(x) if x.size else None, ptr(X) if X.size else None,
                      l.shape[0], ptr(l) if l.size else None, ptr(YZ) if YZ.size else None,
                      ptr(P), ptr(f)), "dlt_points_lines_vce",
          (("x", x), ("X", X), ("l", l), ("Y, Z", YZ)),
          f"x, l: {x.shape[0]} points and {l.shape[0]} lines, 2 constraints each, the DLT "
          "needs 11")
    return P, f


def refine_projection(x: ArrayLike, X: ArrayLike, P: ArrayLike) -> NDArray[np.float64]:
    """P minimising the reprojection error from the start P (Levenberg-Marquardt).

    Parameters
    ----------
    x : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Image points, Euclidean or homogeneous (pixels, or the units of P).
    X : array_like, shape (n, 3), (n, 4) or (n, 1, 3)
        Object points, Euclidean or homogeneous.
    P : array_like, shape (3, 4)
        The start, e.g. of dlt.

    Returns
    -------
    P : ndarray, shape (3, 4)
        The refined projection matrix (a new array; the argument is not changed).

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape, or the row counts differ.
    porient.TooFewError
        Fewer than 6 correspondences.
    porient.DegenerateError
        The configuration does not determine P (e.g. all object points on a plane, a
        rank-deficient system).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    x, X, Q = points2(x, "x"), points3(X, "X"), _P(P)
    same_rows(("x", x), ("X", X))
    check(_refine(x.shape[0], ptr(x), ptr(X), ptr(Q)), "refine_projection",
          (("x", x), ("X", X), ("P", Q)), too_few("x", x.shape[0], 6, "the refinement"))
    return Q


def decompose_krx(P: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                         NDArray[np.float64]]:
    """(K, R, X0) with P = λ K R [I | −X0], K33 = 1, K11, K22 > 0, det R = +1.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, row-major, any scale.

    Returns
    -------
    K : ndarray, shape (3, 3)
        Calibration matrix, upper triangular, K33 = 1, K11, K22 > 0.
    R : ndarray, shape (3, 3)
        Rotation world → camera, det R = +1.
    X0 : ndarray, shape (3,)
        Projection centre.

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4).
    porient.DegenerateError
        The left 3×3 block of P is singular (camera at infinity, rank P < 3).
    porient.NonFiniteError
        P has a NaN or infinite entry.
    """
    return _call_P(_decomp, _P(P), [], [(3, 3), (3, 3), 3], "decompose_krx")


def decompose_krx_ex(P: ArrayLike, photogrammetric: bool = False
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                                float]:
    """(K, R, X0, λ); photogrammetric=True gives c < 0 (K11, K22 < 0) and
    R' = diag(−1, −1, 1) R, the camera looking along −z.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, row-major, any scale.
    photogrammetric : bool, optional
        The photogrammetric sign convention (c < 0) instead of the computer-vision one.

    Returns
    -------
    K : ndarray, shape (3, 3)
        Calibration matrix, K33 = 1.
    R : ndarray, shape (3, 3)
        Rotation world → camera, det R = +1.
    X0 : ndarray, shape (3,)
        Projection centre.
    lam : float
        The scale λ of P = λ K R [I | −X0].

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4).
    porient.DegenerateError
        The left 3×3 block of P is singular (camera at infinity, rank P < 3).
    porient.NonFiniteError
        P has a NaN or infinite entry.
    """
    K, R, X0, lam = np.empty((3, 3)), np.empty((3, 3)), np.empty(3), ctypes.c_double()
    check(_decomp_ex(ptr(_P(P)), KRX_PHOTOGRAMMETRIC if photogrammetric else 0, ptr(K),
                     ptr(R), ptr(X0), ctypes.byref(lam)), "decompose_krx_ex")
    return K, R, X0, lam.value
