"""Uncertainty of the one- and two-image estimates (docs/uncertainty.md).

First-order covariances of the estimates as the C library returns them, the variance factor
σ0, and the test of a correspondence against an uncertain F. Observation precision: a
``sigma`` (pixels) for both coordinates of every point, or ``cov`` arrays of the 2×2
covariance of each point, shape (n, 2, 2) or (n, 4). Covariances are for the returned
quantities exactly as normalised (‖P‖ = 1, ‖F‖ = 1, ‖E‖ = √2, with their signs) and for the
given sigma; the empirical covariance is σ0² times it. Homogeneous quantities have singular
covariances (rank P 11, F 7, E 5).
"""

from __future__ import annotations

import ctypes
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import one_point, same_count, square_cov, weight_vector
from ._lib import (InvalidArgumentError, c_double_p, c_int, c_size, check, fn, mat, points2,
                   points3, ptr, vec)

__all__ = [
    "dlt_covariance", "dlt_covariance_weighted", "refine_projection_covariance", "decompose_krx_covariance",
    "fundamental_covariance", "fundamental_covariance_weighted", "epipolar_line_covariance", "test_epipolar",
    "essential_covariance", "relative_orientation_covariance", "triangulate_covariance",
    "CHI2_1_95",
]

#: the 95 % quantile of χ² with 1 degree of freedom (reject po_test_epipolar above it)
CHI2_1_95 = 3.841458820694124

_P_ARGS = (c_size, c_double_p, c_double_p, c_double_p, ctypes.c_double,
           c_double_p, c_double_p, c_double_p)
_dltc = fn("po_dlt_covariance", c_int, *_P_ARGS)
_dltcw = fn("po_dlt_covariance_weighted", c_int, c_size, c_double_p, c_double_p, c_double_p,
            c_double_p, ctypes.c_double, c_double_p, c_double_p, c_double_p)
_refc = fn("po_refine_projection_covariance", c_int, *_P_ARGS)
_krxc = fn("po_decompose_krx_covariance", c_int, c_double_p, c_double_p, c_double_p)
_F_ARGS = (c_size, c_double_p, c_double_p, c_double_p, c_double_p,
           ctypes.c_double, c_double_p, c_double_p, c_double_p)
_fc = fn("po_fundamental_covariance", c_int, *_F_ARGS)
_fcw = fn("po_fundamental_covariance_weighted", c_int, c_size, c_double_p, c_double_p,
          c_double_p, c_double_p, c_double_p, ctypes.c_double, c_double_p, c_double_p,
          c_double_p)
_ec = fn("po_essential_covariance", c_int, *_F_ARGS)
_rtc = fn("po_relative_orientation_covariance", c_int, c_size, c_double_p, c_double_p,
          c_double_p, c_double_p, ctypes.c_double, c_double_p, c_double_p,
          c_double_p, c_double_p, c_double_p)
_elc = fn("po_epipolar_line_covariance", c_int, c_double_p, c_double_p, c_double_p, c_double_p,
          c_double_p, c_double_p)
_tep = fn("po_test_epipolar", c_int, c_double_p, c_double_p, c_double_p, c_double_p,
          c_double_p, c_double_p, ctypes.c_double, c_double_p)
_trc = fn("po_triangulate_covariance", c_int, c_double_p, c_double_p, c_double_p, c_double_p,
          c_double_p, c_double_p, ctypes.c_double, c_double_p, c_double_p)


def _cov2(cov: ArrayLike | None, n: int, name: str) -> NDArray[np.float64] | None:
    """The (n, 4) contiguous copy of n 2×2 covariances ((n,2,2) or (n,4)), or None."""
    if cov is None:
        return None
    a = np.ascontiguousarray(cov, dtype=np.float64)
    ok = a.shape in ((n, 2, 2), (n, 4)) or (n == 1 and a.shape in ((2, 2), (4,)))
    if not ok:
        raise InvalidArgumentError(f"{name} must have shape ({n},2,2) or ({n},4), "
                                   f"got {a.shape}", 1)
    return a.reshape(n, 4).copy()


