"""Spatial resection with a calibrated camera (EN §4.2, DE §3.3): P3P (Lambda
Twist), the least-squares PnP with cheirality, the maximum-likelihood refinement with
optional c, xH, yH, and RANSAC over P3P.

Conventions: P = K R [I | −X0], R world → camera (det R = +1), the camera looking along +z;
see include/porient/resection.h.
"""

from __future__ import annotations

import ctypes
from typing import Any, Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import (InvalidArgumentError, c_double_p, c_int, c_int_p, c_size, check, fn, mat,
                   points2, points3, ptr, rows, same_rows, too_few)
from .robust import (MEST_TUKEY, SCORE_MSAC, _Options, _c_size_p, _info_dict, _kw,
                     _options)

__all__ = [
    "resection_p3p", "resection", "refine_resection", "ransac_resection",
    "resection_p3l", "resection_lines",
    "RESECT_FOCAL", "RESECT_PRINCIPAL",
]

RESECT_FOCAL = 1
RESECT_PRINCIPAL = 2

_p3p = fn("po_resection_p3p", c_int, c_double_p, c_double_p, c_double_p, c_double_p, c_int_p)
_pnp = fn("po_resection", c_int, c_size, c_double_p, c_double_p, c_double_p, c_double_p,
          c_double_p)
_refine = fn("po_refine_resection", c_int, c_size, c_double_p, c_double_p, ctypes.c_uint,
             c_double_p, c_double_p, c_double_p, c_double_p)
_ransac = fn("po_ransac_resection", c_int, c_size, c_double_p, c_double_p, c_double_p,
             ctypes.POINTER(_Options), c_double_p, c_double_p, ctypes.c_char_p, _c_size_p)


