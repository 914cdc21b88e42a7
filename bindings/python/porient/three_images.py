"""EN §6: the trifocal tensor — from cameras, transfer, trilinear constraints, estimation.

T is returned as a (3, 3, 3) array with T[i, j, k] = T(i,j,k) (C index 9i + 3j + k), the tensor
T_i^{jk} of Hartley & Zisserman. Fundamental matrices follow porient: x1ᵀ F12 x2 = 0 (the
transpose of H&Z's F21 and OpenCV's F).
"""

from __future__ import annotations

import ctypes
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import (InvalidArgumentError, c_double_p, c_int, c_size, check, fn, matrix, points2,
                   ptr, rows, same_rows, too_few, vec)

__all__ = [
    "trifocal_from_projections", "trifocal_transfer", "trifocal_transfer_line",
    "trifocal_residual_ppp", "trifocal_residual_pll", "trifocal_residual_lll",
    "trifocal_residual_det_points", "trifocal_residual_det_lines", "trifocal_linear",
    "trifocal_algebraic", "trifocal_epipoles", "trifocal_fundamental", "trifocal_projections",
    "trifocal_orientation", "trifocal_euclidean", "trifocal_optimal",
    "trifocal_optimal_segments", "trifocal_linear_vce",
]

_from_p = fn("po_trifocal_from_projections", c_int, c_double_p, c_double_p, c_double_p,
             c_double_p)
_transfer = fn("po_trifocal_transfer", c_int, c_double_p, c_double_p, c_double_p, c_double_p)
_transfer_line = fn("po_trifocal_transfer_line", c_int, c_double_p, c_double_p, c_double_p,
                    c_double_p)
_ppp = fn("po_trifocal_residual_ppp", c_int, c_double_p, c_double_p, c_double_p, c_double_p,
          c_double_p)
_pll = fn("po_trifocal_residual_pll", c_int, c_double_p, c_double_p, c_double_p, c_double_p,
          c_double_p)
_lll = fn("po_trifocal_residual_lll", c_int, c_double_p, c_double_p, c_double_p, c_double_p,
          c_double_p)
_det_p = fn("po_trifocal_residual_det_points", c_int, c_double_p, c_double_p, c_double_p,
            c_double_p, c_double_p, c_double_p, c_double_p)
_det_l = fn("po_trifocal_residual_det_lines", c_int, c_double_p, c_double_p, c_double_p,
            c_double_p, c_double_p, c_double_p, c_double_p)
_est_args = (c_size, c_double_p, c_double_p, c_double_p, c_size, c_double_p, c_double_p,
             c_double_p, c_double_p)
_linear = fn("po_trifocal_linear", c_int, *_est_args)
_linear_vce = fn("po_trifocal_linear_vce", c_int, *_est_args, c_double_p)
_euclidean = fn("po_trifocal_euclidean", c_int, *_est_args[:-1], c_double_p, c_double_p,
                c_double_p, c_double_p, c_double_p, c_double_p, c_double_p, c_double_p)
_algebraic = fn("po_trifocal_algebraic", c_int, *_est_args)
_optimal = fn("po_trifocal_optimal", c_int, c_size, c_double_p, c_double_p, c_double_p,
              c_double_p, c_double_p, c_double_p, c_double_p)
_optimal_seg = fn("po_trifocal_optimal_segments", c_int, c_size, c_double_p, c_double_p,
                  c_double_p, c_size, c_double_p, c_double_p, c_double_p, c_double_p,
                  c_double_p, c_double_p, c_double_p)
_epipoles = fn("po_trifocal_epipoles", c_int, c_double_p, c_double_p, c_double_p)
_fundamental = fn("po_trifocal_fundamental", c_int, c_double_p, c_double_p, c_double_p)
_projections = fn("po_trifocal_projections", c_int, c_double_p, c_double_p, c_double_p)
_orientation = fn("po_trifocal_orientation", c_int, c_double_p, c_double_p, c_double_p,
                  c_double_p, c_size, c_double_p, c_double_p, c_double_p, c_double_p,
                  c_double_p, c_double_p)


