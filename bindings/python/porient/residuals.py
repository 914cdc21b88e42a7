"""Per-observation residuals of an estimate, in pixels: what the robust estimators score and
what the tool's ``--residuals FILE`` writes, one value per observation, inlier or not.

- fundamental_residuals: the Sampson distance of each correspondence (po_sampson_distance),
  d = |x1ᵀ F x2| / √((F x2)₁² + (F x2)₂² + (Fᵀ x1)₁² + (Fᵀ x1)₂²), pixels;
- essential_residuals: the same under F = K1⁻ᵀ E K2⁻¹ (po_fundamental_from_essential),
  pixels (the threshold of ransac_essential is in pixels too);
- dlt_residuals: the reprojection error ‖x − P X‖ (Euclidean, after the division by the
  third coordinate), pixels;
- trifocal_residuals: the point transfer error into image 3 (EN (7), po_trifocal_transfer),
  ‖x3 − t(x1, x2)‖, pixels.

NaN where an observation has no residual (a point at infinity or on an epipole, a transfer
to infinity), as the tool writes "-". The robust estimators' info holds these values as
``info["residuals"]``: its ``rms`` is their root mean square over the inliers, and an
observation is an inlier when its residual is ≤ threshold.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import addr, c_double_p, c_int, check, fn, fn_addr, matrix, points2, points3, ptr, \
    same_rows

__all__ = ["fundamental_residuals", "essential_residuals", "dlt_residuals",
           "trifocal_residuals"]

_transfer = fn_addr("po_trifocal_transfer", c_int, 4)
_f_from_e = fn("po_fundamental_from_essential", c_int, c_double_p, c_double_p, c_double_p,
               c_double_p)


def _sampson_rows(F: NDArray[np.float64], a: NDArray[np.float64],
                  b: NDArray[np.float64]) -> NDArray[np.float64]:
    """The Sampson distance of each row pair as po_sampson_distance defines it (points
    scaled to w = 1, F scaled by max |F_ij| when that is outside [1e-100, 1e100], NaN where
    it fails: a point at infinity, both epipolar lines vanishing to 1e-12 of the products
    they sum, a non-finite input or result), over all rows at once in numpy: a ctypes call
    per row cost 40% of a robust F's run on 2000 points."""
    Fm = np.asarray(F, dtype=np.float64).reshape(3, 3)
    n = a.shape[0]
    s = float(np.max(np.abs(Fm))) if np.isfinite(Fm).all() else np.nan
    if not s > 0:
        return np.full(n, np.nan)
    if not 1e-100 <= s <= 1e100:
        Fm = Fm / s
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ok = (a[:, 2] ** 2 > 1e-30 * np.einsum("ij,ij->i", a, a)) & \
             (b[:, 2] ** 2 > 1e-30 * np.einsum("ij,ij->i", b, b))
        u1, u2 = a / a[:, 2:], b / b[:, 2:]
        l1, l2 = u2 @ Fm.T, u1 @ Fm  # F u2, Fᵀ u1
        r = np.einsum("ij,ij->i", u1, l1)  # x1ᵀ F x2
        g = l1[:, 0] ** 2 + l1[:, 1] ** 2 + l2[:, 0] ** 2 + l2[:, 1] ** 2
        Fa = np.abs(Fm)
        # Σ_ij |F_ij| |u_j| = |u| · (column sums of |F|); transposed, the row sums
        van1 = ~(np.hypot(l1[:, 0], l1[:, 1]) > 1e-12 * (np.abs(u2) @ Fa.sum(axis=0)))
        van2 = ~(np.hypot(l2[:, 0], l2[:, 1]) > 1e-12 * (np.abs(u1) @ Fa.sum(axis=1)))
        d = np.abs(r) / np.sqrt(g)
    d[~ok | ~(g > 0) | (van1 & van2) | ~np.isfinite(d)] = np.nan
    return d


def fundamental_residuals(F: ArrayLike, x1: ArrayLike, x2: ArrayLike) -> NDArray[np.float64]:
    """The Sampson distance of each correspondence under F, pixels, NaN where it has none.

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix with x1ᵀ F x2 = 0 (the transpose of OpenCV's).
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points, pixels.

    Returns
    -------
    ndarray, shape (n,)
        Sampson distances, pixels; NaN for a point at infinity or on its epipole.

    Raises
    ------
    porient.InvalidArgumentError
        F is not (3, 3), x1 or x2 has another shape, or their row counts differ.
    """
    Fa, a, b = matrix(F, (3, 3), "F"), points2(x1, "x1"), points2(x2, "x2")
    same_rows(("x1", a), ("x2", b))
    return _sampson_rows(Fa, a, b)