def _projection(f: Any, what: str, x: ArrayLike, X: ArrayLike, P: ArrayLike, sigma: float,
                cov: ArrayLike | None) -> tuple[NDArray[np.float64], float]:
    a, b = points2(x, "x"), points3(X, "X")
    n = same_count("rows", ("x", a), ("X", b))
    c = _cov2(cov, n, "cov")
    Pm = mat(P, 3, 4, "P")
    C = np.empty((12, 12))
    s0 = np.empty(1)
    check(f(n, ptr(a), ptr(b), ptr(c), float(sigma), ptr(Pm), ptr(C), ptr(s0)), what)
    return C, float(s0[0])


def dlt_covariance(x: ArrayLike, X: ArrayLike, P: ArrayLike, sigma: float = 1.0,
                   cov: ArrayLike | None = None) -> tuple[NDArray[np.float64], float]:
    """First-order covariance of the DLT's P (po_dlt_covariance) and σ0.

    Parameters
    ----------
    x : array_like, shape (n, 2) or (n, 3)
        Image points (pixels), n ≥ 6.
    X : array_like, shape (n, 3) or (n, 4)
        Object points (certain).
    P : array_like, shape (3, 4)
        The estimate of `porient.dlt` (‖P‖ = 1).
    sigma : float, optional
        Standard deviation of each image coordinate, pixels (used when cov is None).
    cov : array_like, shape (n, 2, 2) or (n, 4), optional
        The 2×2 covariance of each image point, pixels².

    Returns
    -------
    cov_P : ndarray, shape (12, 12)
        Covariance of vec P (row-major), rank 11 (the tangent of ‖P‖ = 1).
    sigma0 : float
        √(Ω / (2n − 11)) from the reprojection residuals; ≈ 1 when sigma is the true noise.

    Raises
    ------
    porient.InvalidArgumentError
        A shape, sigma ≤ 0, or a covariance not symmetric positive definite.
    porient.TooFewError
        n < 6.
    porient.NonFiniteError
        NaN or Inf in the input.
    porient.DegenerateError
        The configuration leaves P undetermined (e.g. coplanar object points).
    """
    return _projection(_dltc, "dlt_covariance", x, X, P, sigma, cov)


def dlt_covariance_weighted(x: ArrayLike, X: ArrayLike, w: ArrayLike, P: ArrayLike,
                            sigma: float = 1.0, cov: ArrayLike | None = None
                            ) -> tuple[NDArray[np.float64], float]:
    """First-order covariance of the weighted DLT of the robust refits and σ0.

    The refit of `porient.ransac_dlt` and `porient.refine_dlt`: the DLT's rows times √wᵢ,
    the weights held fixed (their dependence on the data acts at second order).

    Parameters
    ----------
    x : array_like, shape (n, 2) or (n, 3)
        Image points (pixels): those of positive weight (the refit's conditioning).
    X : array_like, shape (n, 3) or (n, 4)
        Object points (certain).
    w : array_like, shape (n,)
        Weights ≥ 0: the M-estimator's weights of the returned P, or 1 for the inliers of a
        refit without M-estimation.
    P : array_like, shape (3, 4)
        The estimate (‖P‖ = 1).
    sigma : float, optional
        Standard deviation of each image coordinate, pixels (used when cov is None).
    cov : array_like, shape (n, 2, 2) or (n, 4), optional
        The 2×2 covariance of each image point, pixels².

    Returns
    -------
    cov_P : ndarray, shape (12, 12)
        Covariance of vec P (row-major), rank 11.
    sigma0 : float
        √(Ω / (2 Σ wᵢ − 11)), Ω the weighted reprojection residuals.

    Raises
    ------
    porient.InvalidArgumentError
        A shape, sigma ≤ 0, a negative weight, or a covariance not symmetric positive
        definite.
    ValueError
        w does not have n entries.
    porient.TooFewError
        Fewer than 6 positive weights, or 2 Σ wᵢ ≤ 11.
    porient.NonFiniteError
        NaN or Inf in the input.
    porient.DegenerateError
        The weighted configuration leaves P undetermined.
    """
    a, b = points2(x, "x"), points3(X, "X")
    if a.shape[0] != b.shape[0]:
        raise InvalidArgumentError("x and X must have the same number of rows", 1)
    n = a.shape[0]
    ww = weight_vector(w, n, "point")
    c = _cov2(cov, n, "cov")
    Pm = mat(P, 3, 4, "P")
    C = np.empty((12, 12))
    s0 = np.empty(1)
    check(_dltcw(n, ptr(a), ptr(b), ptr(ww), ptr(c), float(sigma), ptr(Pm), ptr(C), ptr(s0)),
          "dlt_covariance_weighted")
    return C, float(s0[0])


