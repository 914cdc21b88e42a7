"""OpenCV's conventions without traps: conversions, and cv2-shaped calls.

porient and OpenCV describe the same geometry with different conventions
(docs/from-opencv.md has the table):

- F: porient's satisfies x1ᵀ F x2 = 0 (Förstner, DE (17)); OpenCV's x2ᵀ F_cv x1 = 0, so
  F_cv = Fᵀ. Likewise E_cv = Eᵀ (n1ᵀ E n2 = 0 against n2ᵀ E_cv n1 = 0).
- The pose of camera 2: porient's P2 = K R [I | −T] with T the base (camera 2's centre in
  camera 1's frame); OpenCV's P2 = K [R | t], so R is the same and t = −R T. For one camera in
  a world frame: porient's X0 (the centre) against OpenCV's tvec = −R X0; rvec is the
  axis-angle vector of the same R (world to camera in both).
- K is the same matrix: [[fx, skew, cx], [0, fy, cy], [0, 0, 1]] = [[c, c·s, xH],
  [0, c(1+m), yH], [0, 0, 1]] in porient's parameters (calibration_to_params).

Points may be given as OpenCV returns them, (n,1,2) float32, or (n,2). Masks are returned
as OpenCV returns them: (n,1) uint8.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import matrix, points2, vec
from .camera import rotation_from_axis_angle, rotation_to_axis_angle
from .relative import relative_orientation, triangulate_points
from .robust import ransac_fundamental

__all__ = [
    "fundamental_to_cv", "fundamental_from_cv", "essential_to_cv", "essential_from_cv",
    "pose_to_cv", "pose_from_cv", "rvec_tvec_from_pose", "pose_from_rvec_tvec",
    "find_fundamental", "recover_pose",
]


def fundamental_to_cv(F: ArrayLike) -> NDArray[np.float64]:
    """OpenCV's F_cv = Fᵀ (x2ᵀ F_cv x1 = 0) of porient's F (x1ᵀ F x2 = 0), both (3,3).

    Parameters
    ----------
    F : array_like, shape (3, 3)
        porient's fundamental matrix, x1ᵀ F x2 = 0.

    Returns
    -------
    F_cv : ndarray, shape (3, 3)
        OpenCV's, x2ᵀ F_cv x1 = 0 (a new array).

    Raises
    ------
    porient.InvalidArgumentError
        F is not (3, 3).
    """
    return matrix(F, (3, 3), "F").reshape(3, 3).T.copy()


def fundamental_from_cv(F_cv: ArrayLike) -> NDArray[np.float64]:
    """porient's F = F_cvᵀ (x1ᵀ F x2 = 0) of OpenCV's F_cv (x2ᵀ F_cv x1 = 0).

    Parameters
    ----------
    F_cv : array_like, shape (3, 3)
        OpenCV's fundamental matrix, x2ᵀ F_cv x1 = 0.

    Returns
    -------
    F : ndarray, shape (3, 3)
        porient's, x1ᵀ F x2 = 0 (a new array).

    Raises
    ------
    porient.InvalidArgumentError
        F_cv is not (3, 3).
    """
    return matrix(F_cv, (3, 3), "F_cv").reshape(3, 3).T.copy()


def essential_to_cv(E: ArrayLike) -> NDArray[np.float64]:
    """OpenCV's E_cv = Eᵀ (n2ᵀ E_cv n1 = 0) of porient's E (n1ᵀ E n2 = 0).

    Parameters
    ----------
    E : array_like, shape (3, 3)
        porient's essential matrix, n1ᵀ E n2 = 0.

    Returns
    -------
    E_cv : ndarray, shape (3, 3)
        OpenCV's, n2ᵀ E_cv n1 = 0 (a new array).

    Raises
    ------
    porient.InvalidArgumentError
        E is not (3, 3).
    """
    return matrix(E, (3, 3), "E").reshape(3, 3).T.copy()


def essential_from_cv(E_cv: ArrayLike) -> NDArray[np.float64]:
    """porient's E = E_cvᵀ of OpenCV's E_cv.

    Parameters
    ----------
    E_cv : array_like, shape (3, 3)
        OpenCV's essential matrix, n2ᵀ E_cv n1 = 0.

    Returns
    -------
    E : ndarray, shape (3, 3)
        porient's, n1ᵀ E n2 = 0 (a new array).

    Raises
    ------
    porient.InvalidArgumentError
        E_cv is not (3, 3).
    """
    return matrix(E_cv, (3, 3), "E_cv").reshape(3, 3).T.copy()


def pose_to_cv(R: ArrayLike, T: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(R, t) as cv2.recoverPose returns them, t (3,1) = −R T, of porient's relative
    orientation (R, T): P2 = R [I | −T] = [R | t].

    Parameters
    ----------
    R : array_like, shape (3, 3)
        Rotation of camera 2.
    T : array_like, shape (3,)
        Base, camera 2's centre in camera 1's frame.

    Returns
    -------
    R : ndarray, shape (3, 3)
        The same rotation (a copy).
    t : ndarray, shape (3, 1)
        −R T.

    Raises
    ------
    porient.InvalidArgumentError
        R is not (3, 3) or T does not have 3 elements.
    """
    R = matrix(R, (3, 3), "R").reshape(3, 3)
    return R.copy(), (-R @ vec(T, 3, "T")).reshape(3, 1)


