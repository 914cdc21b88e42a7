"""EN §3: calibration matrix K (EN (2)) and rotations (ω-φ-κ, quaternion, axis-angle).

R is world → camera as used in P = λ K R [I | −X0]; see include/porient/camera.h.
"""

import ctypes

import numpy as np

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


def _convert(f, a, n, argname, shape, name=None):
    """out (shape) = f(a) for the C function f(const double a[n], double out[]), its status
    checked when it has one (name given)."""
    a = matrix(a, (3, 3), argname) if n == 9 else vec(a, n, argname)  # K, R: shape checked
    out = np.empty(shape)
    status = f(ptr(a), ptr(out))
    if name:
        check(status, name)
    return out


def calibration_from_params(c, s=0.0, m=0.0, xH=0.0, yH=0.0):
    """K = [[c, c·s, xH], [0, c(1+m), yH], [0, 0, 1]] (EN (2)): principal distance c, shear s,
    scale difference m, principal point (xH, yH)."""
    K = np.empty((3, 3))
    check(_cal_from(float(c), float(s), float(m), float(xH), float(yH), ptr(K)),
          "calibration_from_params")
    return K


def calibration_to_params(K):
    """(c, s, m, xH, yH) of an upper triangular K of any scale (divided by K33 first)."""
    return _convert(_cal_to, K, 9, "K", 5, "calibration_to_params")


def rotation_from_opk(omega, phi, kappa):
    """World → camera R = (R_x(ω) R_y(φ) R_z(κ))ᵀ (the camera → world rotation is
    R_x(ω) R_y(φ) R_z(κ), active elementary rotations; radians)."""
    R = np.empty((3, 3))
    _opk_from(float(omega), float(phi), float(kappa), ptr(R))
    return R


def rotation_to_opk(R):
    """(ω, φ, κ) of a world → camera rotation; κ = 0 at gimbal lock (φ = ±π/2)."""
    return _convert(_opk_to, R, 9, "R", 3, "rotation_to_opk")


def rotation_from_quaternion(q):
    """R of the quaternion q = (w, x, y, z), scalar part first, normalised internally."""
    return _convert(_q_from, q, 4, "q", (3, 3), "rotation_from_quaternion")


def rotation_to_quaternion(R):
    """Unit quaternion (w, x, y, z) with w ≥ 0 of a proper rotation R."""
    return _convert(_q_to, R, 9, "R", 4, "rotation_to_quaternion")


def rotation_from_axis_angle(r):
    """Rodrigues: R = exp(S(r)) for the axis-angle vector r (axis · angle)."""
    return _convert(_aa_from, r, 3, "r", (3, 3))


def rotation_to_axis_angle(R):
    """Axis-angle vector r (‖r‖ ∈ [0, π]) of a proper rotation R."""
    return _convert(_aa_to, R, 9, "R", 3, "rotation_to_axis_angle")