def essential_residuals(E: ArrayLike, x1: ArrayLike, x2: ArrayLike, K1: ArrayLike,
                        K2: ArrayLike) -> NDArray[np.float64]:
    """The Sampson distance of each pixel correspondence under F = K1⁻ᵀ E K2⁻¹, pixels.

    Parameters
    ----------
    E : array_like, shape (3, 3)
        Essential matrix with n1ᵀ E n2 = 0 for n = K⁻¹ x.
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points, pixels.
    K1, K2 : array_like, shape (3, 3)
        Calibration matrices.

    Returns
    -------
    ndarray, shape (n,)
        Sampson distances, pixels; NaN where a correspondence has none.

    Raises
    ------
    porient.InvalidArgumentError
        An argument has another shape, or the row counts differ.
    porient.DegenerateError
        K1 or K2 is singular.
    porient.NonFiniteError
        E, K1 or K2 has a NaN or infinite entry.
    """
    Ea, k1, k2 = matrix(E, (3, 3), "E"), matrix(K1, (3, 3), "K1"), matrix(K2, (3, 3), "K2")
    a, b = points2(x1, "x1"), points2(x2, "x2")
    same_rows(("x1", a), ("x2", b))
    F = np.empty(9)
    check(_f_from_e(ptr(Ea), ptr(k1), ptr(k2), ptr(F)), "essential_residuals",
          (("E", Ea), ("K1", k1), ("K2", k2)))
    return _sampson_rows(F, a, b)


def dlt_residuals(P: ArrayLike, x: ArrayLike, X: ArrayLike) -> NDArray[np.float64]:
    """The reprojection error ‖x − P X‖ of each point, pixels (Euclidean coordinates).

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix, any scale.
    x : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Image points, pixels.
    X : array_like, shape (n, 3), (n, 4) or (n, 1, 3)
        Object points.

    Returns
    -------
    ndarray, shape (n,)
        Reprojection errors, pixels; NaN (or inf) for a point projected to infinity.

    Raises
    ------
    porient.InvalidArgumentError
        An argument has another shape, or the row counts differ.
    """
    Pa = matrix(P, (3, 4), "P").reshape(3, 4)
    a, b = points2(x, "x"), points3(X, "X")
    same_rows(("x", a), ("X", b))
    p = b @ Pa.T
    with np.errstate(divide="ignore", invalid="ignore"):
        u = p[:, :2] / p[:, 2:] - a[:, :2] / a[:, 2:]
    return np.hypot(u[:, 0], u[:, 1])


def trifocal_residuals(T: ArrayLike, x1: ArrayLike, x2: ArrayLike,
                       x3: ArrayLike) -> NDArray[np.float64]:
    """The point transfer error into image 3 of each triplet, ‖x3 − t(x1, x2)‖, pixels.

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T(i,j,k).
    x1, x2, x3 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points of the three images, pixels.

    Returns
    -------
    ndarray, shape (n,)
        Transfer errors, pixels; NaN where the transfer fails or goes to infinity.

    Raises
    ------
    porient.InvalidArgumentError
        An argument has another shape, or the row counts differ.
    """
    Ta = matrix(T, (3, 3, 3), "T")
    a, b, c = points2(x1, "x1"), points2(x2, "x2"), points2(x3, "x3")
    n = same_rows(("x1", a), ("x2", b), ("x3", c))
    t = np.empty((n, 3))
    pT, pa, pb, pt = addr(Ta), addr(a), addr(b), addr(t)
    for i in range(n):
        if _transfer(pT, pa + 24 * i, pb + 24 * i, pt + 24 * i):
            t[i] = np.nan
    with np.errstate(divide="ignore", invalid="ignore"):
        u = t[:, :2] / t[:, 2:] - c[:, :2] / c[:, 2:]
        r = np.hypot(u[:, 0], u[:, 1])
    r[~np.isfinite(r)] = np.nan
    return r

