"""EN §5.1–5.2: the fundamental matrix of an image pair, x1ᵀ F x2 = 0 (DE (17)).

This F is the TRANSPOSE of Hartley & Zisserman's and OpenCV's (x2ᵀ F_cv x1 = 0): compare
with ``cv2.findFundamentalMat(x1, x2)[0].T``. Image points are (n,2) Euclidean or (n,3)
homogeneous arrays; matrices come back as (3,3) / (3,4) numpy arrays.
"""

from __future__ import annotations

import ctypes
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import (InvalidArgumentError, addr, c_double_p, c_int, c_int_p, c_size, check, fn,
                   fn_addr, matrix, points2, ptr, same_rows, too_few, vec)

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
_cams = fn("po_cameras_from_fundamental", c_int, c_double_p, c_double_p, c_double_p)
# by address (c_void_p): _dist calls them once per row
_sampson = fn_addr("po_sampson_distance", c_int, 4)
_symm = fn_addr("po_symmetric_epipolar_distance", c_int, 4)
_f8 = fn("po_fundamental_8pt", c_int, c_size, c_double_p, c_double_p, c_double_p)
_f7 = fn("po_fundamental_7pt", c_int, c_double_p, c_double_p, c_double_p, c_int_p)
_focal = fn("po_focal_lengths_from_fundamental", c_int, c_double_p, c_double_p, c_double_p,
            c_double_p, c_double_p)


