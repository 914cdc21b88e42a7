"""EN §3: calibration matrix K (EN (2)) and rotations (ω-φ-κ, quaternion, axis-angle).

R is world → camera as used in P = λ K R [I | −X0]; see include/porient/camera.h.
"""

from __future__ import annotations

import ctypes
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import c_double_p, c_int, check, fn, matrix, ptr, vec

__all__ = [
    "calibration_from_params", "calibration_to_params", "rotation_from_opk",
    "rotation_to_opk", "rotation_from_quaternion", "rotation_to_quaternion",
    "rotation_from_axis_angle", "rotation_to_axis_angle",
]

_d = ctypes.c_double
_cal_from = fn("po_calibration_from_params", c_int, _d, _d, _d, _d, _d, c_double_p)
_cal_to = fn("po_calibration_to_params", c_int, c_double_p, c_double_p)
_opk_from = fn("po_rotation_from_opk", None, _d, _d, _d, c_double_p)
_opk_to = fn("po_rotation_to_opk", c_int, c_double_p, c_double_p)
_q_from = fn("po_rotation_from_quaternion", c_int, c_double_p, c_double_p)
_q_to = fn("po_rotation_to_quaternion", c_int, c_double_p, c_double_p)
_aa_from = fn("po_rotation_from_axis_angle", None, c_double_p, c_double_p)
_aa_to = fn("po_rotation_to_axis_angle", c_int, c_double_p, c_double_p)


def _convert(f: Any, a: ArrayLike, n: int, argname: str, shape: Any,
             name: str | None = None) -> NDArray[np.float64]:
    """out (shape) = f(a) for the C function f(const double a[n], double out[]), its status
    checked when it has one (name given)."""
    a = matrix(a, (3, 3), argname) if n == 9 else vec(a, n, argname)  # K, R: shape checked
    out = np.empty(shape)
    status = f(ptr(a), ptr(out))
    if name:
        check(status, name, ((argname, a),))
    return out


def calibration_from_params(c: float, s: float = 0.0, m: float = 0.0, xH: float = 0.0,
                            yH: float = 0.0) -> NDArray[np.float64]:
    """K = [[c, c·s, xH], [0, c(1+m), yH], [0, 0, 1]] (EN (2)): principal distance c, shear s,
    scale difference m, principal point (xH, yH).

    Parameters
    ----------
    c : float
        Principal distance, in the units of the image coordinates (pixels); nonzero.
    s : float, optional
        Shear (K12 = c·s).
    m : float, optional
        Scale difference (K22 = c(1+m)); m ≠ −1.
    xH, yH : float, optional
        Principal point, in the units of the image coordinates.

    Returns
    -------
    K : ndarray, shape (3, 3)
        Upper triangular calibration matrix, K33 = 1, row-major.

    Raises
    ------
    porient.DegenerateError
        c = 0 or m = −1 (K singular).
    porient.NonFiniteError
        A parameter is NaN or infinite, or K12, K22 overflow.
    """
    K = np.empty((3, 3))
    check(_cal_from(float(c), float(s), float(m), float(xH), float(yH), ptr(K)),
          "calibration_from_params")
    return K


def calibration_to_params(K: ArrayLike) -> NDArray[np.float64]:
    """(c, s, m, xH, yH) of an upper triangular K of any scale (divided by K33 first).

    Parameters
    ----------
    K : array_like, shape (3, 3)
        Calibration matrix, upper triangular, K33 ≠ 0 (any scale).

    Returns
    -------
    params : ndarray, shape (5,)
        (c, s, m, xH, yH) as in `calibration_from_params`.

    Raises
    ------
    porient.InvalidArgumentError
        K is not (3, 3).
    porient.DegenerateError
        K is not upper triangular, or K33 = 0 or K11 = 0 (relative to ‖K‖, 1e-12).
    porient.NonFiniteError
        K has a NaN or infinite entry.
    """
    return _convert(_cal_to, K, 9, "K", 5, "calibration_to_params")


