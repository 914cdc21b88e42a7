"""Uncertain geometry: Förstner's tests of relations between uncertain entities (EN §2
primitives, Förstner 2000b cited in DE §1) and the precision of the three-image estimates.

Covariances are of the homogeneous vectors exactly as passed (any scale: the statistics do
not depend on it); None means the entity is certain. A test returns its statistic T, which
is χ²-distributed with the degrees of freedom its function names under the hypothesis: at
significance α = 5% reject when T > 3.841 (1 dof) or T > 5.991 (2 dof).
"""

from __future__ import annotations

import ctypes
from typing import Any, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import one_point, same_count, square_cov
from ._doc import fill
from ._lib import c_double_p, c_int, c_size, check, fn, matrix, points2, ptr, rows, vec

__all__ = [
    "test_point_line2", "test_point_plane", "test_point_line3", "test_lines_intersect",
    "test_points_equal2", "trifocal_transfer_covariance", "trifocal_optimal_covariance",
    "trifocal_linear_covariance",
    "trifocal_optimal_segments_vce", "trifocal_optimal_segments_covariance",
]


def _test_fn(name: str) -> Any:
    return fn(name, c_int, c_double_p, c_double_p, c_double_p, c_double_p,
              ctypes.POINTER(ctypes.c_double))


_point_line2 = _test_fn("po_test_point_line2")
_point_plane = _test_fn("po_test_point_plane")
_point_line3 = _test_fn("po_test_point_line3")
_lines_intersect = _test_fn("po_test_lines_intersect")
_points_equal2 = _test_fn("po_test_points_equal2")


def _run(f: Any, a: ArrayLike, ca: ArrayLike | None, na: int, b: ArrayLike,
         cb: ArrayLike | None, nb: int, what: str) -> float:
    av, bv = vec(a, na, "first entity"), vec(b, nb, "second entity")
    cav, cbv = square_cov(ca, na, "first covariance"), square_cov(cb, nb, "second covariance")
    out = ctypes.c_double()
    check(f(ptr(av), ptr(cav), ptr(bv), ptr(cbv), ctypes.byref(out)), what)
    return float(out.value)


# what each test of a relation raises (the same words in the five docstrings, _doc.fill)
_TEST_RAISES = """
porient.InvalidArgumentError
    A shape is wrong; a covariance is not symmetric or not positive semi-definite; the
    covariances leave the constraint without variance (e.g. both entities certain).
porient.NonFiniteError
    NaN or Inf in an entity or a covariance.
porient.DegenerateError
    An entity is zero (or, for lines, the relation has no first-order test).
"""
_test_doc = fill(test_raises=_TEST_RAISES)


@_test_doc
def test_point_line2(x: ArrayLike, cov_x: ArrayLike | None, l: ArrayLike,
                     cov_l: ArrayLike | None) -> float:
    """Test statistic of a 2D point x on a line l: d = xᵀl, T = d²/σd², χ² with 1 dof.

    Parameters
    ----------
    x : array_like, shape (3,)
        Homogeneous point; a Euclidean (u, v, 1) has the covariance diag(Σuv, 0).
    cov_x : array_like, shape (3, 3), or None
        Its covariance (None: certain).
    l : array_like, shape (3,)
        Homogeneous line, e.g. a × b of two measured points.
    cov_l : array_like, shape (3, 3), or None
        Its covariance, e.g. S(b) Σa S(b)ᵀ + S(a) Σb S(a)ᵀ.

    Returns
    -------
    float
        T, χ²(1) under the hypothesis (reject at 5% when T > 3.841).

    Raises
    ------
    {test_raises}
    """
    return _run(_point_line2, x, cov_x, 3, l, cov_l, 3, "test_point_line2")


@_test_doc
def test_point_plane(X: ArrayLike, cov_X: ArrayLike | None, A: ArrayLike,
                     cov_A: ArrayLike | None) -> float:
    """Test statistic of a 3D point X on a plane A: d = XᵀA, χ² with 1 dof.

    Parameters
    ----------
    X : array_like, shape (4,)
        Homogeneous 3D point.
    cov_X : array_like, shape (4, 4), or None
        Its covariance.
    A : array_like, shape (4,)
        Homogeneous plane.
    cov_A : array_like, shape (4, 4), or None
        Its covariance.

    Returns
    -------
    float
        T, χ²(1) under the hypothesis.

    Raises
    ------
    {test_raises}
    """
    return _run(_point_plane, X, cov_X, 4, A, cov_A, 4, "test_point_plane")


