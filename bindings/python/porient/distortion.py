"""Lens distortion (include/porient/distortion.h, distortion_grid.h): OpenCV's 5- and
8-coefficient models, COLMAP's SIMPLE_RADIAL, RADIAL, OPENCV and FULL_OPENCV, and the
photogrammetric correction (Australis, PhotoModeler), with distortion and undistortion of
points and the conversion to the exchange format's correction grids and back.

``distort`` is ideal (projective) → observed, ``undistort`` observed → ideal, for every
model; the frames, signs and units of each are in docs/camera-files.md.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import (InvalidArgumentError, NoConvergenceError, UnsupportedError, c_double_p,
                   c_int, c_size, check, field_ptr, fn, ptr)

__all__ = [
    "Distortion", "MODELS", "distortion_nparams", "distort_points", "undistort_points",
    "distortion_to_grid", "distortion_from_grid",
]

MAXP = 16
#: the model names and their C values (po_distortion_model)
MODELS = {"none": 0, "opencv": 1, "opencv_rational": 2, "colmap_simple_radial": 3,
          "colmap_radial": 4, "colmap_opencv": 5, "colmap_full_opencv": 6,
          "photogrammetric": 7}


class _Dist(ctypes.Structure):
    _fields_ = [("size", c_size), ("model", c_int), ("fx", ctypes.c_double),
                ("fy", ctypes.c_double), ("cx", ctypes.c_double), ("cy", ctypes.c_double),
                ("p", ctypes.c_double * MAXP)]


class _Grid(ctypes.Structure):
    _fields_ = [("nx", c_size), ("ny", c_size), ("x0", ctypes.c_double),
                ("y0", ctypes.c_double), ("dx", ctypes.c_double), ("dy", ctypes.c_double),
                ("d", c_double_p)]


_dist_p = ctypes.POINTER(_Dist)
_grid_p = ctypes.POINTER(_Grid)
_size_p = ctypes.POINTER(c_size)
_init = fn("po_distortion_init", c_int, _dist_p, c_int)
_nparams = fn("po_distortion_nparams", c_int, c_int)
_distort = fn("po_distort_points", c_int, _dist_p, c_size, c_double_p, c_double_p, _size_p)
_undistort = fn("po_undistort_points", c_int, _dist_p, c_size, c_double_p, c_double_p,
                _size_p)
_to_grid = fn("po_distortion_to_grid", c_int, _dist_p, _grid_p, c_double_p)
_from_grid = fn("po_distortion_from_grid", c_int, _grid_p, _dist_p, c_double_p)


def distortion_nparams(model: str) -> int:
    """The number of parameters of a model.

    Parameters
    ----------
    model : str
        One of `MODELS` ("opencv", "colmap_simple_radial", ...).

    Returns
    -------
    int
        po_distortion_nparams: 0 for "none", 5 for "opencv" (k1 k2 p1 p2 k3), 8 for the
        rational models, 1, 2, 4 for COLMAP's SIMPLE_RADIAL, RADIAL, OPENCV, 5 for
        "photogrammetric" (K1 K2 K3 P1 P2).
    """
    if model not in MODELS:
        raise InvalidArgumentError(f"unknown distortion model {model!r}", 1)
    return int(_nparams(MODELS[model]))


@dataclass
class Distortion:
    """A lens distortion model: its name, frame and parameters in the file's order.

    Attributes
    ----------
    model : str
        One of `MODELS`.
    fx, fy, cx, cy : float
        The frame of the points: normalised x = (u − cx)/fx, y = (v − cy)/fy for the OpenCV
        and COLMAP models (pixels of the file's frame); for "photogrammetric" cx, cy is the
        principal point in the file's image units and fx = fy the principal distance
        (carried, not used by the correction).
    params : tuple of float
        The model's parameters in the order of its file (see `distortion_nparams`).
    """

    model: str
    fx: float = 1.0
    fy: float = 1.0
    cx: float = 0.0
    cy: float = 0.0
    params: tuple[float, ...] = field(default_factory=tuple)

    @classmethod
    def from_opencv(cls, K: ArrayLike, dist: ArrayLike) -> "Distortion":
        """The model of an OpenCV camera matrix and coefficient vector.

        Parameters
        ----------
        K : array_like, shape (3, 3)
            OpenCV's camera matrix (zero skew).
        dist : array_like
            (k1, k2, p1, p2[, k3[, k4, k5, k6[, s1 … s4[, τx, τy]]]]) as cv2 takes it; the
            thin-prism and tilt terms must be zero (porient has no model for them).

        Returns
        -------
        Distortion
            "opencv" for 4 or 5 coefficients (k3 = 0 if absent), "opencv_rational" for 8
            and more.
        """
        Km = np.asarray(K, dtype=np.float64)
        d = np.asarray(dist, dtype=np.float64).reshape(-1)
        if Km.shape != (3, 3):
            raise InvalidArgumentError(f"K must have shape (3,3), got {Km.shape}", 1)
        if d.size not in (4, 5, 8, 12, 14):
            raise InvalidArgumentError(
                f"OpenCV has 4, 5, 8, 12 or 14 coefficients, got {d.size}", 1)
        if Km[0, 1] != 0.0:
            raise UnsupportedError("K has a skew: no distortion model of porient takes it", 13)
        if d.size > 8 and np.any(d[8:] != 0.0):
            raise UnsupportedError(
                "thin-prism (s1…s4) or tilt (τx, τy) terms are not modelled", 13)
        if d.size >= 8:
            p = tuple(float(v) for v in d[:8])
        else:  # 4 coefficients: k3 = 0
            p = tuple(float(v) for v in d) + (0.0,) * (5 - d.size)
        model = "opencv_rational" if d.size >= 8 else "opencv"
        return cls(model, float(Km[0, 0]), float(Km[1, 1]), float(Km[0, 2]), float(Km[1, 2]), p)

    def _struct(self) -> _Dist:
        if self.model not in MODELS:
            raise InvalidArgumentError(f"unknown distortion model {self.model!r}", 1)
        s = _Dist()
        check(_init(ctypes.byref(s), MODELS[self.model]), "Distortion")
        n = distortion_nparams(self.model)
        if len(self.params) != n:
            raise InvalidArgumentError(f"model {self.model} has {n} parameters, got "
                                       f"{len(self.params)}", 1)
        s.fx, s.fy, s.cx, s.cy = float(self.fx), float(self.fy), float(self.cx), float(self.cy)
        for i, v in enumerate(self.params):
            s.p[i] = float(v)
        return s


def _pts(x: ArrayLike) -> NDArray[np.float64]:
    a = np.asarray(x, dtype=np.float64)
    if a.ndim == 1 and a.size == 2:
        a = a.reshape(1, 2)
    elif a.ndim == 3 and a.shape[1] == 1:  # cv2's (n,1,2)
        a = a.reshape(a.shape[0], a.shape[2])
    if a.ndim != 2 or a.shape[1] != 2:
        raise InvalidArgumentError(f"points must be (n,2) (or (n,1,2)), got shape {np.shape(x)}", 1)
    return np.ascontiguousarray(a)


def _apply(call: Any, d: Distortion, x: ArrayLike, nan_on_failure: bool, what: str
           ) -> NDArray[np.float64]:
    s = d._struct()
    a = _pts(x)
    out = np.empty_like(a)
    nfail = c_size(0)
    st = call(ctypes.byref(s), a.shape[0], ptr(a), ptr(out), ctypes.byref(nfail))
    if st == NoConvergenceError.status and nan_on_failure:
        return out
    if st == NoConvergenceError.status:
        raise NoConvergenceError(f"{what}: {nfail.value} of {a.shape[0]} points have no inverse "
                                 "inside the model's one-to-one region", st)
    check(st, what)
    return out


def distort_points(d: Distortion, x: ArrayLike, nan_on_failure: bool = False
                   ) -> NDArray[np.float64]:
    """Ideal (projective) → observed image positions (po_distort_points).

    Parameters
    ----------
    d : Distortion
        The model.
    x : array_like, shape (n, 2)
        Ideal positions in the model's frame (also (2,) or cv2's (n, 1, 2)).
    nan_on_failure : bool
        For the photogrammetric model (iterative in this direction): give NaN rows for
        points without an inverse instead of raising `NoConvergenceError`.

    Returns
    -------
    ndarray, shape (n, 2)
        The observed positions.
    """
    return _apply(_distort, d, x, nan_on_failure, "distort_points")


def undistort_points(d: Distortion, xd: ArrayLike, nan_on_failure: bool = False
                     ) -> NDArray[np.float64]:
    """Observed → ideal image positions (po_undistort_points).

    Parameters
    ----------
    d : Distortion
        The model.
    xd : array_like, shape (n, 2)
        Observed positions in the model's frame (also (2,) or cv2's (n, 1, 2)).
    nan_on_failure : bool
        Give NaN rows for points outside the model's one-to-one region (beyond the fold of
        a barrel distortion) instead of raising `NoConvergenceError`.

    Returns
    -------
    ndarray, shape (n, 2)
        The ideal positions: Newton's method to ~1e-15 relative for the OpenCV and COLMAP
        models (unlike cv2.undistortPoints' default of 5 fixed-point steps).
    """
    return _apply(_undistort, d, xd, nan_on_failure, "undistort_points")


def _grid_dict(g: _Grid, d: NDArray[np.float64]) -> dict[str, Any]:
    return {"nx": int(g.nx), "ny": int(g.ny), "x0": g.x0, "y0": g.y0, "dx": g.dx, "dy": g.dy,
            "d": d.reshape(int(g.ny), int(g.nx), 2).copy()}


def distortion_to_grid(d: Distortion, nx: int, ny: int, x0: float, y0: float, dx: float,
                       dy: float) -> tuple[dict[str, Any], NDArray[np.float64]]:
    """The model as an exchange-format correction grid (po_distortion_to_grid).

    Parameters
    ----------
    d : Distortion
        The model; the grid is in its frame.
    nx, ny : int
        Nodes along x and y (2 … 64).
    x0, y0, dx, dy : float
        Node (i, j) at (x0 + i dx, y0 + j dy); dx, dy > 0.

    Returns
    -------
    grid : dict
        As `porient.read_cameras` gives it: ``nx, ny, x0, y0, dx, dy`` and ``d`` (ny, nx, 2),
        Δ = x_a − undistort(x_a) at the observed node position x_a.
    residual : ndarray, shape (2,)
        The largest and the RMS distance between the grid's interpolation and the model at
        the half-way points: what the conversion loses.
    """
    s = d._struct()
    store = np.zeros(2 * int(nx) * int(ny))
    g = _Grid(int(nx), int(ny), float(x0), float(y0), float(dx), float(dy), field_ptr(store))
    res = np.zeros(2)
    check(_to_grid(ctypes.byref(s), ctypes.byref(g), ptr(res)), "distortion_to_grid")
    return _grid_dict(g, store), res


def distortion_from_grid(grid: dict[str, Any], model: str, fx: float = 1.0, fy: float = 1.0,
                         cx: float = 0.0, cy: float = 0.0
                         ) -> tuple[Distortion, NDArray[np.float64]]:
    """A model's parameters fitted to a correction grid (po_distortion_from_grid).

    Parameters
    ----------
    grid : dict
        ``nx, ny, x0, y0, dx, dy`` and ``d`` (ny, nx, 2), as `distortion_to_grid` gives.
    model : str
        The model to fit (not "none").
    fx, fy, cx, cy : float
        Its frame, held fixed.

    Returns
    -------
    Distortion
        The fitted model.
    residual : ndarray, shape (2,)
        The largest and the RMS distance between its Δ and the grid's at the nodes.
    """
    nx, ny = int(grid["nx"]), int(grid["ny"])
    store = np.ascontiguousarray(np.asarray(grid["d"], dtype=np.float64).reshape(-1))
    if store.size != 2 * nx * ny:
        raise InvalidArgumentError(f"grid d must have {2 * nx * ny} values, got {store.size}", 1)
    g = _Grid(nx, ny, float(grid["x0"]), float(grid["y0"]), float(grid["dx"]),
              float(grid["dy"]), field_ptr(store))
    n = distortion_nparams(model)
    out = Distortion(model, fx, fy, cx, cy, (0.0,) * n)
    s = out._struct()
    res = np.zeros(2)
    check(_from_grid(ctypes.byref(g), ctypes.byref(s), ptr(res)), "distortion_from_grid")
    out.params = tuple(float(s.p[i]) for i in range(n))
    return out, res