def fundamental_from_projections(P1: ArrayLike, P2: ArrayLike) -> NDArray[np.float64]:
    """F (3,3, unit norm) of two cameras by the determinant form of EN §5.1; x1ᵀ F x2 = 0
    (OpenCV's / Hartley–Zisserman's F is F.T).

    Parameters
    ----------
    P1, P2 : array_like, shape (3, 4)
        The projection matrices of images 1 and 2.

    Returns
    -------
    F : ndarray, shape (3, 3)
        Fundamental matrix, x1ᵀ F x2 = 0, unit Frobenius norm, row-major.

    Raises
    ------
    porient.InvalidArgumentError
        P1 or P2 is not (3, 4).
    porient.DegenerateError
        F = 0: the cameras share their centre, or one has rank < 3.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    P1, P2, F = matrix(P1, (3, 4), "P1"), matrix(P2, (3, 4), "P2"), np.empty(9)
    check(_f_from_p(ptr(P1), ptr(P2), ptr(F)), "fundamental_from_projections",
          (("P1", P1), ("P2", P2)))
    return F.reshape(3, 3)


def fundamental_from_orientation(K1: ArrayLike, R1: ArrayLike, K2: ArrayLike, R2: ArrayLike,
                                 T: ArrayLike) -> NDArray[np.float64]:
    """F = K1⁻ᵀ R1 S(T) R2ᵀ K2⁻¹ (EN (3)) for P1 = K1 R1 [I|0], P2 = K2 R2 [I|−T];
    unit norm, x1ᵀ F x2 = 0 (OpenCV's F is F.T).

    Parameters
    ----------
    K1, K2 : array_like, shape (3, 3)
        Calibration matrices of images 1 and 2.
    R1, R2 : array_like, shape (3, 3)
        Rotations world → camera.
    T : array_like, shape (3,)
        Base, camera 2's centre (camera 1 at the origin).

    Returns
    -------
    F : ndarray, shape (3, 3)
        Fundamental matrix, x1ᵀ F x2 = 0, unit Frobenius norm, row-major.

    Raises
    ------
    porient.InvalidArgumentError
        An argument has another shape.
    porient.DegenerateError
        K1 or K2 is singular, or T = 0.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    args = [matrix(a, (3, 3), s) for a, s in ((K1, "K1"), (R1, "R1"), (K2, "K2"), (R2, "R2"))]
    args.append(vec(T, 3, "T"))
    F = np.empty(9)
    check(_f_from_o(*(ptr(a) for a in args), ptr(F)), "fundamental_from_orientation",
          tuple(zip(("K1", "R1", "K2", "R2", "T"), args)))
    return F.reshape(3, 3)


def epipoles_from_fundamental(F: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(e1, e2): unit null vectors with e1ᵀ F = 0 (image 1) and F e2 = 0 (image 2).

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix with x1ᵀ F x2 = 0 (the transpose of OpenCV's), any scale.

    Returns
    -------
    e1, e2 : ndarray, shape (3,)
        Unit homogeneous epipoles in images 1 and 2: e1ᵀ F = 0, F e2 = 0.

    Raises
    ------
    porient.InvalidArgumentError
        F is not (3, 3).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    F, e1, e2 = matrix(F, (3, 3), "F"), np.empty(3), np.empty(3)
    check(_ep_f(ptr(F), ptr(e1), ptr(e2)), "epipoles_from_fundamental", (("F", F),))
    return e1, e2


def epipoles_from_projections(P1: ArrayLike,
                              P2: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(e1, e2) = (P1 X02, P2 X01): the images of the other camera's centre, unit norm.

    Parameters
    ----------
    P1, P2 : array_like, shape (3, 4)
        The projection matrices of images 1 and 2.

    Returns
    -------
    e1, e2 : ndarray, shape (3,)
        Unit homogeneous epipoles: e1 the image of camera 2's centre in image 1, e2 of camera 1's
        in image 2.

    Raises
    ------
    porient.InvalidArgumentError
        P1 or P2 is not (3, 4).
    porient.DegenerateError
        A camera has no unique centre, or the centres coincide.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    P1, P2, e1, e2 = matrix(P1, (3, 4), "P1"), matrix(P2, (3, 4), "P2"), np.empty(3), np.empty(3)
    check(_ep_p(ptr(P1), ptr(P2), ptr(e1), ptr(e2)), "epipoles_from_projections",
          (("P1", P1), ("P2", P2)))
    return e1, e2


_line1 = fn("po_epipolar_line1", c_int, c_double_p, c_double_p, c_double_p)
_line2 = fn("po_epipolar_line2", c_int, c_double_p, c_double_p, c_double_p)
_lines1 = fn("po_epipolar_lines1", c_int, c_double_p, c_size, c_double_p, c_double_p)
_lines2 = fn("po_epipolar_lines2", c_int, c_double_p, c_size, c_double_p, c_double_p)
_lines1_dim = fn("po_epipolar_lines1_dim", c_int, c_double_p, c_size, c_size, c_double_p,
                 c_double_p)
_lines2_dim = fn("po_epipolar_lines2_dim", c_int, c_double_p, c_size, c_size, c_double_p,
                 c_double_p)


_fb: Any = ctypes.c_double.from_buffer  # ptr()'s fast way, without its call
_ND, _F64 = np.ndarray, np.dtype(np.float64)


def _lines(F: ArrayLike, x: ArrayLike, transpose: bool, argname: str,
           what: str) -> NDArray[np.float64]:
    """The epipolar lines F x (l1, of points of image 2) or Fᵀ x (l2, of image 1's) of all
    rows of x in one call of po_epipolar_lines1/2 (one ctypes call per point cost 20×
    cv2.computeCorrespondEpilines on 10 points, numpy's products 4.5×). The fixed cost is
    what matters at small n: Euclidean (n,2) points go as they are to
    po_epipolar_lines1/2_dim with dim = 2, which reads (u, v) as (u, v, 1) (the homogenised
    copy in numpy cost 3× cv2.computeCorrespondEpilines per call, tools/bench-python.py);
    an F or x that already is a C-contiguous float64 array is passed as it is.

    The first branch is cv2's usual call, float64 arrays F (3,3) and x (n,2), in as few
    Python operations as it takes: from_buffer raises for a non-contiguous, read-only or
    empty array (then the general way below), the dtype is checked because from_buffer
    does not look at it."""
    if (type(F) is _ND and type(x) is _ND and x.ndim == 2 and F.shape == (3, 3)
            and x.shape[1] == 2 and x.dtype == _F64 and F.dtype == _F64):
        n = x.shape[0]
        out = np.empty((n, 3))
        try:
            if not (_lines2_dim if transpose else _lines1_dim)(_fb(F), n, 2, _fb(x), _fb(out)):
                return out
        except (TypeError, ValueError, BufferError):
            pass  # the general way below; it also names the argument of an error
    Fm = np.asarray(F, dtype=np.float64)
    if Fm.shape != (3, 3) or not Fm.flags.c_contiguous:
        Fm = matrix(F, (3, 3), "F")  # raises naming F and its shape; else a contiguous copy
    a = np.asarray(x, dtype=np.float64)
    call = _lines2 if transpose else _lines1
    if a.ndim == 1 and a.shape[0] in (2, 3):  # one point: the single-point C function
        xh = np.ones(3)
        xh[:a.shape[0]] = a
        out = np.empty((1, 3))
        st = (_line2 if transpose else _line1)(ptr(Fm), ptr(xh), ptr(out))
    elif a.ndim == 2 and a.shape[1] == 2:  # Euclidean (n,2): x_i = (u, v, 1) in C
        if not a.flags.c_contiguous:
            a = np.ascontiguousarray(a)
        n = a.shape[0]
        out = np.empty((n, 3))
        st = (_lines2_dim if transpose else _lines1_dim)(ptr(Fm), n, 2, ptr(a), ptr(out))
    else:
        ok = a.ndim == 2 and a.shape[1] == 3 and a.flags.c_contiguous
        xs = a if ok else points2(x, argname)  # (n,3) as it is; the other shapes checked
        out = np.empty(xs.shape)
        st = call(ptr(Fm), xs.shape[0], ptr(xs), ptr(out))
    if st:
        check(st, what, (("F", Fm.reshape(-1)), (argname, points2(x, argname))))
    return out


def epipolar_line1(F: ArrayLike, x2: ArrayLike) -> NDArray[np.float64]:
    """Epipolar lines l1 = F x2 in image 1 of the points x2 ((n,2)/(n,3) -> (n,3)).

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix with x1ᵀ F x2 = 0 (the transpose of OpenCV's), any scale.
    x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Image points of image 2, Euclidean or homogeneous.

    Returns
    -------
    l1 : ndarray, shape (n, 3)
        Homogeneous epipolar lines in image 1, unnormalised; a point on the epipole gets
        a line ≈ 0 (rounding noise), no error.

    Raises
    ------
    porient.InvalidArgumentError
        F is not (3, 3), or x2 has another shape.
    porient.NonFiniteError
        An input has a NaN or infinite entry, or a product overflows.
    """
    return _lines(F, x2, False, "x2", "epipolar_line1")


def epipolar_line2(F: ArrayLike, x1: ArrayLike) -> NDArray[np.float64]:
    """Epipolar lines l2 = Fᵀ x1 in image 2 of the points x1 ((n,2)/(n,3) -> (n,3)).

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix with x1ᵀ F x2 = 0 (the transpose of OpenCV's), any scale.
    x1 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Image points of image 1, Euclidean or homogeneous.

    Returns
    -------
    l2 : ndarray, shape (n, 3)
        Homogeneous epipolar lines in image 2, unnormalised; a point on the epipole gets
        a line ≈ 0 (rounding noise), no error.

    Raises
    ------
    porient.InvalidArgumentError
        F is not (3, 3), or x1 has another shape.
    porient.NonFiniteError
        An input has a NaN or infinite entry, or a product overflows.
    """
    return _lines(F, x1, True, "x1", "epipolar_line2")


def cameras_from_fundamental(F: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Canonical cameras (P1, P2) = ([I|0], [S(e2) Fᵀ | e2]), each (3,4).

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix with x1ᵀ F x2 = 0 (the transpose of OpenCV's), any scale.

    Returns
    -------
    P1, P2 : ndarray, shape (3, 4)
        A projective pair of cameras with the fundamental matrix F.

    Raises
    ------
    porient.InvalidArgumentError
        F is not (3, 3).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    F, P1, P2 = matrix(F, (3, 3), "F"), np.empty(12), np.empty(12)
    check(_cams(ptr(F), ptr(P1), ptr(P2)), "cameras_from_fundamental", (("F", F),))
    return P1.reshape(3, 4), P2.reshape(3, 4)


def _dist(f: Any, F: ArrayLike, x1: ArrayLike, x2: ArrayLike, what: str) -> NDArray[np.float64]:
    """d[i] = f(F, x1[i], x2[i]) for every row, f called through addresses (a c_void_p
    handle of the C function: no pointer object per row and call); the first failing row
    is named in the error."""
    Fa, a, b = matrix(F, (3, 3), "F"), points2(x1, "x1"), points2(x2, "x2")
    same_rows(("x1", a), ("x2", b))
    d = np.empty(a.shape[0])
    pF, pa, pb, pd = addr(Fa), addr(a), addr(b), addr(d)
    for i in range(a.shape[0]):
        st = f(pF, pa + 24 * i, pb + 24 * i, pd + 8 * i)
        if st:
            check(st, f"{what}: correspondence {i}",
                  (("F", Fa), ("x1", a[i:i + 1]), ("x2", b[i:i + 1])))
    return d


def sampson_distance(F: ArrayLike, x1: ArrayLike, x2: ArrayLike) -> NDArray[np.float64]:
    """Sampson distances (pixels, (n,)) of correspondences; squared they equal
    cv2.sampsonDistance with OpenCV's F = F.T.

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix with x1ᵀ F x2 = 0 (the transpose of OpenCV's), any scale.
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points in images 1 and 2, Euclidean or homogeneous; row i of x1
        corresponds to row i of x2.

    Returns
    -------
    d : ndarray, shape (n,)
        Sampson distances, in the units of the points (pixels).

    Raises
    ------
    porient.InvalidArgumentError
        F is not (3, 3), or x1, x2 have other shapes or different row counts.
    porient.DegenerateError
        A point is at infinity, F = 0, or a point lies on an epipole (the gradient vanishes).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    return _dist(_sampson, F, x1, x2, "sampson_distance")


def symmetric_epipolar_distance(F: ArrayLike, x1: ArrayLike, x2: ArrayLike) -> NDArray[np.float64]:
    """√(d(x1, F x2)² + d(x2, Fᵀ x1)²) per correspondence (pixels, (n,)).

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix with x1ᵀ F x2 = 0 (the transpose of OpenCV's), any scale.
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points in images 1 and 2, Euclidean or homogeneous; row i of x1
        corresponds to row i of x2.

    Returns
    -------
    d : ndarray, shape (n,)
        Symmetric epipolar distances, in the units of the points (pixels).

    Raises
    ------
    porient.InvalidArgumentError
        F is not (3, 3), or x1, x2 have other shapes or different row counts.
    porient.DegenerateError
        A point is at infinity, F = 0, or an epipolar line vanishes.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    return _dist(_symm, F, x1, x2, "symmetric_epipolar_distance")


def _pair(x1: ArrayLike, x2: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    x1, x2 = points2(x1, "x1"), points2(x2, "x2")
    same_rows(("x1", x1), ("x2", x2))
    return x1, x2


def fundamental_8pt(x1: ArrayLike, x2: ArrayLike) -> NDArray[np.float64]:
    """F (3,3) from n ≥ 8 correspondences (conditioned 8-point, rank 2); x1ᵀ F x2 = 0.
    OpenCV's cv2.findFundamentalMat(x1, x2, cv2.FM_8POINT) returns F.T (up to scale).

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points in images 1 and 2, Euclidean or homogeneous; row i of x1
        corresponds to row i of x2.

    Returns
    -------
    F : ndarray, shape (3, 3)
        Fundamental matrix, x1ᵀ F x2 = 0, rank 2, unit Frobenius norm, row-major.

    Raises
    ------
    porient.InvalidArgumentError
        x1 or x2 has another shape, or their row counts differ.
    porient.TooFewError
        n < 8.
    porient.DegenerateError
        The correspondences do not determine F (fewer than 8 distinct points, a critical
        configuration).
    """
    x1, x2 = _pair(x1, x2)
    F = np.empty(9)
    check(_f8(x1.shape[0], ptr(x1), ptr(x2), ptr(F)), "fundamental_8pt", (("x1", x1), ("x2", x2)),
          too_few("x1", x1.shape[0], 8, "the 8-point algorithm"))
    return F.reshape(3, 3)


def fundamental_7pt(x1: ArrayLike, x2: ArrayLike) -> list[NDArray[np.float64]]:
    """List of 1 or 3 solutions F (3,3) from exactly 7 correspondences; x1ᵀ F x2 = 0.

    Parameters
    ----------
    x1, x2 : array_like, shape (7, 2), (7, 3) or (7, 1, 2)
        Corresponding image points in images 1 and 2, Euclidean or homogeneous; row i of x1
        corresponds to row i of x2.

    Returns
    -------
    list of ndarray, shape (3, 3)
        1 or 3 solutions, each of rank 2 with x1ᵀ F x2 = 0, unit Frobenius norm.

    Raises
    ------
    porient.InvalidArgumentError
        x1 or x2 has another shape, or not exactly 7 correspondences.
    porient.DegenerateError
        The 7 correspondences do not determine a pencil of solutions.
    """
    x1, x2 = _pair(x1, x2)
    if x1.shape[0] != 7:
        raise InvalidArgumentError(f"fundamental_7pt: x1: {x1.shape[0]} points, the 7-point "
                                   "solver needs exactly 7", 1)
    F, n = np.empty(27), ctypes.c_int(0)
    check(_f7(ptr(x1), ptr(x2), ptr(F), ctypes.byref(n)), "fundamental_7pt",
          (("x1", x1), ("x2", x2)))
    return [F[9 * k:9 * k + 9].reshape(3, 3).copy() for k in range(n.value)]


def focal_lengths_from_fundamental(F: ArrayLike, pp1: ArrayLike,
                                   pp2: ArrayLike) -> tuple[float, float]:
    """(f1, f2), the principal distances (pixels) by Bougnoux's formula, for zero skew and
    unit aspect, principal points pp1, pp2 (x, y) in pixels.

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix with x1ᵀ F x2 = 0 (the transpose of OpenCV's), any scale.
    pp1, pp2 : array_like, shape (2,)
        Principal points (x, y) of images 1 and 2, pixels.

    Returns
    -------
    f1, f2 : float
        Principal distances of cameras 1 and 2, pixels.

    Raises
    ------
    porient.InvalidArgumentError
        F is not (3, 3), or pp1 or pp2 does not have 2 elements.
    porient.DegenerateError
        Bougnoux's formula is undefined or gives f² ≤ 0 (e.g. optical axes that meet, noise).
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    F, pp1, pp2 = matrix(F, (3, 3), "F"), vec(pp1, 2, "pp1"), vec(pp2, 2, "pp2")
    f1, f2 = ctypes.c_double(), ctypes.c_double()
    check(_focal(ptr(F), ptr(pp1), ptr(pp2), ctypes.byref(f1), ctypes.byref(f2)),
          "focal_lengths_from_fundamental", (("F", F), ("pp1", pp1), ("pp2", pp2)))
    return f1.value, f2.value