@_test_doc
def test_point_line3(X: ArrayLike, cov_X: ArrayLike | None, L: ArrayLike,
                     cov_L: ArrayLike | None) -> float:
    """Test statistic of a 3D point X on a Plücker line L, χ² with 2 dof.

    The plane X ∧ L is tested in the pencil of planes through L. The part of cov_L along
    L̄ (the normal of the Plücker quadric, which no line moves in) is projected out, so a
    covariance of rank 4, 5 or 6 gives the same test.

    Parameters
    ----------
    X : array_like, shape (4,)
        Homogeneous 3D point.
    cov_X : array_like, shape (4, 4), or None
        Its covariance.
    L : array_like, shape (6,)
        Plücker line (direction; moment), satisfying the Plücker condition.
    cov_L : array_like, shape (6, 6), or None
        Its covariance.

    Returns
    -------
    float
        T, χ²(2) under the hypothesis (reject at 5% when T > 5.991).

    Raises
    ------
    {test_raises}
    """
    return _run(_point_line3, X, cov_X, 4, L, cov_L, 6, "test_point_line3")


@_test_doc
def test_lines_intersect(L: ArrayLike, cov_L: ArrayLike | None, M: ArrayLike,
                         cov_M: ArrayLike | None) -> float:
    """Test statistic of two Plücker lines intersecting: d = Lᵀ M̄, χ² with 1 dof.

    Parameters
    ----------
    L, M : array_like, shape (6,)
        Plücker lines.
    cov_L, cov_M : array_like, shape (6, 6), or None
        Their covariances (the Plücker normal component is projected out).

    Returns
    -------
    float
        T, χ²(1) under the hypothesis.

    Raises
    ------
    {test_raises}
    """
    return _run(_lines_intersect, L, cov_L, 6, M, cov_M, 6, "test_lines_intersect")


@_test_doc
def test_points_equal2(x: ArrayLike, cov_x: ArrayLike | None, y: ArrayLike,
                       cov_y: ArrayLike | None) -> float:
    """Test statistic of two 2D points being identical: d = x × y reduced, χ² with 2 dof.

    Parameters
    ----------
    x, y : array_like, shape (3,)
        Homogeneous points.
    cov_x, cov_y : array_like, shape (3, 3), or None
        Their covariances.

    Returns
    -------
    float
        T, χ²(2) under the hypothesis; for Euclidean points to first order
        (u − v)ᵀ(Σu + Σv)⁻¹(u − v).

    Raises
    ------
    {test_raises}
    """
    return _run(_points_equal2, x, cov_x, 3, y, cov_y, 3, "test_points_equal2")


# ---- three images ----

_transfer_cov = fn("po_trifocal_transfer_covariance", c_int, c_double_p, c_double_p, c_double_p,
                   c_double_p, c_double_p, c_double_p, c_double_p, c_double_p)
_optimal_cov = fn("po_trifocal_optimal_covariance", c_int, c_size, c_double_p, c_double_p,
                  c_double_p, c_double_p, c_double_p, c_double_p, ctypes.c_double, c_double_p,
                  c_double_p, c_double_p, ctypes.POINTER(ctypes.c_double))
_linear_cov = fn("po_trifocal_linear_covariance", c_int, c_size, c_double_p, c_double_p,
                 c_double_p, c_double_p, c_double_p, c_double_p, ctypes.c_double, c_double_p,
                 c_double_p, ctypes.POINTER(ctypes.c_double))
_optimal_seg_cov = fn("po_trifocal_optimal_segments_covariance", c_int, c_size, c_double_p,
                      c_double_p, c_double_p, c_double_p, c_double_p, c_double_p,
                      ctypes.c_double, c_size, c_double_p, c_double_p, c_double_p,
                      ctypes.c_double, c_double_p, c_double_p, c_double_p,
                      ctypes.POINTER(ctypes.c_double))
_optimal_seg_vce = fn("po_trifocal_optimal_segments_vce", c_int, c_size, c_double_p, c_double_p,
                      c_double_p, c_size, c_double_p, c_double_p, c_double_p, c_double_p,
                      c_double_p, c_double_p, ctypes.POINTER(ctypes.c_double), c_double_p)


