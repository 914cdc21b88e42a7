"""The plane homography: x2 ≅ H x1, its robust estimate, the pose of a calibrated
camera from a plane, and the decomposition of a calibrated H into motions and normals.

H has the orientation of OpenCV's and Hartley & Zisserman's (``cv2.findHomography(x1, x2)``
returns this H up to scale: it fixes H[2, 2] = 1, porient ‖H‖_F = 1 and det H > 0). The
relative orientation is relative.py's: P1 = K1 [I | 0], P2 = K2 R [I | −T], the plane
nᵀ X = d in camera 1's frame, H ≅ K2 R (I − T nᵀ/d) K1⁻¹; OpenCV's
``cv2.decomposeHomographyMat`` gives R, t/d = −R T/d and n.
"""

from __future__ import annotations

import ctypes
from typing import Any, Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import c_double_p, c_int, c_int_p, c_size, check, fn, matrix, points2, ptr
from .robust import MEST_TUKEY, SCORE_MSAC, _c_size_p, _kw, _Options, _run, _same_rows

__all__ = ["homography", "refine_homography", "ransac_homography", "homography_to_pose",
           "homography_decompose"]

_h = fn("po_homography", c_int, c_size, c_double_p, c_double_p, c_double_p)
_h_ransac = fn("po_ransac_homography", c_int, c_size, c_double_p, c_double_p,
               ctypes.POINTER(_Options), c_double_p, ctypes.c_char_p, _c_size_p)
_h_refine = fn("po_refine_homography", c_int, c_size, c_double_p, c_double_p, c_double_p)
_h_pose = fn("po_homography_to_pose", c_int, c_double_p, c_double_p, c_double_p, c_double_p)
_h_dec = fn("po_homography_decompose", c_int, c_double_p, c_double_p, c_double_p, c_size,
            c_double_p, c_double_p, c_double_p, c_double_p, c_int_p)


def homography(x1: ArrayLike, x2: ArrayLike) -> NDArray[np.float64]:
    """H (3,3) with x2 ≅ H x1 from n ≥ 4 correspondences by the normalised DLT.

    Hartley conditioning of both point sets, the algebraic least-squares H (for n = 4 the
    exact closed form), no geometric refinement: ``cv2.findHomography(x1, x2, 0)`` polishes
    its DLT by Levenberg–Marquardt on the transfer error, so on noisy points the two differ
    at the noise level (on exact points they agree to rounding).

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points (pixels), Euclidean or homogeneous; row i of x1
        corresponds to row i of x2.

    Returns
    -------
    H : ndarray, shape (3, 3)
        x2 ≅ H x1, unit Frobenius norm, det H > 0.

    Raises
    ------
    porient.InvalidArgumentError
        x1 or x2 has another shape.
    ValueError
        x1 and x2 have different numbers of points.
    porient.TooFewError
        n < 4.
    porient.NonFiniteError
        A point is NaN or infinite.
    porient.DegenerateError
        The points do not determine a regular H: three of four collinear, all collinear,
        coincident points, a point at infinity, or the points of one image collinear.
    """
    a, b = points2(x1, "x1"), points2(x2, "x2")
    named = (("x1", a), ("x2", b))
    n = _same_rows(*named)
    H = np.empty(9)
    check(_h(n, ptr(a), ptr(b), ptr(H)), "homography")
    return H.reshape(3, 3)