def _pair(x: ArrayLike, X: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    a, b = points2(x, "x"), points3(X, "X")
    if a.shape[0] != b.shape[0]:
        raise InvalidArgumentError("x and X must have the same number of rows", 1)
    return a, b


def resection_p3p(x: ArrayLike, X: ArrayLike
                  ) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """Every real solution (≤ 4) of the resection from three points, by Lambda Twist.

    Parameters
    ----------
    x : array_like, shape (3, 2) or (3, 3)
        Reduced image points K⁻¹ x (normalised camera coordinates), Euclidean or
        homogeneous.
    X : array_like, shape (3, 3) or (3, 4)
        Object points, Euclidean or homogeneous (finite).

    Returns
    -------
    list of (R, X0)
        The solutions with all three points in front, by increasing distance of the first
        point from the centre: R (3, 3) world → camera, X0 (3,) the centre. May be empty.

    Raises
    ------
    porient.InvalidArgumentError
        Not three points of a valid shape.
    porient.DegenerateError
        Collinear object points, two equal rays, a point at infinity.
    porient.NonFiniteError
        A NaN or infinite entry.
    """
    a, b = _pair(x, X)
    if a.shape[0] != 3:
        raise InvalidArgumentError("P3P takes exactly three points", 1)
    R = np.empty(36)
    X0 = np.empty(12)
    nsol = ctypes.c_int(0)
    check(_p3p(ptr(a), ptr(b), ptr(R), ptr(X0), ctypes.byref(nsol)), "resection_p3p")
    return [(R[9 * k:9 * k + 9].reshape(3, 3).copy(), X0[3 * k:3 * k + 3].copy())
            for k in range(nsol.value)]


def resection(x: ArrayLike, X: ArrayLike, K: ArrayLike
              ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The least-squares resection (PnP) with known K from n ≥ 4 points, planar or not.

    Minimises the reprojection error in pixels over the cameras that see every point in
    front (P3P starts on spread triples, Levenberg–Marquardt on all points).

    Parameters
    ----------
    x : array_like, shape (n, 2) or (n, 3)
        Image points in pixels.
    X : array_like, shape (n, 3) or (n, 4)
        Object points (finite).
    K : array_like, shape (3, 3)
        Calibration matrix (upper triangular, any scale).

    Returns
    -------
    R : ndarray, shape (3, 3)
        Rotation world → camera.
    X0 : ndarray, shape (3,)
        Projection centre; P = K R [I | −X0].

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong or the row counts differ.
    porient.TooFewError
        n < 4.
    porient.DegenerateError
        K singular or not upper triangular, collinear object points, a point at infinity,
        or no camera sees every point in front.
    porient.NonFiniteError
        A NaN or infinite entry.
    """
    a, b = _pair(x, X)
    Km = mat(K, 3, 3, "K")
    R = np.empty(9)
    X0 = np.empty(3)
    check(_pnp(a.shape[0], ptr(a), ptr(b), ptr(Km), ptr(R), ptr(X0)), "resection")
    return R.reshape(3, 3), X0


def refine_resection(x: ArrayLike, X: ArrayLike, K: ArrayLike, R: ArrayLike, X0: ArrayLike,
                     flags: int = 0
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                NDArray[np.float64], float]:
    """Maximum-likelihood resection from a start: R, X0 and, by flags, c and xH, yH.

    Parameters
    ----------
    x, X : array_like
        Image points (pixels, (n,2)/(n,3)) and object points ((n,3)/(n,4)), n ≥ 4.
    K : array_like, shape (3, 3)
        Calibration (the start of c, xH, yH when flags ask).
    R, X0 : array_like, shapes (3, 3) and (3,)
        The start pose.
    flags : int, optional
        0, RESECT_FOCAL (c), RESECT_PRINCIPAL (xH, yH), or both.

    Returns
    -------
    K : ndarray, shape (3, 3)
        K / K33, refined where flags ask.
    R : ndarray, shape (3, 3)
    X0 : ndarray, shape (3,)
    rms : float
        √(Σ‖r‖² / n) in pixels at the result.

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong, or an unknown flag.
    porient.TooFewError
        Too few points for the parameters.
    porient.DegenerateError
        K singular, a point behind the start camera, a singular normal matrix.
    porient.NonFiniteError
        A NaN or infinite entry.
    """
    a, b = _pair(x, X)
    Km = mat(K, 3, 3, "K").reshape(-1).copy()
    Rm = mat(R, 3, 3, "R").reshape(-1).copy()
    C = np.ascontiguousarray(X0, dtype=np.float64).reshape(-1).copy()
    if C.size != 3:
        raise InvalidArgumentError("X0 must have 3 elements", 1)
    rms = ctypes.c_double(0.0)
    if flags < 0:
        raise InvalidArgumentError("flags must be ≥ 0", 1)
    check(_refine(a.shape[0], ptr(a), ptr(b), ctypes.c_uint(int(flags)), ptr(Km), ptr(Rm),
                  ptr(C), ctypes.byref(rms)), "refine_resection")
    Km = Km / Km[8]  # K / K33 whether or not it was refined
    return Km.reshape(3, 3), Rm.reshape(3, 3), C, float(rms.value)


def ransac_resection(x: ArrayLike, X: ArrayLike, K: ArrayLike, threshold: float = 1.0,
                     seed: int = 0, confidence: float = 0.999, max_iterations: int = 0,
                     scoring: int = SCORE_MSAC, local_optimization: bool = True,
                     mestimator: int = MEST_TUKEY, mestimator_scale: float = 0.0,
                     quality: ArrayLike | None = None,
                     progress: Callable[[int, int, int], bool] | None = None
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64], dict[str, Any]]:
    """Robust resection with known K: P3P LO-MSAC, reprojection threshold in pixels.

    Parameters
    ----------
    x : array_like, shape (n, 2) or (n, 3)
        Image points (pixels).
    X : array_like, shape (n, 3) or (n, 4)
        Object points (finite); row i of X corresponds to row i of x.
    K : array_like, shape (3, 3)
        Calibration matrix.
    threshold : float, optional
        Inlier threshold on the reprojection error in pixels (a point behind the camera is
        an outlier); > 0.
    seed, confidence, max_iterations, scoring, local_optimization : optional
        As `ransac_dlt`.
    mestimator, mestimator_scale, quality, progress : optional
        As `ransac_dlt`.

    Returns
    -------
    R : ndarray, shape (3, 3)
    X0 : ndarray, shape (3,)
    info : dict
        The statistics of `ransac_fundamental`'s info (inliers, n_inliers, …).

    Raises
    ------
    porient.InvalidArgumentError
        A shape or an option is wrong.
    porient.TooFewError
        n < 4.
    porient.NonFiniteError
        A NaN or infinite entry.
    porient.DegenerateError
        K singular, or no sample gave a pose.
    porient.CancelledError
        progress returned True.
    """
    a, b = _pair(x, X)
    Km = mat(K, 3, 3, "K")
    n = a.shape[0]
    o, info, keep = _options(n, **_kw(threshold, seed, confidence, max_iterations, scoring,
                                      local_optimization, mestimator, mestimator_scale, True,
                                      quality, progress))
    mask = np.zeros(n, dtype=np.uint8)
    cnt = ctypes.c_size_t(0)
    R = np.empty(9)
    X0 = np.empty(3)
    st = _ransac(n, ptr(a), ptr(b), ptr(Km), ctypes.byref(o), ptr(R), ptr(X0),
                 mask.ctypes.data_as(ctypes.c_char_p), ctypes.byref(cnt))
    del keep
    check(st, "ransac_resection")
    return R.reshape(3, 3), X0, _info_dict(info, mask)


_p3l = fn("po_resection_p3l", c_int, c_double_p, c_double_p, c_double_p, c_double_p, c_int_p)
_pnl = fn("po_resection_lines", c_int, c_size, c_double_p, c_double_p, c_size, c_double_p,
          c_double_p, c_double_p, c_double_p, c_double_p)


def resection_p3l(l: ArrayLike, L: ArrayLike
                  ) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """Every real solution (≤ 8) of the resection from three straight lines (P3L).

    Parameters
    ----------
    l : array_like, shape (3, 3)
        Reduced homogeneous image lines Kᵀ l (l in pixels), any scale and sign.
    L : array_like, shape (3, 6)
        Plücker object lines (direction, moment), row i the line whose image is l[i].

    Returns
    -------
    list of (R, X0)
        The solutions in a deterministic order: R (3, 3) world → camera, X0 (3,) the
        centre, P = K R [I | −X0]. No cheirality test (a line has no side).

    Raises
    ------
    porient.InvalidArgumentError
        Not three lines of a valid shape.
    porient.DegenerateError
        A line at infinity or off the Plücker condition, parallel lines, image lines through
        one point (object lines through one point or the centre).
    porient.NonFiniteError
        A NaN or infinite entry.
    """
    a, b = rows(l, 3, "l"), rows(L, 6, "L")
    same_rows(("l", a), ("L", b), unit="lines")
    if a.shape[0] != 3:
        raise InvalidArgumentError(f"l: {a.shape[0]} lines, P3L takes exactly three", 1)
    R = np.empty(72)
    X0 = np.empty(24)
    nsol = ctypes.c_int(0)
    check(_p3l(ptr(a), ptr(b), ptr(R), ptr(X0), ctypes.byref(nsol)), "resection_p3l",
          (("l", a), ("L", b)))
    return [(R[9 * k:9 * k + 9].reshape(3, 3).copy(), X0[3 * k:3 * k + 3].copy())
            for k in range(nsol.value)]


def resection_lines(l: ArrayLike, L: ArrayLike, K: ArrayLike, x: ArrayLike | None = None,
                    X: ArrayLike | None = None
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The least-squares resection with known K from straight lines, alone or with points
    (PnL), n_lines + n_points ≥ 3.

    Minimises Σ ‖x − π(K R (X − X0))‖² over the points (pixels) plus Σ c² sin² θ over the
    lines, θ the angle between the observed projection plane Kᵀ l and the plane through the
    centre and L, c = √(K11 K22) (about the pixel distance of the image lines near the
    principal point; no end points needed). Minimal samples (3 lines, 2 lines + 1 point,
    1 line + 2 points, 3 points) scored on all data, the best refined by Levenberg–Marquardt.
    Every point in front of the camera.

    Parameters
    ----------
    l : array_like, shape (n, 3)
        Homogeneous image lines in pixels (n may be 0 with points).
    L : array_like, shape (n, 6)
        Plücker object lines (direction, moment), row i the line whose image is l[i].
    K : array_like, shape (3, 3)
        Calibration matrix (upper triangular, any scale).
    x : array_like, shape (m, 2) or (m, 3), optional
        Image points in pixels.
    X : array_like, shape (m, 3) or (m, 4), optional
        Object points (finite), row j the point whose image is x[j].

    Returns
    -------
    R : ndarray, shape (3, 3)
        Rotation world → camera.
    X0 : ndarray, shape (3,)
        Projection centre; P = K R [I | −X0].

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong, the row counts differ, or only one of x, X is given.
    porient.TooFewError
        Fewer than three lines and points together.
    porient.DegenerateError
        K singular or not upper triangular, a line or point at infinity, a line off the
        Plücker condition, or a configuration that leaves the pose free (parallel lines
        alone, lines through one point alone, lines through the centre).
    porient.NonFiniteError
        A NaN or infinite entry.
    """
    a = rows(l, 3, "l") if np.size(l) else np.empty((0, 3))
    b = rows(L, 6, "L") if np.size(L) else np.empty((0, 6))
    same_rows(("l", a), ("L", b), unit="lines")
    if (x is None) != (X is None):
        raise InvalidArgumentError("x and X: give both or neither", 1)
    xp = points2(x, "x") if x is not None and np.size(x) else None
    Xp = points3(X, "X") if X is not None and np.size(X) else None
    if (xp is None) != (Xp is None):
        raise InvalidArgumentError("x and X must have the same number of rows", 1)
    nx = 0
    if xp is not None and Xp is not None:
        nx = same_rows(("x", xp), ("X", Xp))
    Km = mat(K, 3, 3, "K")
    R = np.empty(9)
    X0 = np.empty(3)
    n = a.shape[0] + nx
    check(_pnl(a.shape[0], ptr(a), ptr(b), nx, ptr(xp), ptr(Xp), ptr(Km), ptr(R), ptr(X0)),
          "resection_lines", (("l", a), ("L", b), ("x", xp), ("X", Xp), ("K", Km)),
          too_few("l, x", n, 3, "the resection from lines and points", "lines and points"))
    return R.reshape(3, 3), X0