def refine_projection_covariance(x: ArrayLike, X: ArrayLike, P: ArrayLike, sigma: float = 1.0,
                                 cov: ArrayLike | None = None
                                 ) -> tuple[NDArray[np.float64], float]:
    """Covariance of the maximum-likelihood P of `porient.refine_projection` and σ0.

    Parameters
    ----------
    x : array_like, shape (n, 2) or (n, 3)
        Image points (pixels), n ≥ 6.
    X : array_like, shape (n, 3) or (n, 4)
        Object points (certain).
    P : array_like, shape (3, 4)
        The refined estimate of `porient.refine_projection` (‖P‖ = 1).
    sigma : float, optional
        Standard deviation of each image coordinate, pixels (used when cov is None).
    cov : array_like, shape (n, 2, 2) or (n, 4), optional
        The 2×2 covariance of each image point, pixels².

    Returns
    -------
    cov_P : ndarray, shape (12, 12)
        Inverse of the Gauss–Newton normal matrix in the tangent of ‖P‖ = 1 (rank 11).
    sigma0 : float
        √(Ω / (2n − 11)).

    Raises
    ------
    porient.Error
        As `dlt_covariance`.
    """
    return _projection(_refc, "refine_projection_covariance", x, X, P, sigma, cov)


def decompose_krx_covariance(P: ArrayLike, cov_P: ArrayLike) -> NDArray[np.float64]:
    """Covariance of the 11 parameters of P = λ K R [I | −X0].

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix.
    cov_P : array_like, shape (12, 12)
        Its covariance (e.g. from `dlt_covariance`).

    Returns
    -------
    cov : ndarray, shape (11, 11)
        In the order c, s, m, xH, yH (as `porient.calibration_to_params`), ω, φ, κ (radians,
        as `porient.rotation_to_opk`), X0x, X0y, X0z.

    Raises
    ------
    porient.InvalidArgumentError
        A shape, or cov_P not symmetric positive semi-definite.
    porient.NonFiniteError
        NaN or Inf.
    porient.DegenerateError
        P has a singular left 3×3, or φ = ±π/2 (gimbal lock).
    """
    Pm = mat(P, 3, 4, "P")
    C = square_cov(cov_P, 12, "cov_P")
    out = np.empty((11, 11))
    check(_krxc(ptr(Pm), ptr(C), ptr(out)), "decompose_krx_covariance")
    return out


def _pair(x1: ArrayLike, x2: ArrayLike, cov1: ArrayLike | None, cov2: ArrayLike | None
          ) -> tuple[int, NDArray[np.float64], NDArray[np.float64], Any, Any]:
    a, b = points2(x1, "x1"), points2(x2, "x2")
    n = same_count("rows", ("x1", a), ("x2", b))
    return n, a, b, _cov2(cov1, n, "cov1"), _cov2(cov2, n, "cov2")