def refine_homography(x1: ArrayLike, x2: ArrayLike, H: ArrayLike) -> NDArray[np.float64]:
    """H minimising the transfer error Σ ‖x2 − π(H x1)‖² (points exact in image 1), by
    Levenberg–Marquardt from the start H.

    The cost of ``cv2.findHomography(x1, x2, 0)``'s refinement (which stops after 10
    iterations; this one at convergence).

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points (pixels), n ≥ 4.
    H : array_like, shape (3, 3)
        The start, e.g. ``homography(x1, x2)``; any scale and sign.

    Returns
    -------
    H : ndarray, shape (3, 3)
        The refined H, unit Frobenius norm, det H > 0.

    Raises
    ------
    porient.InvalidArgumentError
        An input has another shape.
    ValueError
        x1 and x2 have different numbers of points.
    porient.TooFewError
        n < 4.
    porient.NonFiniteError
        An input is NaN or infinite.
    porient.DegenerateError
        A point at infinity, coincident points, a start that maps points to both sides of
        the line at infinity, or a singular result.
    """
    a, b = points2(x1, "x1"), points2(x2, "x2")
    named = (("x1", a), ("x2", b))
    n = _same_rows(*named)
    Hf = matrix(H, (3, 3), "H")
    check(_h_refine(n, ptr(a), ptr(b), ptr(Hf)), "refine_homography")
    return Hf.reshape(3, 3)


def _transfer2(H: NDArray[np.float64], a: NDArray[np.float64],
               b: NDArray[np.float64]) -> NDArray[np.float64]:
    """‖x2 − π(H x1)‖² per correspondence (pixels², the robust model's residual); NaN where
    H x1 or x2 is at infinity."""
    y = a @ H.T
    with np.errstate(divide="ignore", invalid="ignore"):
        d = y[:, :2] / y[:, 2:3] - b[:, :2] / b[:, 2:3]
        r2 = np.sum(d * d, axis=1)
    r2[~np.isfinite(r2)] = np.nan
    return r2


def ransac_homography(x1: ArrayLike, x2: ArrayLike, threshold: float = 1.0, seed: int = 0,
                      confidence: float = 0.999, max_iterations: int = 0,
                      scoring: int = SCORE_MSAC, local_optimization: bool = True,
                      mestimator: int = MEST_TUKEY, mestimator_scale: float = 0.0,
                      quality: ArrayLike | None = None,
                      progress: Callable[[int, int, int], bool] | None = None
                      ) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """Robust H (x2 ≅ H x1) from n ≥ 4 correspondences: 4-point LO-MSAC, the transfer error
    ‖x2 − H x1‖ into image 2 as residual (OpenCV's findHomography reprojection error).
    Returns (H, info).

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points (pixels); points at infinity count as outliers.
    threshold : float, optional
        Inlier threshold on the transfer error, pixels; > 0.
    seed, confidence, max_iterations, scoring : optional
        As for porient.ransac_fundamental.
    local_optimization, mestimator, mestimator_scale, quality, progress : optional
        As for porient.ransac_fundamental (there is no degeneracy option: the sample test
        of collinear and orientation-changing samples always runs).

    Returns
    -------
    H : ndarray, shape (3, 3)
        x2 ≅ H x1, unit Frobenius norm, det H > 0.
    info : dict
        The statistics of the run, the keys of porient.ransac_fundamental's (``inliers``,
        ``n_inliers``, ``iterations``, ...); ``residuals`` the transfer error
        ‖x2 − π(H x1)‖ of every correspondence in pixels (NaN at infinity).

    Raises
    ------
    porient.InvalidArgumentError
        x1 or x2 has another shape, or an option is out of range.
    ValueError
        x1 and x2 have different numbers of points, or quality does not have n entries.
    porient.TooFewError
        n < 4.
    porient.NonFiniteError
        A point or a quality is NaN or infinite.
    porient.DegenerateError
        No sample gave an H (or an image's points have no spread).
    porient.CancelledError
        progress returned True.
    """
    a, b = points2(x1, "x1"), points2(x2, "x2")
    named = (("x1", a), ("x2", b))
    n = _same_rows(*named)
    H = np.empty(9)
    info = _run(_h_ransac, "ransac_homography", n, (n, ptr(a), ptr(b)), H,
                _kw(threshold, seed, confidence, max_iterations, scoring, local_optimization,
                    mestimator, mestimator_scale, True, quality, progress),
                named, (4, "the 4-point homography"))
    model = H.reshape(3, 3)
    info["residuals"] = np.sqrt(_transfer2(model, a, b))
    return model, info


