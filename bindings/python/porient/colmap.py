"""COLMAP sparse models, text and binary (include/porient/colmap.h), with every camera
model porient's lens models cover; OpenCV calibration files (opencv_calib.h).

COLMAP's conventions are kept: pixels with the corner of the top-left pixel at (0, 0),
world → camera poses x_cam = R(q) X + t with q = (w, x, y, z). docs/camera-files.md lists
what each importer keeps and loses.
"""

from __future__ import annotations

import ctypes
import os
from typing import Any

import numpy as np

from ._lib import InvalidArgumentError, ParseError, c_int, c_size, check, fn
from .distortion import MODELS, Distortion, _Dist, distortion_nparams

__all__ = ["read_colmap_model", "parse_colmap_model", "COLMAP_MODEL_NAMES", "parse_opencv_matrix",
           "read_opencv_calibration", "read_bundler"]

NAME_MAX = 256
MAXPARAMS = 16
NO_POINT = ctypes.c_size_t(-1).value
#: COLMAP's camera models by id
COLMAP_MODEL_NAMES = ["SIMPLE_PINHOLE", "PINHOLE", "SIMPLE_RADIAL", "RADIAL", "OPENCV",
                      "OPENCV_FISHEYE", "FULL_OPENCV", "FOV", "SIMPLE_RADIAL_FISHEYE",
                      "RADIAL_FISHEYE", "THIN_PRISM_FISHEYE", "RAD_TAN_THIN_PRISM_FISHEYE",
                      "SIMPLE_DIVISION", "DIVISION", "SIMPLE_FISHEYE", "FISHEYE", "EUCM",
                      "EQUIRECTANGULAR"]
_MODEL_NAMES = {v: k for k, v in MODELS.items()}


class _PErr(ctypes.Structure):
    _fields_ = [("line", c_size), ("message", ctypes.c_char * 128)]


class _Cam(ctypes.Structure):
    _fields_ = [("camera_id", c_size), ("model_id", c_int), ("width", c_size),
                ("height", c_size), ("nparams", c_size),
                ("params", ctypes.c_double * MAXPARAMS), ("K", ctypes.c_double * 9),
                ("dist_ok", c_int), ("dist", _Dist)]


class _Img(ctypes.Structure):
    _fields_ = [("image_id", c_size), ("camera_id", c_size), ("q", ctypes.c_double * 4),
                ("t", ctypes.c_double * 3), ("name", ctypes.c_char * NAME_MAX),
                ("first_point2d", c_size), ("npoints2d", c_size)]


class _P2(ctypes.Structure):
    _fields_ = [("xy", ctypes.c_double * 2), ("point3d_id", c_size)]


class _P3(ctypes.Structure):
    _fields_ = [("point3d_id", c_size), ("X", ctypes.c_double * 3),
                ("rgb", ctypes.c_ubyte * 3), ("error", ctypes.c_double),
                ("first_track", c_size), ("track_length", c_size)]


class _Tr(ctypes.Structure):
    _fields_ = [("image_id", c_size), ("point2d_idx", c_size)]


class _Model(ctypes.Structure):
    _fields_ = [("ncameras", c_size), ("nimages", c_size), ("npoints2d", c_size),
                ("npoints3d", c_size), ("ntracks", c_size),
                ("cameras", ctypes.POINTER(_Cam)), ("images", ctypes.POINTER(_Img)),
                ("points2d", ctypes.POINTER(_P2)), ("points3d", ctypes.POINTER(_P3)),
                ("tracks", ctypes.POINTER(_Tr))]


_model_pp = ctypes.POINTER(ctypes.POINTER(_Model))
_read_bin = fn("po_colmap_model_read_bin", c_int, ctypes.c_char_p, c_size, ctypes.c_char_p,
               c_size, ctypes.c_char_p, c_size, ctypes.c_uint, _model_pp,
               ctypes.POINTER(_PErr))
_read_txt = fn("po_colmap_model_read_txt", c_int, ctypes.c_char_p, c_size, ctypes.c_char_p,
               c_size, ctypes.c_char_p, c_size, ctypes.c_uint, _model_pp,
               ctypes.POINTER(_PErr))