def _epipolar(f: Any, what: str, x1: ArrayLike, x2: ArrayLike, M: ArrayLike, sigma: float,
              cov1: ArrayLike | None, cov2: ArrayLike | None
              ) -> tuple[NDArray[np.float64], float]:
    n, a, b, c1, c2 = _pair(x1, x2, cov1, cov2)
    Mm = mat(M, 3, 3, what[0])
    C = np.empty((9, 9))
    s0 = np.empty(1)
    check(f(n, ptr(a), ptr(b), ptr(c1), ptr(c2), float(sigma), ptr(Mm), ptr(C), ptr(s0)), what)
    return C, float(s0[0])


def fundamental_covariance(x1: ArrayLike, x2: ArrayLike, F: ArrayLike, sigma: float = 1.0,
                           cov1: ArrayLike | None = None, cov2: ArrayLike | None = None
                           ) -> tuple[NDArray[np.float64], float]:
    """First-order covariance of the 8-point F (`porient.fundamental_8pt`) and σ0.

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2) or (n, 3)
        Corresponding image points, n ≥ 8 (x1ᵀ F x2 = 0).
    F : array_like, shape (3, 3)
        The estimate (unit norm, rank 2).
    sigma : float, optional
        Standard deviation of each coordinate, pixels (where cov1 / cov2 is None).
    cov1, cov2 : array_like, shape (n, 2, 2) or (n, 4), optional
        Covariances of the points of image 1 and 2.

    Returns
    -------
    cov_F : ndarray, shape (9, 9)
        Covariance of vec F (row-major), rank 7: null space vec F and vec(e1 e2ᵀ).
    sigma0 : float
        √(Ω / (n − 7)), Ω the sum of squared Sampson distances in units of sigma.

    Raises
    ------
    porient.InvalidArgumentError
        A shape, sigma ≤ 0, or a covariance not symmetric positive definite.
    porient.TooFewError
        n < 8.
    porient.NonFiniteError
        NaN or Inf.
    porient.DegenerateError
        F undetermined by the configuration, rank F < 2, or a point at infinity.
    """
    return _epipolar(_fc, "fundamental_covariance", x1, x2, F, sigma, cov1, cov2)


def fundamental_covariance_weighted(x1: ArrayLike, x2: ArrayLike, w: ArrayLike, F: ArrayLike,
                                    sigma: float = 1.0, cov1: ArrayLike | None = None,
                                    cov2: ArrayLike | None = None
                                    ) -> tuple[NDArray[np.float64], float]:
    """First-order covariance of the weighted 8-point F of the robust refits and σ0.

    The refit of `porient.ransac_fundamental` and `porient.refine_fundamental`: rows
    √wᵢ (x̃1ᵢ ⊗ x̃2ᵢ)ᵀ conditioned over all the observations, then the rank-2 step; the
    weights held fixed (their dependence on the data acts at second order).

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2) or (n, 3)
        All the correspondences the refit saw (the outliers too: they condition it).
    w : array_like, shape (n,)
        Weights ≥ 0: the M-estimator's weights of the returned F, or 1 for the inliers and
        0 for the others of a refit without M-estimation.
    F : array_like, shape (3, 3)
        The estimate (unit norm, rank 2).
    sigma : float, optional
        Standard deviation of each coordinate, pixels (where cov1 / cov2 is None).
    cov1, cov2 : array_like, shape (n, 2, 2) or (n, 4), optional
        Covariances of the points of image 1 and 2.

    Returns
    -------
    cov_F : ndarray, shape (9, 9)
        Covariance of vec F (row-major), rank 7.
    sigma0 : float
        √(Ω / (Σ wᵢ − 7)), Ω = Σ wᵢ dᵢ² / σdᵢ² (Sampson distances in units of sigma).

    Raises
    ------
    porient.InvalidArgumentError
        A shape, sigma ≤ 0, a negative weight, or a covariance not symmetric positive
        definite.
    ValueError
        w does not have n entries.
    porient.TooFewError
        Fewer than 8 positive weights, or Σ wᵢ ≤ 7.
    porient.NonFiniteError
        NaN or Inf.
    porient.DegenerateError
        F undetermined by the weighted configuration, rank F < 2, or a point at infinity.
    """
    n, a, b, c1, c2 = _pair(x1, x2, cov1, cov2)
    ww = weight_vector(w, n, "correspondence")
    Fm = mat(F, 3, 3, "F")
    C = np.empty((9, 9))
    s0 = np.empty(1)
    check(_fcw(n, ptr(a), ptr(b), ptr(ww), ptr(c1), ptr(c2), float(sigma), ptr(Fm), ptr(C),
               ptr(s0)), "fundamental_covariance_weighted")
    return C, float(s0[0])