def rotation_from_opk(omega: float, phi: float, kappa: float) -> NDArray[np.float64]:
    """World → camera R = (R_x(ω) R_y(φ) R_z(κ))ᵀ (the camera → world rotation is
    R_x(ω) R_y(φ) R_z(κ), active elementary rotations; radians).

    Parameters
    ----------
    omega, phi, kappa : float
        The angles ω, φ, κ in radians.

    Returns
    -------
    R : ndarray, shape (3, 3)
        Rotation matrix world → camera (det R = +1), row-major.
    """
    R = np.empty((3, 3))
    _opk_from(float(omega), float(phi), float(kappa), ptr(R))
    return R


def rotation_to_opk(R: ArrayLike) -> NDArray[np.float64]:
    """(ω, φ, κ) of a world → camera rotation; κ = 0 at gimbal lock (φ = ±π/2).

    Parameters
    ----------
    R : array_like, shape (3, 3)
        Rotation matrix world → camera.

    Returns
    -------
    opk : ndarray, shape (3,)
        (ω, φ, κ) in radians, φ ∈ [−π/2, π/2].

    Raises
    ------
    porient.InvalidArgumentError
        R is not (3, 3), or not a proper rotation (orthonormal to 1e-6, det R > 0).
    porient.NonFiniteError
        R has a NaN or infinite entry.
    """
    return _convert(_opk_to, R, 9, "R", 3, "rotation_to_opk")


def rotation_from_quaternion(q: ArrayLike) -> NDArray[np.float64]:
    """R of the quaternion q = (w, x, y, z), scalar part first, normalised internally.

    Parameters
    ----------
    q : array_like, shape (4,)
        Quaternion (w, x, y, z), any nonzero norm.

    Returns
    -------
    R : ndarray, shape (3, 3)
        The rotation matrix (det R = +1), row-major.

    Raises
    ------
    porient.InvalidArgumentError
        q does not have 4 elements.
    porient.DegenerateError
        q = 0.
    porient.NonFiniteError
        q has a NaN or infinite element.
    """
    return _convert(_q_from, q, 4, "q", (3, 3), "rotation_from_quaternion")


def rotation_to_quaternion(R: ArrayLike) -> NDArray[np.float64]:
    """Unit quaternion (w, x, y, z) with w ≥ 0 of a proper rotation R.

    Parameters
    ----------
    R : array_like, shape (3, 3)
        Proper rotation matrix.

    Returns
    -------
    q : ndarray, shape (4,)
        Unit quaternion (w, x, y, z), scalar part first, w ≥ 0.

    Raises
    ------
    porient.InvalidArgumentError
        R is not (3, 3), or not a proper rotation (orthonormal to 1e-6, det R > 0).
    porient.NonFiniteError
        R has a NaN or infinite entry.
    """
    return _convert(_q_to, R, 9, "R", 4, "rotation_to_quaternion")


def rotation_from_axis_angle(r: ArrayLike) -> NDArray[np.float64]:
    """Rodrigues: R = exp(S(r)) for the axis-angle vector r (axis · angle).

    Parameters
    ----------
    r : array_like, shape (3,)
        Axis-angle vector: unit axis times the angle in radians (cv2's rvec).

    Returns
    -------
    R : ndarray, shape (3, 3)
        The rotation matrix, row-major.

    Raises
    ------
    porient.InvalidArgumentError
        r does not have 3 elements.
    """
    return _convert(_aa_from, r, 3, "r", (3, 3))


def rotation_to_axis_angle(R: ArrayLike) -> NDArray[np.float64]:
    """Axis-angle vector r (‖r‖ ∈ [0, π]) of a proper rotation R.

    Parameters
    ----------
    R : array_like, shape (3, 3)
        Proper rotation matrix.

    Returns
    -------
    r : ndarray, shape (3,)
        Axis times angle (radians), ‖r‖ ∈ [0, π].

    Raises
    ------
    porient.InvalidArgumentError
        R is not (3, 3), or not a proper rotation (orthonormal to 1e-6, det R > 0).
    porient.NonFiniteError
        R has a NaN or infinite entry.
    """
    return _convert(_aa_to, R, 9, "R", 3, "rotation_to_axis_angle")