def pose_from_cv(R: ArrayLike, t: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """porient's (R, T), T = −Rᵀ t (camera 2's centre in camera 1's frame), of OpenCV's
    (R, t) with P2 = [R | t].

    Parameters
    ----------
    R : array_like, shape (3, 3)
        OpenCV's rotation of camera 2.
    t : array_like, shape (3,) or (3, 1)
        OpenCV's translation, P2 = [R | t].

    Returns
    -------
    R : ndarray, shape (3, 3)
        The same rotation (a copy).
    T : ndarray, shape (3,)
        −Rᵀ t, camera 2's centre in camera 1's frame.

    Raises
    ------
    porient.InvalidArgumentError
        R is not (3, 3) or t does not have 3 elements.
    """
    R = matrix(R, (3, 3), "R").reshape(3, 3)
    return R.copy(), -R.T @ vec(t, 3, "t")


def rvec_tvec_from_pose(R: ArrayLike,
                        X0: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """OpenCV's (rvec, tvec), each (3,1) as cv2.solvePnP returns them, of porient's camera
    P = K R [I | −X0]: rvec the axis-angle vector of R, tvec = −R X0.

    Parameters
    ----------
    R : array_like, shape (3, 3)
        Rotation world → camera.
    X0 : array_like, shape (3,)
        Projection centre in world coordinates.

    Returns
    -------
    rvec : ndarray, shape (3, 1)
        Axis-angle vector of R (radians).
    tvec : ndarray, shape (3, 1)
        −R X0.

    Raises
    ------
    porient.InvalidArgumentError
        R is not (3, 3) or not a proper rotation, or X0 does not have 3 elements.
    porient.NonFiniteError
        R has a NaN or infinite entry.
    """
    R = matrix(R, (3, 3), "R").reshape(3, 3)
    rvec = rotation_to_axis_angle(R)
    return rvec.reshape(3, 1), (-R @ vec(X0, 3, "X0")).reshape(3, 1)


def pose_from_rvec_tvec(rvec: ArrayLike,
                        tvec: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """porient's (R, X0), X0 = −Rᵀ tvec the projection centre, of OpenCV's (rvec, tvec)
    (P = K [R(rvec) | tvec]).

    Parameters
    ----------
    rvec : array_like, shape (3,) or (3, 1)
        OpenCV's axis-angle vector (radians).
    tvec : array_like, shape (3,) or (3, 1)
        OpenCV's translation.

    Returns
    -------
    R : ndarray, shape (3, 3)
        Rotation world → camera.
    X0 : ndarray, shape (3,)
        −Rᵀ tvec, the projection centre.

    Raises
    ------
    porient.InvalidArgumentError
        rvec or tvec does not have 3 elements.
    """
    R = rotation_from_axis_angle(vec(rvec, 3, "rvec"))
    return R, -R.T @ vec(tvec, 3, "tvec")


def _mask(inliers: ArrayLike) -> NDArray[np.uint8]:
    return np.asarray(inliers, dtype=np.uint8).reshape(-1, 1)


def find_fundamental(x1: ArrayLike, x2: ArrayLike, threshold: float = 1.0,
                     confidence: float = 0.999) -> tuple[NDArray[np.float64], NDArray[np.uint8]]:
    """cv2.findFundamentalMat(x1, x2, method, threshold, confidence) in porient: the robust F
    (7-point LO-MSAC with DEGENSAC, porient.ransac_fundamental) returned as OpenCV returns
    it. Returns (F_cv, mask): F_cv (3,3) with x2ᵀ F_cv x1 = 0, unit Frobenius norm; mask
    (n,1) uint8, 1 for an inlier. threshold is the Sampson distance in pixels (OpenCV's is
    also a point-to-epipolar-line distance in pixels), confidence the requested probability
    of having drawn an all-inlier sample. Raises porient.Error subclasses as
    ransac_fundamental does (TooFewError below 7 points, DegenerateError).

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points in images 1 and 2, Euclidean or homogeneous; row i of x1
        corresponds to row i of x2.
    threshold : float, optional
        Inlier threshold on the Sampson distance, pixels; > 0.
    confidence : float, optional
        Requested probability of an all-inlier sample, in (0, 1).

    Returns
    -------
    F_cv : ndarray, shape (3, 3)
        x2ᵀ F_cv x1 = 0, unit Frobenius norm.
    mask : ndarray of uint8, shape (n, 1)
        1 for an inlier, 0 for an outlier.

    Raises
    ------
    porient.InvalidArgumentError
        x1, x2 have other shapes or different row counts, or threshold, confidence are out of
        range.
    porient.TooFewError
        n < 7.
    porient.DegenerateError
        No non-degenerate model was found.
    """
    F, info = ransac_fundamental(x1, x2, threshold=threshold, confidence=confidence)
    return fundamental_to_cv(F), _mask(info["inliers"])


def recover_pose(E_cv: ArrayLike, x1: ArrayLike, x2: ArrayLike, K: ArrayLike,
                 distance_threshold: float = 50.0
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.uint8]]:
    """cv2.recoverPose(E_cv, x1, x2, K) in porient: the relative orientation of the pair
    from OpenCV's essential matrix and pixel points of one camera matrix K. Returns
    (R, t, mask) as OpenCV returns them: R (3,3) with P2 = K [R | t], t (3,1) of unit
    length, mask (n,1) uint8, 255 where the triangulated point lies in front of both
    cameras and nearer than distance_threshold base lengths to each (OpenCV's rule and
    default: far points, whose depth is ill-determined, are not counted). Raises
    porient.CheiralityError when no decomposition of E puts more than two thirds of the
    points in front of both cameras (OpenCV returns its best count instead).

    Parameters
    ----------
    E_cv : array_like, shape (3, 3)
        OpenCV's essential matrix, n2ᵀ E_cv n1 = 0.
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding pixel points in images 1 and 2, Euclidean or homogeneous; row i of x1
        corresponds to row i of x2.
    K : array_like, shape (3, 3)
        The camera matrix of both images.
    distance_threshold : float, optional
        Points farther than this many base lengths from a camera are not counted; > 0.

    Returns
    -------
    R : ndarray, shape (3, 3)
        Rotation of camera 2, P2 = K [R | t].
    t : ndarray, shape (3, 1)
        Unit translation.
    mask : ndarray of uint8, shape (n, 1)
        255 for a point counted in front of both cameras, 0 otherwise.

    Raises
    ------
    porient.InvalidArgumentError
        E_cv or K is not (3, 3), or x1, x2 have other shapes.
    ValueError
        x1, x2 have different row counts, or distance_threshold ≤ 0.
    numpy.linalg.LinAlgError
        K is singular.
    porient.CheiralityError
        No decomposition puts more than two thirds of the points in front of both cameras.
    porient.TooFewError
        n = 0.
    porient.DegenerateError
        E_cv is not of rank 2.
    """
    Km = matrix(K, (3, 3), "K").reshape(3, 3)
    a, b = points2(x1, "x1"), points2(x2, "x2")
    if a.shape[0] != b.shape[0]:
        raise ValueError("x1 and x2 must have the same number of points")
    if not distance_threshold > 0:
        raise ValueError(f"distance_threshold: must be > 0, got {distance_threshold}")
    Ki = np.linalg.inv(Km)
    n1, n2 = a @ Ki.T, b @ Ki.T  # reduced coordinates n = K⁻¹ x
    R, T = relative_orientation(essential_from_cv(E_cv), n1, n2)
    P1 = np.hstack([np.eye(3), np.zeros((3, 1))])
    P2 = R @ np.hstack([np.eye(3), -T.reshape(3, 1)])
    X = triangulate_points(P1, P2, n1, n2)[0]
    w = X[:, 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        d1, d2 = X[:, 2] / w, (X @ P2.T)[:, 2] / w  # depths in camera 1 and 2
    front = (w != 0) & (d1 > 0) & (d1 < distance_threshold) & (d2 > 0) & \
        (d2 < distance_threshold)
    Rc, t = pose_to_cv(R, T)
    return Rc, t, (front.astype(np.uint8) * 255).reshape(-1, 1)