def _m_weights(mestimator: int, r: NDArray[np.float64], c: float) -> NDArray[np.float64]:
    """The IRLS weights of the robust engine (robust_internal.h poi_m_weight) of the
    residuals r (pixels), 0 where r is NaN: MEST_HUBER 1, MEST_CAUCHY 2, MEST_TUKEY 3."""
    u2 = np.where(np.isfinite(r), (np.nan_to_num(r) / c) ** 2, np.inf)
    if mestimator == 1:
        w = np.where(u2 <= 1.0, 1.0, 1.0 / np.sqrt(u2))
    elif mestimator == 2:
        w = 1.0 / (1.0 + u2)
    elif mestimator == 3:
        w = np.where(u2 >= 1.0, 0.0, (1.0 - u2) ** 2)
    else:
        w = np.ones_like(u2)
    return np.where(np.isfinite(r), w, 0.0)


def essential_covariance(x1: ArrayLike, x2: ArrayLike, E: ArrayLike, sigma: float,
                         cov1: ArrayLike | None = None, cov2: ArrayLike | None = None
                         ) -> tuple[NDArray[np.float64], float]:
    """First-order covariance of the linear E (`porient.essential_8pt`) and σ0.

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2) or (n, 3)
        REDUCED points K⁻¹ x, n ≥ 8.
    E : array_like, shape (3, 3)
        The estimate (‖E‖ = √2).
    sigma : float
        Standard deviation of the reduced coordinates (pixels / c for K = diag(c, c, 1)).
    cov1, cov2 : array_like, shape (n, 2, 2) or (n, 4), optional
        Covariances of the reduced points.

    Returns
    -------
    cov_E : ndarray, shape (9, 9)
        Covariance of vec E, rank 5.
    sigma0 : float
        √(Ω / (n − 5)).

    Raises
    ------
    porient.Error
        As `fundamental_covariance`.
    """
    return _epipolar(_ec, "essential_covariance", x1, x2, E, sigma, cov1, cov2)


def relative_orientation_covariance(x1: ArrayLike, x2: ArrayLike, R: ArrayLike, T: ArrayLike,
                                    sigma: float, cov1: ArrayLike | None = None,
                                    cov2: ArrayLike | None = None
                                    ) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    """Covariance of the relative orientation (R, T) from `porient.essential_8pt` and
    `porient.relative_orientation`, in the 5-dof tangent basis of docs/uncertainty.md.

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2) or (n, 3)
        Reduced points, n ≥ 8.
    R : array_like, shape (3, 3)
        Rotation, P2 = R [I | −T].
    T : array_like, shape (3,)
        Unit base.
    sigma : float
        Standard deviation of the reduced coordinates.
    cov1, cov2 : array_like, shape (n, 2, 2) or (n, 4), optional
        Covariances of the reduced points.

    Returns
    -------
    cov : ndarray, shape (5, 5)
        Covariance of (θ1, θ2, θ3, τ1, τ2): R = R̂ exp(S(θ)) (radians), T = T̂ + τ1 b1 + τ2 b2.
    basis : ndarray, shape (2, 3)
        The rows b1, b2 (cov of T is basisᵀ cov[3:, 3:] basis).
    sigma0 : float
        √(Ω / (n − 5)).

    Raises
    ------
    porient.Error
        As `fundamental_covariance`; DegenerateError also for T = 0.
    """
    n, a, b, c1, c2 = _pair(x1, x2, cov1, cov2)
    Rm, Tv = mat(R, 3, 3, "R"), vec(T, 3, "T")
    C, B, s0 = np.empty((5, 5)), np.empty((2, 3)), np.empty(1)
    check(_rtc(n, ptr(a), ptr(b), ptr(c1), ptr(c2), float(sigma), ptr(Rm), ptr(Tv), ptr(C),
               ptr(B), ptr(s0)), "relative_orientation_covariance")
    return C, B, float(s0[0])