def _tensor(T: ArrayLike) -> NDArray[np.float64]:
    return matrix(T, (3, 3, 3), "T")


def _cam(P: ArrayLike, name: str) -> NDArray[np.float64]:
    return matrix(P, (3, 4), name)


def trifocal_from_projections(P1: ArrayLike, P2: ArrayLike, P3: ArrayLike) -> NDArray[np.float64]:
    """Trifocal tensor (3,3,3) of three 3×4 cameras (P1 need not be [I|0]), EN (5).

    Parameters
    ----------
    P1, P2, P3 : array_like, shape (3, 4)
        The projection matrices of images 1, 2, 3.

    Returns
    -------
    T : ndarray, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k), unit Frobenius norm.

    Raises
    ------
    porient.InvalidArgumentError
        A camera is not (3, 4).
    porient.DegenerateError
        T = 0 (e.g. coincident centres).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    T = np.empty(27)
    check(_from_p(ptr(_cam(P1, "P1")), ptr(_cam(P2, "P2")), ptr(_cam(P3, "P3")), ptr(T)),
          "trifocal_from_projections")
    return T.reshape(3, 3, 3)


def _points_each(x: ArrayLike, name: str) -> tuple[NDArray[np.float64], int]:
    a = points2(x, name)
    return a, a.shape[0]


def trifocal_transfer(T: ArrayLike, x1: ArrayLike, x2: ArrayLike) -> NDArray[np.float64]:
    """Transfer points into image 3, EN (7): x1, x2 (n,2)/(n,3) or one point -> (n,2) or (2,).

    The line through x2 perpendicular to the epipolar line of x1 is used (works for
    collinear projection centres).

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k) (C index 9i + 3j + k), any scale.
    x1, x2 : array_like, shape (2,), (3,), (n, 2), (n, 3) or (n, 1, 2)
        Corresponding points in images 1 and 2 (one point, or n).

    Returns
    -------
    x3 : ndarray, shape (2,) or (n, 2)
        The transferred Euclidean points of image 3 (shape (2,) for one point x1).

    Raises
    ------
    porient.InvalidArgumentError
        T is not (3, 3, 3), or x1, x2 have other shapes.
    ValueError
        x1 and x2 have different numbers of points.
    porient.DegenerateError
        The transfer is undefined for a point (e.g. x2 on the epipole, T = 0).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    t = _tensor(T)
    single = np.asarray(x1).ndim == 1
    a, n = _points_each(x1, "x1")
    b, m = _points_each(x2, "x2")
    if n != m:
        raise InvalidArgumentError(f"x1, x2: {a.shape[0]} and {b.shape[0]} points, they "
                                   "must be as many", 1)
    out = np.empty((n, 3))
    for i in range(n):
        check(_transfer(ptr(t), ptr(a[i]), ptr(b[i]), ptr(out[i])),
              f"trifocal_transfer: point {i}", (("T", t), ("x1", a[i:i + 1]), ("x2", b[i:i + 1])))
    out = out[:, :2] / out[:, 2:]
    return out[0] if single else out