def trifocal_transfer_covariance(T: ArrayLike, x1: ArrayLike, x2: ArrayLike,
                                 cov_T: ArrayLike | None = None,
                                 cov_x1: ArrayLike | None = None,
                                 cov_x2: ArrayLike | None = None
                                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Point transfer into image 3 (as `porient.trifocal_transfer`) with its covariance.

    First-order propagation with the exact Jacobian of the transfer (through the epipolar
    line of x1 and the line through x2 perpendicular to it).

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k).
    x1, x2 : array_like, shape (2,) or (3,)
        One point of image 1 and of image 2 (pixels, finite).
    cov_T : array_like, shape (27, 27), optional
        Covariance of T as passed (row/column 9i + 3j + k), e.g. from
        `trifocal_optimal_covariance`; None: T certain.
    cov_x1, cov_x2 : array_like, shape (2, 2), optional
        Covariances of the pixel coordinates of x1, x2; None: certain.

    Returns
    -------
    x3 : ndarray, shape (2,)
        The transferred point, pixels.
    cov_x3 : ndarray, shape (2, 2)
        Its covariance, pixels².

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong; a covariance is not symmetric or not positive semi-definite.
    ValueError
        x1 or x2 is more than one point.
    porient.DegenerateError
        The transfer is undefined, or a point (also the transferred one) is at infinity.
    porient.NonFiniteError
        NaN or Inf in an input.
    """
    t = matrix(T, (3, 3, 3), "T")
    (a,), (b,) = one_point(("x1", x1)), one_point(("x2", x2))
    ct = square_cov(cov_T, 27, "cov_T")
    c1, c2 = square_cov(cov_x1, 2, "cov_x1"), square_cov(cov_x2, 2, "cov_x2")
    x3, c3 = np.empty(2), np.empty(4)
    check(_transfer_cov(ptr(t), ptr(ct), ptr(a), ptr(c1), ptr(b), ptr(c2), ptr(x3), ptr(c3)),
          "trifocal_transfer_covariance")
    return x3, c3.reshape(2, 2)


def _point_covs(c: ArrayLike | None, n: int, name: str) -> NDArray[np.float64] | None:
    if c is None:
        return None
    a = np.ascontiguousarray(np.asarray(c, dtype=np.float64).reshape(-1, 4) if
                             np.ndim(c) == 3 else rows(c, 4, name))
    if a.shape[0] != n:
        raise ValueError(f"{name} must have one 2×2 covariance per point")
    return a


def trifocal_optimal_covariance(x1: ArrayLike, x2: ArrayLike, x3: ArrayLike, P2: ArrayLike,
                                P3: ArrayLike, sigma: float = 1.0,
                                cov1: ArrayLike | None = None, cov2: ArrayLike | None = None,
                                cov3: ArrayLike | None = None
                                ) -> tuple[NDArray[np.float64], float]:
    """Covariance of the maximum-likelihood tensor of `porient.trifocal_optimal`.

    From the normal equations of its bundle at P2, P3 (points eliminated, the 6 gauge
    freedoms of P1 = [I|0] removed), propagated to the unit tensor it returns; rank 18.

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2) or (n, 3)
        The n ≥ 7 point triplets given to trifocal_optimal.
    P2, P3 : array_like, shape (3, 4)
        The cameras trifocal_optimal returned.
    sigma : float, optional
        Standard deviation (pixels) of each coordinate where cov1/cov2/cov3 is None.
    cov1, cov2, cov3 : array_like, shape (n, 4) or (n, 2, 2), optional
        2×2 covariances of the points of each image.

    Returns
    -------
    cov_T : ndarray, shape (27, 27)
        Covariance of T (row/column 9i + 3j + k) for the given sigma/covariances; the
        empirical one is sigma0² cov_T.
    sigma0 : float
        √(Ω / (3n − 18)), the estimated standard deviation of unit weight.

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong, sigma ≤ 0, or a point covariance is not positive definite.
    ValueError
        The counts differ.
    porient.TooFewError
        Fewer than 7 points.
    porient.DegenerateError
        A point at infinity, or the tensor is not determined by the points.
    porient.NonFiniteError
        NaN or Inf in an input.
    """
    a, b, c = points2(x1, "x1"), points2(x2, "x2"), points2(x3, "x3")
    n = same_count("points", ("x1", a), ("x2", b), ("x3", c))
    q2, q3 = matrix(P2, (3, 4), "P2"), matrix(P3, (3, 4), "P3")
    cs = [_point_covs(v, n, name) for v, name in ((cov1, "cov1"), (cov2, "cov2"),
                                                 (cov3, "cov3"))]
    out, s0 = np.empty(729), ctypes.c_double()
    check(_optimal_cov(n, ptr(a), ptr(b), ptr(c), ptr(cs[0]), ptr(cs[1]), ptr(cs[2]),
                       float(sigma), ptr(q2), ptr(q3), ptr(out), ctypes.byref(s0)),
          "trifocal_optimal_covariance")
    return out.reshape(27, 27), s0.value


def trifocal_linear_covariance(x1: ArrayLike, x2: ArrayLike, x3: ArrayLike, T: ArrayLike,
                               sigma: float = 1.0, cov1: ArrayLike | None = None,
                               cov2: ArrayLike | None = None, cov3: ArrayLike | None = None
                               ) -> tuple[NDArray[np.float64], float]:
    """Covariance of the linear tensor of `porient.trifocal_linear` from points alone.

    First-order propagation of the observation noise through its eigenvector solution
    (in Hartley-conditioned coordinates), to the unit tensor with the sign of T; rank 26.

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2) or (n, 3)
        The n ≥ 7 point triplets given to trifocal_linear.
    T : array_like, shape (3, 3, 3)
        The tensor trifocal_linear returned (its sign is used).
    sigma : float, optional
        Standard deviation (pixels) of each coordinate where cov1/cov2/cov3 is None.
    cov1, cov2, cov3 : array_like, shape (n, 4) or (n, 2, 2), optional
        2×2 covariances of the points of each image.

    Returns
    -------
    cov_T : ndarray, shape (27, 27)
        Covariance of T (row/column 9i + 3j + k).
    sigma0 : float
        √(Ω / (3n − 18)) from the constraints' residuals.

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong, sigma ≤ 0, or a point covariance is not positive definite.
    ValueError
        The counts differ.
    porient.TooFewError
        Fewer than 7 points.
    porient.DegenerateError
        Degenerate points (at infinity, coincident, the solution not unique).
    porient.NonFiniteError
        NaN or Inf in an input.
    """
    a, b, c = points2(x1, "x1"), points2(x2, "x2"), points2(x3, "x3")
    n = same_count("points", ("x1", a), ("x2", b), ("x3", c))
    t = matrix(T, (3, 3, 3), "T")
    cs = [_point_covs(v, n, name) for v, name in ((cov1, "cov1"), (cov2, "cov2"),
                                                 (cov3, "cov3"))]
    out, s0 = np.empty(729), ctypes.c_double()
    check(_linear_cov(n, ptr(a), ptr(b), ptr(c), ptr(cs[0]), ptr(cs[1]), ptr(cs[2]),
                      float(sigma), ptr(t), ptr(out), ctypes.byref(s0)),
          "trifocal_linear_covariance")
    return out.reshape(27, 27), s0.value


def trifocal_optimal_segments_vce(x1: ArrayLike, x2: ArrayLike, x3: ArrayLike,
                                  segments: Sequence[ArrayLike]
                                  ) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                             NDArray[np.float64], float, NDArray[np.float64]]:
    """`porient.trifocal_optimal_segments` with points and segments weighted by their data.

    Variance components: the variance factor of each group from its residuals, the
    segments re-weighted by σ̂p²/σ̂s² until the weight settles.

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2) or (n, 3)
        Point triplets (pixels).
    segments : tuple of three array_like, each shape (m, 4)
        Segments (xa, ya, xb, yb) of images 1, 2, 3; row j of each the same 3D line.

    Returns
    -------
    T : ndarray, shape (3, 3, 3)
        Trifocal tensor, unit norm.
    P2, P3 : ndarray, shape (3, 4)
        Cameras 2 and 3 (P1 = [I|0]).
    rms : float
        RMS of the weighted residuals, pixels.
    factors : ndarray, shape (2,)
        σ̂p², σ̂s²: the variance factors (pixels²) of the points and the segments' end points.

    Raises
    ------
    porient.InvalidArgumentError
        An array has another shape.
    ValueError
        The counts of the three images differ, or segments is not three arrays.
    porient.TooFewError
        Fewer than 26 constraints.
    porient.DegenerateError
        Degenerate data (see trifocal_optimal_segments).
    porient.OutOfMemoryError
        The work space could not be allocated.
    porient.UnsupportedError
        The library was built without malloc.
    porient.NonFiniteError
        NaN or Inf in an input.
    """
    a, b, c = points2(x1, "x1"), points2(x2, "x2"), points2(x3, "x3")
    n = same_count("points", ("x1", a), ("x2", b), ("x3", c))
    if len(segments) != 3:
        raise ValueError("segments must be (s1, s2, s3)")
    ss = [rows(q, 4, "segments") for q in segments]
    m = same_count("segments", ("s1", ss[0]), ("s2", ss[1]), ("s3", ss[2]))
    T, P2, P3, rms, f = np.empty(27), np.empty(12), np.empty(12), ctypes.c_double(), np.empty(2)
    check(_optimal_seg_vce(n, ptr(a), ptr(b), ptr(c), m, ptr(ss[0]), ptr(ss[1]), ptr(ss[2]),
                           ptr(T), ptr(P2), ptr(P3), ctypes.byref(rms), ptr(f)),
          "trifocal_optimal_segments_vce")
    return T.reshape(3, 3, 3), P2.reshape(3, 4), P3.reshape(3, 4), rms.value, f


def trifocal_optimal_segments_covariance(x1: ArrayLike, x2: ArrayLike, x3: ArrayLike,
                                         segments: Sequence[ArrayLike], P2: ArrayLike,
                                         P3: ArrayLike, sigma: float = 1.0,
                                         sigma_seg: float | None = None,
                                         cov1: ArrayLike | None = None,
                                         cov2: ArrayLike | None = None,
                                         cov3: ArrayLike | None = None
                                         ) -> tuple[NDArray[np.float64], float]:
    """Covariance of the ML tensor of `porient.trifocal_optimal_segments` (or its _vce).

    From the normal equations of its bundle at P2, P3 (points and 3D lines eliminated, the
    6 gauge freedoms of P1 = [I|0] removed), propagated to the unit tensor; rank 18.

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2) or (n, 3)
        The point triplets given to the estimate (n may be 0).
    segments : tuple of three array_like, each shape (m, 4)
        The segments (xa, ya, xb, yb) given to the estimate.
    P2, P3 : array_like, shape (3, 4)
        The cameras the estimate returned.
    sigma : float, optional
        Standard deviation (pixels) of each point coordinate where cov1/cov2/cov3 is None.
    sigma_seg : float, optional
        Standard deviation (pixels) of each end point's distance from its line; None:
        sigma (the weights of trifocal_optimal_segments). For the _vce variant
        sigma * sqrt(factors[1] / factors[0]).
    cov1, cov2, cov3 : array_like, shape (n, 4) or (n, 2, 2), optional
        2×2 covariances of the points of each image.

    Returns
    -------
    cov_T : ndarray, shape (27, 27)
        Covariance of T (row/column 9i + 3j + k); the empirical one is sigma0² cov_T.
    sigma0 : float
        √(Ω / (3n + 2m − 18)), the estimated standard deviation of unit weight.

    Raises
    ------
    porient.InvalidArgumentError
        A shape is wrong, a sigma ≤ 0, or a point covariance is not positive definite.
    ValueError
        The counts differ, or segments is not three arrays.
    porient.TooFewError
        4n + 2m < 26 or 3n + 2m ≤ 18.
    porient.DegenerateError
        A point at infinity, a segment of zero length, a line through a camera centre, or
        the tensor not determined.
    porient.OutOfMemoryError
        The work space could not be allocated.
    porient.UnsupportedError
        The library was built without malloc.
    porient.NonFiniteError
        NaN or Inf in an input.
    """
    pts = [np.zeros((0, 3)) if np.size(v) == 0 else points2(v, name)
           for v, name in ((x1, "x1"), (x2, "x2"), (x3, "x3"))]
    n = pts[0].shape[0]
    if pts[1].shape[0] != n or pts[2].shape[0] != n:
        raise ValueError("x1, x2, x3 must have the same number of points")
    if len(segments) != 3:
        raise ValueError("segments must be (s1, s2, s3)")
    ss = [rows(q, 4, "segments") for q in segments]
    m = ss[0].shape[0]
    if any(q.shape[0] != m for q in ss):
        raise ValueError("s1, s2, s3 must have the same number of segments")
    q2, q3 = matrix(P2, (3, 4), "P2"), matrix(P3, (3, 4), "P3")
    cs = [_point_covs(v, n, name) for v, name in ((cov1, "cov1"), (cov2, "cov2"),
                                                 (cov3, "cov3"))]
    xp = [ptr(v) if n else None for v in pts]
    sg = float(sigma if sigma_seg is None else sigma_seg)
    out, s0 = np.empty(729), ctypes.c_double()
    check(_optimal_seg_cov(n, xp[0], xp[1], xp[2], ptr(cs[0]), ptr(cs[1]), ptr(cs[2]),
                           float(sigma), m, ptr(ss[0]), ptr(ss[1]), ptr(ss[2]), sg, ptr(q2),
                           ptr(q3), ptr(out), ctypes.byref(s0)),
          "trifocal_optimal_segments_covariance")
    return out.reshape(27, 27), s0.value