_free = fn("po_colmap_model_free", None, ctypes.POINTER(_Model))


def _convert(m: _Model) -> dict[str, Any]:
    cams = []
    for i in range(m.ncameras):
        c = m.cameras[i]
        d = None
        if c.dist_ok:
            n = int(c.dist.model)
            name = _MODEL_NAMES[n]
            d = Distortion(name, c.dist.fx, c.dist.fy, c.dist.cx, c.dist.cy,
                           tuple(c.dist.p[k] for k in range(distortion_nparams(name))))
        cams.append({"camera_id": int(c.camera_id), "model": COLMAP_MODEL_NAMES[c.model_id],
                     "size": (int(c.width), int(c.height)),
                     "params": np.array(c.params[:c.nparams]),
                     "K": np.array(c.K[:]).reshape(3, 3), "distortion": d})
    p2 = m.points2d
    xy = np.array([[p2[k].xy[0], p2[k].xy[1]] for k in range(m.npoints2d)]).reshape(-1, 2)
    ids = np.array([p2[k].point3d_id for k in range(m.npoints2d)], dtype=np.uint64)
    ids_i = np.where(ids == np.uint64(NO_POINT), -1, ids.astype(np.int64))
    imgs = []
    for i in range(m.nimages):
        im = m.images[i]
        a, n = int(im.first_point2d), int(im.npoints2d)
        imgs.append({"image_id": int(im.image_id), "camera_id": int(im.camera_id),
                     "q": np.array(im.q[:]), "t": np.array(im.t[:]),
                     "name": im.name.decode("utf-8"), "xy": xy[a:a + n],
                     "point3d_ids": ids_i[a:a + n]})
    pts = []
    for i in range(m.npoints3d):
        p = m.points3d[i]
        a, n = int(p.first_track), int(p.track_length)
        track = [(int(m.tracks[a + k].image_id), int(m.tracks[a + k].point2d_idx))
                 for k in range(n)]
        pts.append({"point3d_id": int(p.point3d_id), "X": np.array(p.X[:]),
                    "rgb": tuple(int(v) for v in p.rgb), "error": float(p.error),
                    "track": track})
    return {"cameras": cams, "images": imgs, "points3d": pts}


def parse_colmap_model(cameras: bytes, images: bytes, points3d: bytes | None = None,
                       binary: bool = True, keep_unsupported: bool = False) -> dict[str, Any]:
    """A COLMAP model from the bytes of its files (po_colmap_model_read_bin / _txt).

    Parameters
    ----------
    cameras, images : bytes
        cameras.bin and images.bin (binary) or cameras.txt and images.txt (text).
    points3d : bytes, optional
        points3D.bin / points3D.txt; None: no 3D points.
    binary : bool
        The form of the files.
    keep_unsupported : bool
        Keep cameras of models without a porient lens model (fisheye, FOV, …) with
        ``distortion`` None instead of raising `porient.UnsupportedError`.

    Returns
    -------
    dict
        ``cameras``: list of dicts (``camera_id``, ``model`` (COLMAP's name), ``size``,
        ``params`` as stored, ``K`` (3, 3) in COLMAP's corner-origin pixels, ``distortion``
        a `porient.Distortion` or None for a pinhole camera); ``images``: list of dicts
        (``image_id``, ``camera_id``, ``q`` (w, x, y, z), ``t``, ``name``, ``xy`` (n, 2),
        ``point3d_ids`` (n,) with −1 for none); ``points3d``: list of dicts
        (``point3d_id``, ``X``, ``rgb``, ``error``, ``track`` [(image_id, point2d_idx)]).
    """
    err = _PErr()
    out = ctypes.POINTER(_Model)()
    call = _read_bin if binary else _read_txt
    if not isinstance(cameras, (bytes, bytearray)) or not isinstance(images, (bytes, bytearray)):
        raise InvalidArgumentError("parse_colmap_model: the files' contents as bytes", 1)
    st = call(bytes(cameras), len(cameras), bytes(images), len(images),
              None if points3d is None else bytes(points3d),
              0 if points3d is None else len(points3d), 1 if keep_unsupported else 0,
              ctypes.byref(out), ctypes.byref(err))
    if st != 0:
        msg = err.message.decode("utf-8", "replace")
        if st == ParseError.status:
            raise ParseError(f"COLMAP model: line {err.line}: {msg}", st)
        check(st, f"COLMAP model: {msg}" if msg else "COLMAP model")
    try:
        return _convert(out.contents)
    finally:
        _free(out)