def trifocal_transfer_line(T: ArrayLike, l2: ArrayLike, l3: ArrayLike) -> NDArray[np.float64]:
    """Line transfer into image 1, EN (6): l1 = (l2ᵀ T_i l3)_i, unit 3-vector.

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k) (C index 9i + 3j + k), any scale.
    l2 : array_like, shape (3,)
        One homogeneous line of image 2.
    l3 : array_like, shape (3,)
        One homogeneous line of image 3.

    Returns
    -------
    l1 : ndarray, shape (3,)
        The line of image 1, unit norm.

    Raises
    ------
    porient.InvalidArgumentError
        T is not (3, 3, 3), or another argument has another shape.
    porient.DegenerateError
        T = 0, or l1 = 0 (the lines are epipolar lines of one plane).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    l1 = np.empty(3)
    check(_transfer_line(ptr(_tensor(T)), ptr(vec(l2, 3, "l2")), ptr(vec(l3, 3, "l3")),
                         ptr(l1)), "trifocal_transfer_line")
    return l1


def _hom(x: ArrayLike, name: str) -> NDArray[np.float64]:
    a = np.asarray(x, dtype=np.float64).reshape(-1)
    if a.size == 2:
        a = np.append(a, 1.0)
    return vec(a, 3, name)


def trifocal_residual_ppp(T: ArrayLike, x1: ArrayLike, x2: ArrayLike,
                          x3: ArrayLike) -> NDArray[np.float64]:
    """The 4 independent point–point–point residuals a_sᵀ(Σ x1_i T_i) b_t (4,).

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k) (C index 9i + 3j + k), any scale.
    x1 : array_like, shape (2,) or (3,)
        One point of image 1, Euclidean or homogeneous.
    x2 : array_like, shape (2,) or (3,)
        One point of image 2, Euclidean or homogeneous.
    x3 : array_like, shape (2,) or (3,)
        One point of image 3, Euclidean or homogeneous.

    Returns
    -------
    r : ndarray, shape (4,)
        The residuals (zero for a consistent triplet); algebraic, scale with T and the points.

    Raises
    ------
    porient.InvalidArgumentError
        T is not (3, 3, 3), or a point is not 2 or 3 numbers.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    r = np.empty(4)
    check(_ppp(ptr(_tensor(T)), ptr(_hom(x1, "x1")), ptr(_hom(x2, "x2")), ptr(_hom(x3, "x3")),
               ptr(r)), "trifocal_residual_ppp")
    return r


def trifocal_residual_pll(T: ArrayLike, x1: ArrayLike, l2: ArrayLike,
                          l3: ArrayLike) -> float:
    """Point–line–line residual l2ᵀ(Σ x1_i T_i) l3 (a float).

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k) (C index 9i + 3j + k), any scale.
    x1 : array_like, shape (2,) or (3,)
        One point of image 1, Euclidean or homogeneous.
    l2 : array_like, shape (3,)
        One homogeneous line of image 2.
    l3 : array_like, shape (3,)
        One homogeneous line of image 3.

    Returns
    -------
    float
        The residual (zero when the lines are images of a line through the point).

    Raises
    ------
    porient.InvalidArgumentError
        T is not (3, 3, 3), or x1, l2, l3 have other sizes.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    r = np.empty(1)
    check(_pll(ptr(_tensor(T)), ptr(_hom(x1, "x1")), ptr(vec(l2, 3, "l2")), ptr(vec(l3, 3, "l3")),
               ptr(r)), "trifocal_residual_pll")
    return float(r[0])


def trifocal_residual_lll(T: ArrayLike, l1: ArrayLike, l2: ArrayLike,
                          l3: ArrayLike) -> NDArray[np.float64]:
    """Line–line–line residuals l1 × (l2ᵀ T_i l3)_i (3,), two independent.

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k) (C index 9i + 3j + k), any scale.
    l1 : array_like, shape (3,)
        One homogeneous line of image 1.
    l2 : array_like, shape (3,)
        One homogeneous line of image 2.
    l3 : array_like, shape (3,)
        One homogeneous line of image 3.

    Returns
    -------
    r : ndarray, shape (3,)
        The residuals (zero for a consistent line triplet).

    Raises
    ------
    porient.InvalidArgumentError
        T is not (3, 3, 3), or a line does not have 3 elements.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    r = np.empty(3)
    check(_lll(ptr(_tensor(T)), ptr(vec(l1, 3, "l1")), ptr(vec(l2, 3, "l2")),
               ptr(vec(l3, 3, "l3")), ptr(r)), "trifocal_residual_lll")
    return r