def epipolar_line_covariance(F: ArrayLike, x1: ArrayLike, cov_F: ArrayLike | None = None,
                             cov_x1: ArrayLike | None = None
                             ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The epipolar line l2 = Fᵀ x1 in image 2 and its covariance.

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix (x1ᵀ F x2 = 0).
    x1 : array_like, shape (3,) or (2,)
        Point of image 1 (a 2-vector is taken as (u, v, 1)).
    cov_F : array_like, shape (9, 9), optional
        Covariance of vec F (None: certain).
    cov_x1 : array_like, shape (3, 3) or (2, 2), optional
        Covariance of x1 (a 2×2 is taken as diag(Σ, 0)); None: certain.

    Returns
    -------
    l2 : ndarray, shape (3,)
    cov_l2 : ndarray, shape (3, 3)

    Raises
    ------
    porient.InvalidArgumentError
        A shape, or a covariance not symmetric positive semi-definite.
    porient.NonFiniteError
        NaN or Inf.
    """
    Fm = mat(F, 3, 3, "F")
    (x,) = one_point(("x1", x1))
    cx = None
    if cov_x1 is not None:
        c = np.asarray(cov_x1, dtype=np.float64)
        if c.shape == (2, 2):
            c = np.pad(c, ((0, 1), (0, 1)))
        cx = square_cov(c, 3, "cov_x1")
    l2, C = np.empty(3), np.empty((3, 3))
    check(_elc(ptr(Fm), ptr(square_cov(cov_F, 9, "cov_F")), ptr(x), ptr(cx), ptr(l2), ptr(C)),
          "epipolar_line_covariance")
    return l2, C


def test_epipolar(F: ArrayLike, x1: ArrayLike, x2: ArrayLike, cov_F: ArrayLike | None = None,
                  sigma: float = 1.0, cov_x1: ArrayLike | None = None,
                  cov_x2: ArrayLike | None = None) -> float:
    """Test statistic of one correspondence against an uncertain F, χ² with 1 dof.

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix (x1ᵀ F x2 = 0).
    x1, x2 : array_like, shape (2,) or (3,)
        The correspondence (independent of the points F came from).
    cov_F : array_like, shape (9, 9), optional
        Covariance of vec F (None: certain).
    sigma : float, optional
        Standard deviation of each coordinate, pixels (where cov_x1 / cov_x2 is None).
    cov_x1, cov_x2 : array_like, shape (2, 2), optional
        Covariances of the two points.

    Returns
    -------
    float
        d² / σd² with d = x1ᵀ F x2; reject at α = 5 % when above `CHI2_1_95`.

    Raises
    ------
    porient.InvalidArgumentError
        A shape, sigma ≤ 0, or a bad covariance.
    porient.NonFiniteError
        NaN or Inf.
    porient.DegenerateError
        A point at infinity, or σd = 0.
    """
    Fm = mat(F, 3, 3, "F")
    a, b = one_point(("x1", x1), ("x2", x2))
    c1, c2 = _cov2(cov_x1, 1, "cov_x1"), _cov2(cov_x2, 1, "cov_x2")
    t = np.empty(1)
    check(_tep(ptr(Fm), ptr(square_cov(cov_F, 9, "cov_F")), ptr(a), ptr(b), ptr(c1), ptr(c2),
               float(sigma), ptr(t)), "test_epipolar")
    return float(t[0])


test_epipolar.__test__ = False  # type: ignore[attr-defined]  # not a pytest test


def triangulate_covariance(P1: ArrayLike, P2: ArrayLike, x1: ArrayLike, x2: ArrayLike,
                           sigma: float = 1.0, cov_x1: ArrayLike | None = None,
                           cov_x2: ArrayLike | None = None
                           ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The Euclidean point of the optimal triangulation and its covariance (cameras certain).

    Parameters
    ----------
    P1, P2 : array_like, shape (3, 4)
        Cameras.
    x1, x2 : array_like, shape (2,) or (3,)
        The two image points.
    sigma : float, optional
        Standard deviation of each coordinate, pixels (where cov_x1 / cov_x2 is None).
    cov_x1, cov_x2 : array_like, shape (2, 2), optional
        Covariances of the two points.

    Returns
    -------
    X : ndarray, shape (3,)
    cov_X : ndarray, shape (3, 3)

    Raises
    ------
    porient.InvalidArgumentError
        A shape, sigma ≤ 0, or a bad covariance.
    porient.NonFiniteError
        NaN or Inf.
    porient.DegenerateError
        The rays do not fix the point (on the base line), or a point at infinity.
    """
    p1, p2 = mat(P1, 3, 4, "P1"), mat(P2, 3, 4, "P2")
    a, b = one_point(("x1", x1), ("x2", x2))
    c1, c2 = _cov2(cov_x1, 1, "cov_x1"), _cov2(cov_x2, 1, "cov_x2")
    X, C = np.empty(3), np.empty((3, 3))
    check(_trc(ptr(p1), ptr(p2), ptr(a), ptr(b), ptr(c1), ptr(c2), float(sigma), ptr(X),
               ptr(C)), "triangulate_covariance")
    return X, C


def _robust_info(kind: str, a: NDArray[np.float64], b: NDArray[np.float64],
                 model: NDArray[np.float64], inliers: NDArray[np.bool_],
                 weights: NDArray[np.float64] | None = None) -> dict[str, Any]:
    """``sigma0`` and ``covariance`` of a robust P or F for its info dict, for sigma = 1 px,
    so that sigma0 estimates the noise in pixels and sigma0² · covariance is the empirical
    covariance; both None when the inliers do not determine the model. F: the covariance of
    the final refit itself, the weighted 8-point with `weights` (the M-estimator's of the
    returned F, or the inliers' 1 without M-estimation) over the finite correspondences (its
    conditioning); P likewise the weighted DLT over the observations of positive weight (its
    conditioning); without weights the unweighted linear estimate over the inliers."""
    from ._lib import Error
    idx = np.flatnonzero(inliers)
    try:
        if kind == "P" and weights is not None:
            pos = np.flatnonzero(weights > 0)
            C, s0 = dlt_covariance_weighted(a[pos], b[pos], weights[pos], model.reshape(3, 4),
                                            1.0)
        elif kind == "P":
            C, s0 = dlt_covariance(a[idx], b[idx], model.reshape(3, 4), 1.0)
        elif weights is not None:
            fin = np.flatnonzero(np.isfinite(a).all(axis=1) & np.isfinite(b).all(axis=1) &
                                 (a[:, 2] != 0) & (b[:, 2] != 0))
            C, s0 = fundamental_covariance_weighted(a[fin], b[fin], weights[fin],
                                                    model.reshape(3, 3), 1.0)
        else:
            C, s0 = fundamental_covariance(a[idx], b[idx], model.reshape(3, 3), 1.0)
    except Error:
        return {"sigma0": None, "covariance": None}
    return {"sigma0": s0, "covariance": C}