def read_colmap_model(path: str | os.PathLike[str], keep_unsupported: bool = False
                      ) -> dict[str, Any]:
    """A COLMAP model from a folder (cameras, images, points3D; .bin preferred over .txt).

    Parameters
    ----------
    path : str or path-like
        The model's folder (e.g. ``sparse/0``). rigs.bin / frames.bin are ignored.
    keep_unsupported : bool
        As `parse_colmap_model`.

    Returns
    -------
    dict
        As `parse_colmap_model`.
    """
    base = os.fspath(path)
    for ext, binary in ((".bin", True), (".txt", False)):
        cam = os.path.join(base, "cameras" + ext)
        if os.path.exists(cam):
            with open(cam, "rb") as f:
                cb = f.read()
            with open(os.path.join(base, "images" + ext), "rb") as f:
                ib = f.read()
            pp = os.path.join(base, "points3D" + ext)
            pb = None
            if os.path.exists(pp):
                with open(pp, "rb") as f:
                    pb = f.read()
            return parse_colmap_model(cb, ib, pb, binary, keep_unsupported)
    raise FileNotFoundError(f"no cameras.bin or cameras.txt in {base}")


_cv_matrix = fn("po_opencv_read_matrix", c_int, ctypes.c_char_p, c_size, ctypes.c_char_p,
                ctypes.POINTER(ctypes.c_double), c_size, ctypes.POINTER(c_size),
                ctypes.POINTER(c_size), ctypes.POINTER(_PErr))
_cv_calib = fn("po_opencv_read_calibration", c_int, ctypes.c_char_p, c_size,
               ctypes.POINTER(ctypes.c_double), ctypes.POINTER(_Dist), ctypes.POINTER(c_size),
               ctypes.POINTER(c_size), ctypes.POINTER(_PErr))


def _cv_check(st: int, err: _PErr, what: str) -> None:
    if st != 0:
        msg = err.message.decode("utf-8", "replace")
        if st == ParseError.status:
            raise ParseError(f"{what}: line {err.line}: {msg}", st)
        check(st, f"{what}: {msg}" if msg else what)


def parse_opencv_matrix(text: str | bytes, name: str) -> np.ndarray:
    """One opencv-matrix node of an OpenCV FileStorage text (po_opencv_read_matrix).

    Parameters
    ----------
    text : str or bytes
        The file's contents, YAML or XML.
    name : str
        The node's key.

    Returns
    -------
    ndarray, shape (rows, cols)
        Its values.
    """
    b = text.encode("utf-8") if isinstance(text, str) else bytes(text)
    rows, cols, err = c_size(0), c_size(0), _PErr()
    st = _cv_matrix(b, len(b), name.encode("utf-8"), None, 0, ctypes.byref(rows),
                    ctypes.byref(cols), ctypes.byref(err))
    if st != 12:  # PO_EWORKSPACE: the size is known
        _cv_check(st, err, "parse_opencv_matrix")
    out = np.zeros(rows.value * cols.value)
    st = _cv_matrix(b, len(b), name.encode("utf-8"),
                    out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), out.size,
                    ctypes.byref(rows), ctypes.byref(cols), ctypes.byref(err))
    _cv_check(st, err, "parse_opencv_matrix")
    return out.reshape(rows.value, cols.value)