def trifocal_residual_det_points(P1: ArrayLike, P2: ArrayLike, P3: ArrayLike, x1: ArrayLike,
                                 x2: ArrayLike, x3: ArrayLike) -> NDArray[np.float64]:
    """Förstner's determinants |A1,B1,A2,B2|, |A1,B1,A2,A3|, |A1,B1,A2,B3| (DE (24)).

    Parameters
    ----------
    P1, P2, P3 : array_like, shape (3, 4)
        The projection matrices of images 1, 2, 3.
    x1 : array_like, shape (2,) or (3,)
        One point of image 1, Euclidean or homogeneous.
    x2 : array_like, shape (2,) or (3,)
        One point of image 2, Euclidean or homogeneous.
    x3 : array_like, shape (2,) or (3,)
        One point of image 3, Euclidean or homogeneous.

    Returns
    -------
    r : ndarray, shape (3,)
        The three determinants (zero for a consistent triplet).

    Raises
    ------
    porient.InvalidArgumentError
        A camera is not (3, 4), or a point is not 2 or 3 numbers.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    r = np.empty(3)
    check(_det_p(ptr(_cam(P1, "P1")), ptr(_cam(P2, "P2")), ptr(_cam(P3, "P3")),
                 ptr(_hom(x1, "x1")), ptr(_hom(x2, "x2")), ptr(_hom(x3, "x3")), ptr(r)),
          "trifocal_residual_det_points")
    return r


def trifocal_residual_det_lines(P1: ArrayLike, P2: ArrayLike, P3: ArrayLike, l1: ArrayLike,
                                l2: ArrayLike, l3: ArrayLike) -> NDArray[np.float64]:
    """The determinants |i, P1ᵀl1, P2ᵀl2, P3ᵀl3| of EN (4) / DE (21), i the rows of P1 (3,).

    Parameters
    ----------
    P1, P2, P3 : array_like, shape (3, 4)
        The projection matrices of images 1, 2, 3.
    l1 : array_like, shape (3,)
        One homogeneous line of image 1.
    l2 : array_like, shape (3,)
        One homogeneous line of image 2.
    l3 : array_like, shape (3,)
        One homogeneous line of image 3.

    Returns
    -------
    r : ndarray, shape (3,)
        The three determinants (zero for the images of one 3D line).

    Raises
    ------
    porient.InvalidArgumentError
        A camera is not (3, 4), or a line does not have 3 elements.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    r = np.empty(3)
    check(_det_l(ptr(_cam(P1, "P1")), ptr(_cam(P2, "P2")), ptr(_cam(P3, "P3")),
                 ptr(vec(l1, 3, "l1")), ptr(vec(l2, 3, "l2")), ptr(vec(l3, 3, "l3")), ptr(r)),
          "trifocal_residual_det_lines")
    return r


def _inputs(x1, x2, x3, lines):
    if x1 is None:
        pts = [None, None, None]
        npts = 0
    else:
        pts = [points2(x, n) for x, n in ((x1, "x1"), (x2, "x2"), (x3, "x3"))]
        npts = same_rows(("x1", pts[0]), ("x2", pts[1]), ("x3", pts[2]))
    if lines is None:
        ls = [None, None, None]
        nl = 0
    else:
        if len(lines) != 3:
            raise InvalidArgumentError(f"lines: must be (l1, l2, l3), got {len(lines)} "
                                       "arrays", 1)
        ls = [rows(l, 3, f"l{k + 1}") for k, l in enumerate(lines)]
        nl = same_rows(("l1", ls[0]), ("l2", ls[1]), ("l3", ls[2]), unit="lines")
    return (npts, ptr(pts[0]), ptr(pts[1]), ptr(pts[2]), nl, ptr(ls[0]), ptr(ls[1]),
            ptr(ls[2])), (pts, ls)


def _named(pts, ls):
    """The point and line arrays by name, for the message of a non-finite entry."""
    return tuple((f"{k}{i + 1}", a) for k, arrs in (("x", pts), ("l", ls))
                 for i, a in enumerate(arrs))


def _check_linear(status, what, args, keep):
    """check() of a linear estimate from _inputs' args and keep: the message of too few
    constraints counts the triplets of each kind."""
    pts, ls = keep
    check(status, what, _named(pts, ls),
          f"x1, lines: {args[0]} point triplets (4 constraints each) and {args[4]} line "
          "triplets (2 each), the linear trifocal estimate needs 26 constraints")