def homography_to_pose(H: ArrayLike, K: ArrayLike
                       ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The pose (R, X0) of a calibrated camera from the homography of the plane Z = 0.

    H maps the plane's points (X, Y, 1) onto the image, x ≅ H (X, Y, 1) (so
    ``H = homography(XY, x)``); the camera is P = K R [I | −X0]. The sign puts the object
    origin in front of the camera. With OpenCV: ``cv2.solvePnP(..., flags=SOLVEPNP_IPPE)``
    gives rvec = Rodrigues(R), tvec = −R X0 (on exact points the same).

    Parameters
    ----------
    H : array_like, shape (3, 3)
        Homography plane → image, any scale and sign.
    K : array_like, shape (3, 3)
        Calibration matrix.

    Returns
    -------
    R : ndarray, shape (3, 3)
        Rotation object → camera.
    X0 : ndarray, shape (3,)
        Projection centre in object coordinates.

    Raises
    ------
    porient.InvalidArgumentError
        H or K is not (3, 3).
    porient.NonFiniteError
        An input is NaN or infinite.
    porient.DegenerateError
        K singular, H of rank < 2 in its first two columns, or the object origin on the
        camera's principal plane.
    """
    Hf, Kf = matrix(H, (3, 3), "H"), matrix(K, (3, 3), "K")
    R, X0 = np.empty(9), np.empty(3)
    check(_h_pose(ptr(Hf), ptr(Kf), ptr(R), ptr(X0)), "homography_to_pose")
    return R.reshape(3, 3), X0


def homography_decompose(H: ArrayLike, K1: ArrayLike, K2: ArrayLike | None = None,
                         x1: ArrayLike | None = None
                         ) -> list[tuple[NDArray[np.float64], NDArray[np.float64],
                                         NDArray[np.float64]]]:
    """The motions (R, T/d, n) of a calibrated homography H ≅ K2 R (I − T nᵀ/d) K1⁻¹.

    Up to four solutions in two pairs (R, T, n), (R, −T, −n), ordered by n[2], then n[0],
    then n[1], descending; a pure rotation gives one with T = n = 0. With points of image 1
    on the plane, only the solutions that put all of them in front of both cameras are kept.

    Parameters
    ----------
    H : array_like, shape (3, 3)
        x2 ≅ H x1, any scale and sign.
    K1 : array_like, shape (3, 3)
        Calibration of camera 1.
    K2 : array_like, shape (3, 3), optional
        Calibration of camera 2 (None: K1).
    x1 : array_like, shape (n, 2) or (n, 3), optional
        Points of image 1 (pixels) on the plane, for the cheirality selection.

    Returns
    -------
    list of (R, T, n)
        R (3, 3) rotation camera 1 → camera 2; T (3,) the centre of camera 2 in camera 1's
        frame divided by the plane's distance d; n (3,) the unit plane normal in camera 1's
        frame. OpenCV's t/d is −R T.

    Raises
    ------
    porient.InvalidArgumentError
        A matrix is not (3, 3) or x1 has another shape.
    porient.NonFiniteError
        An input is NaN or infinite.
    porient.DegenerateError
        K1, K2 or H singular.
    porient.CheiralityError
        Points given and no solution puts all of them in front of both cameras.
    """
    Hf, K1f = matrix(H, (3, 3), "H"), matrix(K1, (3, 3), "K1")
    K2f = K1f if K2 is None else matrix(K2, (3, 3), "K2")
    pts = None if x1 is None else points2(x1, "x1")
    n = 0 if pts is None else pts.shape[0]
    R, T, N = np.empty(36), np.empty(12), np.empty(12)
    ns = ctypes.c_int(0)
    check(_h_dec(ptr(Hf), ptr(K1f), ptr(K2f), n, ptr(pts), ptr(R), ptr(T), ptr(N),
                 ctypes.byref(ns)), "homography_decompose")
    return [(R[9 * k:9 * k + 9].reshape(3, 3).copy(), T[3 * k:3 * k + 3].copy(),
             N[3 * k:3 * k + 3].copy()) for k in range(ns.value)]