def read_opencv_calibration(path: str | os.PathLike[str]
                            ) -> tuple[np.ndarray, Distortion, tuple[int, int]]:
    """An OpenCV calibration file (cv2.FileStorage YAML or XML; po_opencv_read_calibration).

    Parameters
    ----------
    path : str or path-like
        The file, with ``camera_matrix`` and ``distortion_coefficients`` (or cameraMatrix /
        K, distCoeffs / dist_coeffs / D) and optionally ``image_width``, ``image_height``.

    Returns
    -------
    K : ndarray, shape (3, 3)
        The camera matrix (OpenCV's pixels: the centre of the top-left pixel at (0, 0)).
    distortion : Distortion
        "opencv" or "opencv_rational".
    size : tuple of int
        (width, height), (0, 0) when the file has none.
    """
    with open(os.fspath(path), "rb") as f:
        b = f.read()
    K = np.zeros(9)
    d = _Dist()
    w, h, err = c_size(0), c_size(0), _PErr()
    st = _cv_calib(b, len(b), K.ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
                   ctypes.byref(d), ctypes.byref(w), ctypes.byref(h), ctypes.byref(err))
    _cv_check(st, err, "read_opencv_calibration")
    name = _MODEL_NAMES[int(d.model)]
    dist = Distortion(name, d.fx, d.fy, d.cx, d.cy,
                      tuple(d.p[k] for k in range(distortion_nparams(name))))
    return K.reshape(3, 3), dist, (int(w.value), int(h.value))


class _BCam(ctypes.Structure):
    _fields_ = [("f", ctypes.c_double), ("k1", ctypes.c_double), ("k2", ctypes.c_double),
                ("R", ctypes.c_double * 9), ("t", ctypes.c_double * 3)]


_bundler_read = fn("po_bundler_read", c_int, ctypes.c_char_p, c_size, ctypes.POINTER(_BCam),
                   c_size, ctypes.POINTER(c_size), ctypes.POINTER(_PErr))
_bundler_dist = fn("po_bundler_distortion", c_int, ctypes.POINTER(_BCam), c_size, c_size,
                   c_int, ctypes.POINTER(_Dist))


def read_bundler(path: str | os.PathLike[str], sizes: list[tuple[int, int]] | None = None,
                 origin: str = "centre") -> list[dict[str, Any]]:
    """The cameras of a Bundler v0.3 bundle file (po_bundler_read, po_bundler_distortion).

    Parameters
    ----------
    path : str or path-like
        bundle.out. Its points are checked but not returned.
    sizes : list of (width, height), optional
        The image size of each camera (the bundle file has none; list.txt's images have):
        with them, each camera gets its lens as a `Distortion` (COLMAP's RADIAL, the
        principal point at the image centre).
    origin : str
        "centre" (OpenCV's pixels) or "corner" (COLMAP's) for those lenses; y down.

    Returns
    -------
    list of dict
        Per camera ``f``, ``k1``, ``k2``, ``R`` (3, 3) and ``t`` (3,) as stored (world →
        camera, looking along −z) and ``distortion`` (None without sizes or for a camera
        Bundler did not reconstruct, f = 0).
    """
    with open(os.fspath(path), "rb") as f:
        b = f.read()
    n, err = c_size(0), _PErr()
    _cv_check(_bundler_read(b, len(b), None, 0, ctypes.byref(n), ctypes.byref(err)), err,
              "read_bundler")
    cams = (_BCam * max(n.value, 1))()
    _cv_check(_bundler_read(b, len(b), cams, n.value, ctypes.byref(n), ctypes.byref(err)), err,
              "read_bundler")
    if sizes is not None and len(sizes) != n.value:
        raise InvalidArgumentError(f"read_bundler: {n.value} cameras, {len(sizes)} sizes", 1)
    org = {"corner": 0, "centre": 1}.get(origin)
    if org is None:
        raise InvalidArgumentError(f"read_bundler: origin {origin!r} not 'centre' or 'corner'", 1)
    out = []
    for i in range(n.value):
        c = cams[i]
        dist = None
        if sizes is not None and c.f > 0:
            d = _Dist()
            check(_bundler_dist(ctypes.byref(c), int(sizes[i][0]), int(sizes[i][1]), org,
                                ctypes.byref(d)), "read_bundler")
            dist = Distortion("colmap_radial", d.fx, d.fy, d.cx, d.cy, (d.p[0], d.p[1]))
        out.append({"f": c.f, "k1": c.k1, "k2": c.k2, "R": np.array(c.R[:]).reshape(3, 3),
                    "t": np.array(c.t[:]), "distortion": dist})
    return out