def _estimate(f, what, x1, x2, x3, lines):
    args, keep = _inputs(x1, x2, x3, lines)
    T = np.empty(27)
    _check_linear(f(*args, ptr(T)), what, args, keep)
    return T.reshape(3, 3, 3)


def trifocal_linear(x1: ArrayLike | None = None, x2: ArrayLike | None = None,
                    x3: ArrayLike | None = None,
                    lines: Sequence[ArrayLike] | None = None) -> NDArray[np.float64]:
    """Linear trifocal tensor (3,3,3), unit norm, from point triplets (n,2)/(n,3) and/or
    line triplets lines=(l1, l2, l3), each (m,3); at least 26 constraints (4 a point,
    2 a line). Conditioned per image, constraints weighted by their precision; pass each
    line as the cross product of its segment's end points (x, y, 1): its norm gives the
    segment length, which sets the line's weight.

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2), (n, 3) or (n, 1, 2), optional
        Corresponding image points (pixels) of images 1, 2, 3, row i of each the same object
        point.
    lines : tuple of three array_like, each shape (m, 3), optional
        Corresponding homogeneous image lines (l1, l2, l3) of images 1, 2, 3.

    Returns
    -------
    T : ndarray, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k), unit Frobenius norm.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape.
    ValueError
        The point (or line) counts of the three images differ, or lines is not three arrays.
    porient.TooFewError
        Fewer than 26 constraints (4 a point, 2 a line).
    porient.DegenerateError
        A point is at infinity, or the configuration does not determine T.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    return _estimate(_linear, "trifocal_linear", x1, x2, x3, lines)


def trifocal_linear_vce(x1: ArrayLike | None = None, x2: ArrayLike | None = None,
                        x3: ArrayLike | None = None,
                        lines: Sequence[ArrayLike] | None = None
                        ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """`porient.trifocal_linear` with points and lines weighted by their data.

    Variance components (Förstner 1979): the rows weighted by their first-order variances
    as trifocal_linear weighs them, the variance factor of each group from its residuals
    and its redundancy share, the lines re-weighted by σ̂p²/σ̂l² until the ratio settles.
    Better than trifocal_linear where the lines' errors are those of their end points
    (synthetic scenes); worse on the VGG Corridor lines (see the C documentation).

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2), (n, 3) or (n, 1, 2), optional
        Corresponding image points (pixels) of images 1, 2, 3.
    lines : tuple of three array_like, each shape (m, 3), optional
        Corresponding lines (l1, l2, l3), each the cross product of its segment's end
        points (x, y, 1).

    Returns
    -------
    T : ndarray, shape (3, 3, 3)
        Trifocal tensor, unit Frobenius norm.
    factors : ndarray, shape (2,)
        σ̂p², σ̂l²: the variance factors (pixels²) of the points' and the lines' rows; one
        factor for both when only one kind is given.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape.
    ValueError
        The point (or line) counts of the three images differ, or lines is not three arrays.
    porient.TooFewError
        Fewer than 26 constraints (4 a point, 2 a line).
    porient.DegenerateError
        A point is at infinity, or the configuration does not determine T.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    porient.OutOfMemoryError
        The work space could not be allocated.
    porient.UnsupportedError
        The library was built without malloc.
    """
    args, keep = _inputs(x1, x2, x3, lines)
    T, f = np.empty(27), np.empty(2)
    _check_linear(_linear_vce(*args, ptr(T), ptr(f)), "trifocal_linear_vce", args, keep)
    return T.reshape(3, 3, 3), f


def trifocal_algebraic(x1: ArrayLike | None = None, x2: ArrayLike | None = None,
                       x3: ArrayLike | None = None,
                       lines: Sequence[ArrayLike] | None = None) -> NDArray[np.float64]:
    """Geometrically consistent tensor by Hartley's algebraic minimisation (same input),
    with the Levenberg–Marquardt iteration over the epipoles.

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2), (n, 3) or (n, 1, 2), optional
        Corresponding image points (pixels) of images 1, 2, 3, row i of each the same object
        point.
    lines : tuple of three array_like, each shape (m, 3), optional
        Corresponding homogeneous image lines (l1, l2, l3) of images 1, 2, 3.

    Returns
    -------
    T : ndarray, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k), unit Frobenius norm. Geometrically consistent.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape.
    ValueError
        The point (or line) counts of the three images differ, or lines is not three arrays.
    porient.TooFewError
        Fewer than 26 constraints (4 a point, 2 a line).
    porient.DegenerateError
        A point is at infinity, or the configuration does not determine T.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    return _estimate(_algebraic, "trifocal_algebraic", x1, x2, x3, lines)


def trifocal_optimal(x1: ArrayLike, x2: ArrayLike,
                     x3: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                             NDArray[np.float64], float]:
    """Maximum-likelihood ("gold standard") tensor from n ≥ 7 point triplets (n,2)/(n,3):
    bundle adjustment of P2, P3 (P1 = [I|0]) and the points, minimising the reprojection
    error in pixels. Returns (T (3,3,3) unit norm, P2, P3 (3×4, unit norm, pixels), rms),
    rms the RMS of the 6n coordinate residuals in pixels.

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points (pixels) of images 1, 2, 3, row i of each the same object
        point.

    Returns
    -------
    T : ndarray, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k), unit Frobenius norm.
    P2, P3 : ndarray, shape (3, 4)
        Cameras 2 and 3 (P1 = [I|0]), unit norm, pixels.
    rms : float
        RMS of the residuals, pixels.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape.
    ValueError
        The point counts of the three images differ.
    porient.TooFewError
        n < 7.
    porient.DegenerateError
        A point is at infinity, or the configuration does not determine T.
    porient.OutOfMemoryError
        The work space could not be allocated.
    porient.UnsupportedError
        The library was built without malloc.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    args, keep = _inputs(x1, x2, x3, None)
    T, P2, P3, rms = np.empty(27), np.empty(12), np.empty(12), ctypes.c_double()
    check(_optimal(*args[:4], ptr(T), ptr(P2), ptr(P3), ctypes.byref(rms)),
          "trifocal_optimal", _named(keep[0], [None, None, None]),
          too_few("x1", args[0], 7, "the optimal trifocal estimate"))
    return T.reshape(3, 3, 3), P2.reshape(3, 4), P3.reshape(3, 4), rms.value


def trifocal_optimal_segments(x1: ArrayLike | None = None, x2: ArrayLike | None = None,
                              x3: ArrayLike | None = None,
                              segments: Sequence[ArrayLike] | None = None
                              ) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                         NDArray[np.float64], float]:
    """Maximum-likelihood tensor from point triplets (n,2)/(n,3) (or None) and line-segment
    triplets segments=(s1, s2, s3), each (m,4) rows (xa, ya, xb, yb): the two end points in
    pixels of the same 3D line's segment in images 1, 2, 3 (the end points need not
    correspond). Bundle adjustment of P2, P3 (P1 = [I|0]), the points and the lines,
    minimising the reprojection error of the points and the distances of the end points from
    the projected lines, in pixels; at least 26 constraints (4 a point, 2 a segment).
    Returns (T (3,3,3) unit norm, P2, P3 (3×4, unit norm, pixels), rms), rms the RMS of the
    6n point coordinate residuals and 6m end-point distances in pixels.

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2), (n, 3) or (n, 1, 2), optional
        Corresponding image points (pixels) of images 1, 2, 3, row i of each the same object
        point.
    segments : tuple of three array_like, each shape (m, 4), optional
        Segments (xa, ya, xb, yb) of images 1, 2, 3, pixels; row j of each the same 3D line.

    Returns
    -------
    T : ndarray, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k), unit Frobenius norm.
    P2, P3 : ndarray, shape (3, 4)
        Cameras 2 and 3 (P1 = [I|0]), unit norm, pixels.
    rms : float
        RMS of the residuals, pixels.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape.
    ValueError
        The point or segment counts of the three images differ, or segments is not three arrays.
    porient.TooFewError
        Fewer than 26 constraints (4 a point, 2 a segment).
    porient.DegenerateError
        A point is at infinity, a segment has coincident end points, or the configuration does
        not determine T.
    porient.OutOfMemoryError
        The work space could not be allocated.
    porient.UnsupportedError
        The library was built without malloc.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    args, keep = _inputs(x1, x2, x3, None)
    ss: list[NDArray[np.float64] | None]
    if segments is None:
        ss = [None, None, None]
        m = 0
    else:
        if len(segments) != 3:
            raise InvalidArgumentError(f"segments: must be (s1, s2, s3), got {len(segments)} "
                                       "arrays", 1)
        sa = [rows(q, 4, "segments") for q in segments]
        m = sa[0].shape[0]
        if any(q.shape[0] != m for q in sa):
            raise InvalidArgumentError("s1, s2, s3: " + ", ".join(str(len(q)) for q in sa)
                                       + " segments, they must be as many", 1)
        ss = list(sa)
    T, P2, P3, rms = np.empty(27), np.empty(12), np.empty(12), ctypes.c_double()
    check(_optimal_seg(*args[:4], m, ptr(ss[0]), ptr(ss[1]), ptr(ss[2]), ptr(T), ptr(P2),
                       ptr(P3), ctypes.byref(rms)), "trifocal_optimal_segments")
    return T.reshape(3, 3, 3), P2.reshape(3, 4), P3.reshape(3, 4), rms.value


def trifocal_epipoles(T: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Epipoles (e2, e3) of camera 1's centre in images 2 and 3 (unit 3-vectors).

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k) (C index 9i + 3j + k), any scale.

    Returns
    -------
    e2, e3 : ndarray, shape (3,)
        Unit homogeneous epipoles of camera 1's centre in images 2 and 3.

    Raises
    ------
    porient.InvalidArgumentError
        T is not (3, 3, 3), or another argument has another shape.
    porient.DegenerateError
        T = 0.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    e2, e3 = np.empty(3), np.empty(3)
    t = _tensor(T)
    check(_epipoles(ptr(t), ptr(e2), ptr(e3)), "trifocal_epipoles", (("T", t),))
    return e2, e3


def trifocal_fundamental(T: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(F12, F13) with x1ᵀ F12 x2 = 0, x1ᵀ F13 x3 = 0 (porient's orientation), unit norm.

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k) (C index 9i + 3j + k), any scale.

    Returns
    -------
    F12, F13 : ndarray, shape (3, 3)
        x1ᵀ F12 x2 = 0 and x1ᵀ F13 x3 = 0, unit Frobenius norm.

    Raises
    ------
    porient.InvalidArgumentError
        T is not (3, 3, 3), or another argument has another shape.
    porient.DegenerateError
        T = 0.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    F12, F13 = np.empty(9), np.empty(9)
    check(_fundamental(ptr(_tensor(T)), ptr(F12), ptr(F13)), "trifocal_fundamental")
    return F12.reshape(3, 3), F13.reshape(3, 3)


def trifocal_projections(T: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(P2, P3), 3×4 each, with P1 = [I|0] reproducing T up to scale (H&Z 15.1.4).

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k) (C index 9i + 3j + k), any scale.

    Returns
    -------
    P2, P3 : ndarray, shape (3, 4)
        Cameras 2 and 3 of a projective reconstruction with P1 = [I|0].

    Raises
    ------
    porient.InvalidArgumentError
        T is not (3, 3, 3), or another argument has another shape.
    porient.DegenerateError
        T = 0.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    P2, P3 = np.empty(12), np.empty(12)
    check(_projections(ptr(_tensor(T)), ptr(P2), ptr(P3)), "trifocal_projections")
    return P2.reshape(3, 4), P3.reshape(3, 4)



def trifocal_orientation(T: ArrayLike, K1: ArrayLike, K2: ArrayLike, K3: ArrayLike,
                         x1: ArrayLike, x2: ArrayLike
                         ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                                    NDArray[np.float64]]:
    """Relative orientation of the triplet with known K: (R2, X02, R3, X03) in camera 1's
    frame (camera 1 = K1[I|0]), ‖X02‖ = 1; the point pairs x1, x2 fix the sign of the base.

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k) (C index 9i + 3j + k), any scale.
    K1, K2, K3 : array_like, shape (3, 3)
        Calibration matrices of images 1, 2, 3.
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding pixel points of images 1 and 2 (n ≥ 1), for the sign of the base.

    Returns
    -------
    R2, R3 : ndarray, shape (3, 3)
        Rotations of cameras 2 and 3 (camera 1's frame).
    X02, X03 : ndarray, shape (3,)
        Centres of cameras 2 and 3 in camera 1's frame, ‖X02‖ = 1.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape.
    ValueError
        x1 and x2 have different numbers of points.
    porient.TooFewError
        n = 0.
    porient.CheiralityError
        No sign of the base puts the points in front of the cameras.
    porient.DegenerateError
        T = 0 or a K is singular.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    a, b = points2(x1, "x1"), points2(x2, "x2")
    if a.shape[0] != b.shape[0]:
        raise InvalidArgumentError(f"x1, x2: {a.shape[0]} and {b.shape[0]} points, they "
                                   "must be as many", 1)
    R2, X02, R3, X03 = np.empty(9), np.empty(3), np.empty(9), np.empty(3)
    K1, K2, K3 = (matrix(k, (3, 3), s) for k, s in ((K1, "K1"), (K2, "K2"), (K3, "K3")))
    check(_orientation(ptr(_tensor(T)), ptr(K1), ptr(K2), ptr(K3), a.shape[0], ptr(a), ptr(b),
                       ptr(R2), ptr(X02), ptr(R3), ptr(X03)), "trifocal_orientation")
    return R2.reshape(3, 3), X02, R3.reshape(3, 3), X03


def trifocal_euclidean(x1: ArrayLike, x2: ArrayLike, x3: ArrayLike, K1: ArrayLike,
                       K2: ArrayLike, K3: ArrayLike,
                       lines: Sequence[ArrayLike] | None = None
                       ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                                  NDArray[np.float64], NDArray[np.float64]]:
    """Euclidean tensor with the 11 orientation parameters (known K): (T, R2, X02, R3, X03),
    T (3,3,3) of K1[I|0], K2 R2[I|−X02], K3 R3[I|−X03], ‖X02‖ = 1.

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points (pixels) of images 1, 2, 3, row i of each the same object
        point.
    K1, K2, K3 : array_like, shape (3, 3)
        Calibration matrices of images 1, 2, 3.
    lines : tuple of three array_like, each shape (m, 3), optional
        Corresponding homogeneous image lines (l1, l2, l3) of images 1, 2, 3.

    Returns
    -------
    T : ndarray, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k), unit Frobenius norm.
    R2, R3 : ndarray, shape (3, 3)
        Rotations of cameras 2 and 3.
    X02, X03 : ndarray, shape (3,)
        Centres of cameras 2 and 3 in camera 1's frame, ‖X02‖ = 1.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape.
    ValueError
        The point (or line) counts of the three images differ, or lines is not three arrays.
    porient.TooFewError
        Fewer than 26 constraints (4 a point, 2 a line).
    porient.DegenerateError
        A point is at infinity, or the configuration does not determine T.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    porient.CheiralityError
        No sign of the base puts the points in front of the cameras.
    """
    args, keep = _inputs(x1, x2, x3, lines)
    T, R2, X02, R3, X03 = np.empty(27), np.empty(9), np.empty(3), np.empty(9), np.empty(3)
    K1, K2, K3 = (matrix(k, (3, 3), s) for k, s in ((K1, "K1"), (K2, "K2"), (K3, "K3")))
    check(_euclidean(*args, ptr(K1), ptr(K2), ptr(K3), ptr(T), ptr(R2), ptr(X02), ptr(R3),
                     ptr(X03)), "trifocal_euclidean")
    return T.reshape(3, 3, 3), R2.reshape(3, 3), X02, R3.reshape(3, 3), X03
