"""DE §3.1.2: the P-matrix exchange format (docs/exchange-format.md), correction
grids, and the VGG / Pix4D / COLMAP converters.

A camera is a dict: ``name`` (str), ``size`` ((width, height), (0, 0) = unknown), ``P``
((3, 4) array), optionally ``cov`` ((12, 12)), ``grid`` (dict with ``nx, ny, x0, y0, dx, dy``
and ``d`` of shape (ny, nx, 2)), ``K``, ``R`` ((3, 3)) and ``X0`` ((3,)) — derived, never
authoritative. Parse errors raise ``porient.ParseError`` whose message starts with
``line N:``.
"""

from __future__ import annotations

import ctypes
import os
from typing import Any, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import (InvalidArgumentError, ParseError, PorientIOError, UnsupportedError,
                   c_double_p, c_int, c_size, check, field_ptr, file_error, fn, matrix, ptr,
                   vec)

__all__ = [
    "read_cameras", "write_cameras", "parse_cameras", "parse_cameras_alloc", "format_cameras",
    "grid_eval",
    "correct_point", "uncorrect_point", "convention_matrix", "camera_remove_offset",
    "read_vgg", "write_vgg", "read_pix4d", "write_pix4d", "read_colmap", "write_colmap",
]

NAME_MAX, UNITS_MAX = 256, 16
ORIGINS = {"corner": 0, "centre": 1, "image-centre": 2}
YAXES = {"down": 0, "up": 1}


class _ParseError(ctypes.Structure):
    _fields_ = [("line", c_size), ("message", ctypes.c_char * 128)]


class _Header(ctypes.Structure):
    _fields_ = [("version_major", c_int), ("version_minor", c_int),
                ("units", ctypes.c_char * UNITS_MAX), ("has_offset", c_int),
                ("offset", ctypes.c_double * 3), ("origin", c_int), ("yaxis", c_int)]


class _Grid(ctypes.Structure):
    _fields_ = [("nx", c_size), ("ny", c_size), ("x0", ctypes.c_double),
                ("y0", ctypes.c_double), ("dx", ctypes.c_double), ("dy", ctypes.c_double),
                ("d", c_double_p)]


class _Camera(ctypes.Structure):
    _fields_ = [("name", ctypes.c_char * NAME_MAX), ("width", c_size), ("height", c_size),
                ("P", ctypes.c_double * 12), ("has_cov", c_int),
                ("cov", ctypes.c_double * 144), ("has_grid", c_int), ("grid", _Grid),
                ("has_krx", c_int), ("K", ctypes.c_double * 9), ("R", ctypes.c_double * 9),
                ("X0", ctypes.c_double * 3)]


_cam_p = ctypes.POINTER(_Camera)
_err_p = ctypes.POINTER(_ParseError)
_hdr_p = ctypes.POINTER(_Header)
_grid_p = ctypes.POINTER(_Grid)
_size_p = ctypes.POINTER(c_size)

_header_init = fn("po_exchange_header_init", None, _hdr_p)
_camera_init = fn("po_camera_init", None, _cam_p)
_cam_pp = ctypes.POINTER(_cam_p)
_read_alloc = fn("po_exchange_read_alloc", c_int, ctypes.c_char_p, c_size, _hdr_p, _cam_pp,
                 ctypes.POINTER(c_size), _err_p)
_read_path = fn("po_exchange_read_path", c_int, ctypes.c_char_p, _hdr_p, _cam_pp,
                ctypes.POINTER(c_size), _err_p)
_exchange_free = fn("po_exchange_free", None, _cam_p)
_write_path = fn("po_exchange_write_path", c_int, ctypes.c_char_p, _hdr_p, c_size, _cam_p,
                 ctypes.c_uint)
_read = fn("po_exchange_read", c_int, ctypes.c_char_p, c_size, _hdr_p, _cam_p, c_size,
           c_double_p, c_size, _size_p, _size_p, _err_p)
_write = fn("po_exchange_write", c_int, _hdr_p, c_size, _cam_p, ctypes.c_uint,
            ctypes.c_char_p, c_size, _size_p)
_grid_eval = fn("po_grid_eval", c_int, _grid_p, ctypes.c_double, ctypes.c_double, c_double_p)
_correct = fn("po_correct_point", c_int, _grid_p, c_double_p, c_double_p)
_uncorrect = fn("po_uncorrect_point", c_int, _grid_p, c_double_p, c_double_p)
_convention = fn("po_convention_matrix", c_int, c_int, c_int, c_size, c_size, c_double_p)
_remove_offset = fn("po_camera_remove_offset", c_int, c_double_p, c_double_p, c_double_p)
_vgg_read = fn("po_vgg_read", c_int, ctypes.c_char_p, c_size, c_double_p, _err_p)
_vgg_write = fn("po_vgg_write", c_int, c_double_p, ctypes.c_char_p, c_size, _size_p)
_pix_offset = fn("po_pix4d_read_offset", c_int, ctypes.c_char_p, c_size, c_double_p, _err_p)
_pix_read = fn("po_pix4d_read_pmatrix", c_int, ctypes.c_char_p, c_size, _cam_p, c_size,
               _size_p, _err_p)
_pix_write = fn("po_pix4d_write_pmatrix", c_int, c_size, _cam_p, ctypes.c_char_p, c_size,
                _size_p)
_pix_write_offset = fn("po_pix4d_write_offset", c_int, c_double_p, ctypes.c_char_p, c_size,
                       _size_p)
_colmap_read = fn("po_colmap_read", c_int, ctypes.c_char_p, c_size, ctypes.c_char_p, c_size,
                  c_int, c_int, _cam_p, c_size, _size_p, _err_p)
_colmap_write = fn("po_colmap_write", c_int, c_size, _cam_p, c_int, c_int, ctypes.c_uint,
                   ctypes.c_char_p, c_size, _size_p, ctypes.c_char_p, c_size, _size_p)

PO_EPARSE, PO_EWORKSPACE, PO_EUNSUPPORTED = 8, 12, 13


def _parse_check(status, err, what):
    if status == PO_EPARSE:
        msg = err.message.decode("utf-8", "replace")
        raise ParseError(f"{what}: line {err.line}: {msg}", PO_EPARSE)
    check(status, what)


def _bytes(text):
    return text.encode("utf-8") if isinstance(text, str) else bytes(text)


def _to_dict(c):
    d = {"name": c.name.decode("utf-8"), "size": (int(c.width), int(c.height)),
         "P": np.array(c.P[:]).reshape(3, 4)}
    if c.has_cov:
        d["cov"] = np.array(c.cov[:]).reshape(12, 12)
    if c.has_grid:
        g = c.grid
        n = 2 * g.nx * g.ny
        d["grid"] = {"nx": int(g.nx), "ny": int(g.ny), "x0": g.x0, "y0": g.y0, "dx": g.dx,
                     "dy": g.dy,
                     "d": np.ctypeslib.as_array(g.d, (n,)).copy().reshape(g.ny, g.nx, 2)}
    if c.has_krx:
        d["K"] = np.array(c.K[:]).reshape(3, 3)
        d["R"] = np.array(c.R[:]).reshape(3, 3)
        d["X0"] = np.array(c.X0[:])
    return d


def _grid_struct(g, keep):
    d = np.ascontiguousarray(g["d"], dtype=np.float64).reshape(-1)
    keep.append(d)
    s = _Grid()
    s.nx, s.ny = int(g["nx"]), int(g["ny"])
    if d.size != 2 * s.nx * s.ny:
        raise InvalidArgumentError("grid d must have ny·nx·2 values", 1)
    s.x0, s.y0, s.dx, s.dy = float(g["x0"]), float(g["y0"]), float(g["dx"]), float(g["dy"])
    s.d = field_ptr(d)
    return s


def _to_struct(cam, keep):
    c = _Camera()
    _camera_init(ctypes.byref(c))  # the library's defaults for every field
    name = cam["name"].encode("utf-8")
    if len(name) >= NAME_MAX:
        raise InvalidArgumentError("image name too long", 1)
    c.name = name
    w, h = cam.get("size", (0, 0))
    c.width, c.height = int(w), int(h)
    c.P[:] = list(matrix(cam["P"], (3, 4), "P"))
    if cam.get("cov") is not None:
        c.has_cov = 1
        c.cov[:] = list(matrix(cam["cov"], (12, 12), "cov"))
    if cam.get("grid") is not None:
        c.has_grid = 1
        c.grid = _grid_struct(cam["grid"], keep)
    if cam.get("K") is not None and cam.get("R") is not None and cam.get("X0") is not None:
        c.has_krx = 1
        c.K[:] = list(matrix(cam["K"], (3, 3), "K"))
        c.R[:] = list(matrix(cam["R"], (3, 3), "R"))
        c.X0[:] = list(vec(cam["X0"], 3, "X0"))
    return c


def _cam_array(cameras, keep):
    arr = (_Camera * max(1, len(cameras)))()
    for i, cam in enumerate(cameras):
        arr[i] = _to_struct(cam, keep)
    return arr


def _call_text(call, what):
    """call(buf, cap, needed_p) -> status, run twice: size query, then the text."""
    need = c_size(0)
    st = call(None, 0, ctypes.byref(need))
    if st != PO_EWORKSPACE:
        check(st, what)
    buf = ctypes.create_string_buffer(need.value + 1)
    check(call(buf, need.value + 1, ctypes.byref(need)), what)
    return buf.raw[:need.value].decode("utf-8")


def _header_dict(hdr):
    inv_o = {v: k for k, v in ORIGINS.items()}
    inv_y = {v: k for k, v in YAXES.items()}
    return {"version": (hdr.version_major, hdr.version_minor),
            "units": hdr.units.decode("ascii"),
            "offset": np.array(hdr.offset[:]) if hdr.has_offset else None,
            "origin": inv_o[hdr.origin], "yaxis": inv_y[hdr.yaxis]}


def _read_allocated(call, what, with_header):
    """call(hdr_p, cams_pp, n_p, err_p) -> status with a library-allocated camera block,
    converted to dicts and freed with po_exchange_free."""
    err, hdr = _ParseError(), _Header()
    cams, n = _cam_p(), c_size(0)
    st = call(ctypes.byref(hdr), ctypes.byref(cams), ctypes.byref(n), ctypes.byref(err))
    try:
        _parse_check(st, err, what)
        out = [_to_dict(cams[i]) for i in range(n.value)]  # copies, grids included
    finally:
        _exchange_free(cams)
    return (_header_dict(hdr), out) if with_header else out


def parse_cameras(text: str | bytes, with_header: bool = False
                  ) -> list[dict[str, Any]] | tuple[dict[str, Any], list[dict[str, Any]]]:
    """Cameras of an exchange file's text (str or bytes); with_header: (header, cameras),
    the header a dict (units, offset or None, origin, yaxis, version).
    Uses the allocation-free two-call reader (po_exchange_read), so it also works with a
    library built with -Dmalloc=disabled.

    Parameters
    ----------
    text : str or bytes
        The text of an exchange file (docs/exchange-format.md), UTF-8.
    with_header : bool, optional
        Also return the file's header.

    Returns
    -------
    cameras : list of dict
        One dict per camera, in file order (keys as in the module doc); with with_header a
        tuple (header, cameras), header a dict with ``version``, ``units``, ``offset`` ((3,)
        array or None), ``origin`` and ``yaxis``.

    Raises
    ------
    porient.ParseError
        The text is not a valid exchange file; the message starts with ``line N:``.
    """
    data = _bytes(text)
    err, hdr = _ParseError(), _Header()
    n, ng = c_size(0), c_size(0)
    st = _read(data, len(data), None, None, 0, None, 0, ctypes.byref(n), ctypes.byref(ng),
               ctypes.byref(err))
    _parse_check(st, err, "exchange file")
    cams = (_Camera * max(1, n.value))()
    grid = np.zeros(max(1, ng.value))
    st = _read(data, len(data), ctypes.byref(hdr), cams, n.value, ptr(grid), ng.value,
               ctypes.byref(n), ctypes.byref(ng), ctypes.byref(err))
    _parse_check(st, err, "exchange file")
    out = [_to_dict(cams[i]) for i in range(n.value)]
    return (_header_dict(hdr), out) if with_header else out


def parse_cameras_alloc(text: str | bytes, with_header: bool = False
                        ) -> list[dict[str, Any]] | tuple[dict[str, Any], list[dict[str, Any]]]:
    """As parse_cameras, through the library's allocating reader po_exchange_read_alloc.

    Parameters
    ----------
    text : str or bytes
        The text of an exchange file (docs/exchange-format.md), UTF-8.
    with_header : bool, optional
        Also return the file's header.

    Returns
    -------
    cameras : list of dict
        One dict per camera, in file order (keys as in the module doc); with with_header a
        tuple (header, cameras), header a dict with ``version``, ``units``, ``offset`` ((3,)
        array or None), ``origin`` and ``yaxis``.

    Raises
    ------
    porient.ParseError
        The text is not a valid exchange file; the message starts with ``line N:``.
    porient.OutOfMemoryError
        The library could not allocate the cameras.
    porient.UnsupportedError
        The library was built without malloc (use parse_cameras).
    """
    data = _bytes(text)
    return _read_allocated(lambda h, c, n, e: _read_alloc(data, len(data), h, c, n, e),
                           "exchange file", with_header)


def read_cameras(path: str | os.PathLike[str], with_header: bool = False
                 ) -> list[dict[str, Any]] | tuple[dict[str, Any], list[dict[str, Any]]]:
    """porient.read_cameras(path) -> list of camera dicts (see the module doc), read by the
    library (po_exchange_read_path); errors: ParseError (with the line), PorientIOError.

    Parameters
    ----------
    path : str or os.PathLike
        The exchange file.
    with_header : bool, optional
        Also return the file's header.

    Returns
    -------
    cameras : list of dict
        One dict per camera, in file order (keys as in the module doc); with with_header a
        tuple (header, cameras), header a dict with ``version``, ``units``, ``offset`` ((3,)
        array or None), ``origin`` and ``yaxis``.

    Raises
    ------
    porient.ParseError
        The file is not a valid exchange file; the message starts with the path and
        ``line N:``.
    porient.PorientIOError
        The file cannot be opened or read (an OSError; OSError itself from the fallback of a
        library built without stdio).
    """
    p = str(path).encode()
    try:
        return _read_allocated(lambda h, c, n, e: _read_path(p, h, c, n, e), str(path),
                               with_header)
    except PorientIOError as e:  # as Python's own: FileNotFoundError, errno, filename
        raise file_error("read_cameras", path, write=False) from e
    except UnsupportedError:  # a library built without malloc/stdio: read here, parse there
        with open(path, "rb") as f:
            return parse_cameras(f.read(), with_header)


def format_cameras(cameras: Sequence[dict[str, Any]], units: str = "m",
                   offset: ArrayLike | None = None,
                   origin: str = "centre", yaxis: str = "down", derived: bool = False) -> str:
    """The exchange-format text of the cameras (derived: add K, R, X0 lines).

    Parameters
    ----------
    cameras : sequence of dict
        Camera dicts as the readers return them (``name`` and ``P`` at least).
    units : str, optional
        Units of the object coordinates (at most 15 ASCII characters).
    offset : array_like, shape (3,), optional
        Offset of the object coordinates (P holds for X − offset).
    origin : {"corner", "centre", "image-centre"}, optional
        Pixel coordinate origin of P.
    yaxis : {"down", "up"}, optional
        Direction of the image y axis.
    derived : bool, optional
        Also write the derived K, R, X0 lines.

    Returns
    -------
    str
        The exchange-format text.

    Raises
    ------
    porient.InvalidArgumentError
        A camera's P is not (3, 4) (cov (12, 12), K, R (3, 3), X0 (3,)), a name is too long or
        a grid's d has the wrong size.
    KeyError
        An unknown origin or yaxis, or a camera without ``name`` or ``P``.
    porient.NonFiniteError
        A matrix has a NaN or infinite entry.
    """
    hdr = _header_struct(units, offset, origin, yaxis)
    keep: list[Any] = []  # the arrays the C structs point into, alive for the call
    arr = _cam_array(cameras, keep)
    return _call_text(lambda b, c, n: _write(ctypes.byref(hdr), len(cameras), arr,
                                             1 if derived else 0, b, c, n), "write_cameras")


def _header_struct(units="m", offset=None, origin="centre", yaxis="down"):
    hdr = _Header()
    _header_init(ctypes.byref(hdr))
    hdr.units = units.encode("ascii")
    if offset is not None:
        hdr.has_offset = 1
        hdr.offset[:] = list(vec(offset, 3, "offset"))
    hdr.origin, hdr.yaxis = ORIGINS[origin], YAXES[yaxis]
    return hdr


def write_cameras(path: str | os.PathLike[str], cameras: Sequence[dict[str, Any]],
                  units: str = "m", offset: ArrayLike | None = None,
                  origin: str = "centre", yaxis: str = "down", derived: bool = False) -> None:
    """porient.write_cameras(path, cameras, units=, offset=, origin=, yaxis=, derived=),
    written by the library (po_exchange_write_path).

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (replaced).
    cameras : sequence of dict
        Camera dicts as the readers return them (``name`` and ``P`` at least).
    units : str, optional
        Units of the object coordinates (at most 15 ASCII characters).
    offset : array_like, shape (3,), optional
        Offset of the object coordinates (P holds for X − offset).
    origin : {"corner", "centre", "image-centre"}, optional
        Pixel coordinate origin of P.
    yaxis : {"down", "up"}, optional
        Direction of the image y axis.
    derived : bool, optional
        Also write the derived K, R, X0 lines.

    Returns
    -------
    None

    Raises
    ------
    porient.InvalidArgumentError
        A camera's P is not (3, 4) (cov (12, 12), K, R (3, 3), X0 (3,)), a name is too long or
        a grid's d has the wrong size.
    KeyError
        An unknown origin or yaxis, or a camera without ``name`` or ``P``.
    porient.NonFiniteError
        A matrix has a NaN or infinite entry.
    porient.PorientIOError
        The file cannot be written (an OSError).
    """
    hdr = _header_struct(units, offset, origin, yaxis)
    keep: list[Any] = []  # the arrays the C structs point into, alive for the call
    arr = _cam_array(cameras, keep)
    st = _write_path(str(path).encode(), ctypes.byref(hdr), len(cameras), arr,
                     1 if derived else 0)
    if st == PO_EUNSUPPORTED:  # a library built without stdio: format there, write here
        text = format_cameras(cameras, units, offset, origin, yaxis, derived)
        with open(path, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        return
    if st == 9:  # PO_EIO: as Python's own (FileNotFoundError, PermissionError, ...)
        raise file_error("write_cameras", path, write=True)
    check(st, f"write_cameras {path}")


def grid_eval(grid: dict[str, Any], x: float, y: float) -> NDArray[np.float64]:
    """(Δx', Δy') of a correction grid dict at (x, y), bilinear, clamped.

    Parameters
    ----------
    grid : dict
        Correction grid: ``nx``, ``ny``, ``x0``, ``y0``, ``dx``, ``dy`` and ``d``, shape
        (ny, nx, 2), the corrections (Δx', Δy') at the nodes, pixels.
    x, y : float
        The image point, pixels.

    Returns
    -------
    delta : ndarray, shape (2,)
        (Δx', Δy') bilinearly interpolated, clamped to the grid's border.

    Raises
    ------
    porient.InvalidArgumentError
        The grid's d does not have ny·nx·2 values, or nx, ny < 1 or dx, dy ≤ 0.
    porient.NonFiniteError
        x, y or the grid have a NaN or infinite value.
    """
    keep: list[Any] = []  # the arrays the C structs point into, alive for the call
    g = _grid_struct(grid, keep)
    out = np.empty(2)
    check(_grid_eval(ctypes.byref(g), float(x), float(y), ptr(out)), "grid_eval")
    return out


def _grid_map(f: Any, name: str) -> Any:
    def call(grid: dict[str, Any], xy: ArrayLike) -> NDArray[np.float64]:
        keep: list[Any] = []
        g = _grid_struct(grid, keep)
        a, out = vec(xy, 2, "point"), np.empty(2)
        check(f(ctypes.byref(g), ptr(a), ptr(out)), name)
        return out
    return call


_correct_point = _grid_map(_correct, "correct_point")
_uncorrect_point = _grid_map(_uncorrect, "uncorrect_point")


def correct_point(grid: dict[str, Any], xy: ArrayLike) -> NDArray[np.float64]:
    """Observed → projective: x = x_a − Δ(x_a) (P_a = dK · P).

    Parameters
    ----------
    grid : dict
        Correction grid: ``nx``, ``ny``, ``x0``, ``y0``, ``dx``, ``dy`` and ``d``, shape
        (ny, nx, 2), the corrections (Δx', Δy') at the nodes, pixels.
    xy : array_like, shape (2,)
        The image point, pixels.

    Returns
    -------
    ndarray, shape (2,)
        The projective point x (for P).

    Raises
    ------
    porient.InvalidArgumentError
        The grid is invalid (d not of ny·nx·2 values, nx, ny < 1, dx, dy ≤ 0), or xy does not
        have 2 elements.
    porient.NonFiniteError
        xy or a grid node used has a NaN or infinite value.
    """
    return _correct_point(grid, xy)


def uncorrect_point(grid: dict[str, Any], xy: ArrayLike) -> NDArray[np.float64]:
    """Projective → observed: solves x_a = x + Δ(x_a) (Newton).

    Parameters
    ----------
    grid : dict
        Correction grid: ``nx``, ``ny``, ``x0``, ``y0``, ``dx``, ``dy`` and ``d``, shape
        (ny, nx, 2), the corrections (Δx', Δy') at the nodes, pixels.
    xy : array_like, shape (2,)
        The image point, pixels.

    Returns
    -------
    ndarray, shape (2,)
        The observed point x_a.

    Raises
    ------
    porient.InvalidArgumentError
        The grid is invalid (d not of ny·nx·2 values, nx, ny < 1, dx, dy ≤ 0), or xy does not
        have 2 elements.
    porient.NonFiniteError
        xy or a grid node used has a NaN or infinite value.
    porient.NoConvergenceError
        The Newton iteration did not converge (a grid that folds).
    """
    return _uncorrect_point(grid, xy)


def convention_matrix(origin: str, yaxis: str, width: int = 0,
                      height: int = 0) -> NDArray[np.float64]:
    """H (3, 3): x_conv = H x_corner_down (origin 'corner'/'centre'/'image-centre').

    Parameters
    ----------
    origin : {"corner", "centre", "image-centre"}
        The pixel coordinate origin of the target convention.
    yaxis : {"down", "up"}
        The direction of its y axis.
    width, height : int, optional
        Image size in pixels (needed for "image-centre" and "up").

    Returns
    -------
    H : ndarray, shape (3, 3)
        x_conv = H x_corner_down, row-major.

    Raises
    ------
    KeyError
        An unknown origin or yaxis.
    porient.InvalidArgumentError
        The image size is needed but unknown (0).
    """
    H = np.empty(9)
    check(_convention(ORIGINS[origin], YAXES[yaxis], int(width), int(height), ptr(H)),
          "convention_matrix")
    return H.reshape(3, 3)


def camera_remove_offset(P: ArrayLike, offset: ArrayLike) -> NDArray[np.float64]:
    """P_world = P · [[I, −offset], [0, 1]].

    Parameters
    ----------
    P : array_like, shape (3, 4)
        Projection matrix for object coordinates minus offset.
    offset : array_like, shape (3,)
        The offset of the object coordinates.

    Returns
    -------
    P_world : ndarray, shape (3, 4)
        Projection matrix for the object coordinates themselves.

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4) or offset does not have 3 elements.
    porient.NonFiniteError
        An input has a NaN or infinite entry.
    """
    P, o, out = matrix(P, (3, 4), "P"), vec(offset, 3, "offset"), np.empty(12)
    check(_remove_offset(ptr(P), ptr(o), ptr(out)), "camera_remove_offset")
    return out.reshape(3, 4)


def read_vgg(path: str | os.PathLike[str]) -> NDArray[np.float64]:
    """P (3, 4) of a VGG .P file (no name, size or convention in the file).

    Parameters
    ----------
    path : str or os.PathLike
        The .P file.

    Returns
    -------
    P : ndarray, shape (3, 4)
        The projection matrix (pixels, the file's convention).

    Raises
    ------
    OSError
        The file cannot be read (FileNotFoundError, PermissionError, …).
    porient.ParseError
        The file holds no valid 3×4 matrix; the message starts with the path and ``line N:``.
    """
    with open(path, "rb") as f:
        data = f.read()
    P, err = np.empty(12), _ParseError()
    _parse_check(_vgg_read(data, len(data), ptr(P), ctypes.byref(err)), err, str(path))
    return P.reshape(3, 4)


def write_vgg(path: str | os.PathLike[str], P: ArrayLike) -> None:
    """Writes P as a VGG .P file (loses everything but P).

    Parameters
    ----------
    path : str or os.PathLike
        The .P file to write (replaced).
    P : array_like, shape (3, 4)
        The projection matrix.

    Returns
    -------
    None

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4).
    porient.DegenerateError
        P = 0 or of rank < 3.
    porient.NonFiniteError
        P has a NaN or infinite entry.
    OSError
        The file cannot be written.
    """
    P = matrix(P, (3, 4), "P")
    text = _call_text(lambda b, c, n: _vgg_write(ptr(P), b, c, n), "write_vgg")
    with open(path, "w", encoding="ascii", newline="\n") as f:
        f.write(text)


def read_pix4d(pmatrix_path: str | os.PathLike[str],
               offset_path: str | os.PathLike[str] | None = None
               ) -> tuple[list[dict[str, Any]], NDArray[np.float64] | None]:
    """(cameras, offset or None) of a Pix4D pmatrix.txt (+ offset.xyz). P holds for object
    coordinates minus the offset; pixels: corner origin, y down; sizes unknown (0, 0).

    Parameters
    ----------
    pmatrix_path : str or os.PathLike
        Pix4D's pmatrix.txt (one ``name P11 … P34`` line per image).
    offset_path : str or os.PathLike, optional
        Pix4D's offset.xyz.

    Returns
    -------
    cameras : list of dict
        One camera dict per line, size (0, 0).
    offset : ndarray, shape (3,), or None
        The offset (None without offset_path).

    Raises
    ------
    OSError
        A file cannot be read.
    porient.ParseError
        A file is not valid; the message starts with the path and ``line N:``.
    """
    with open(pmatrix_path, "rb") as f:
        data = f.read()
    err, n = _ParseError(), c_size(0)
    _parse_check(_pix_read(data, len(data), None, 0, ctypes.byref(n), ctypes.byref(err)), err,
                 str(pmatrix_path))
    cams = (_Camera * max(1, n.value))()
    _parse_check(_pix_read(data, len(data), cams, n.value, ctypes.byref(n), ctypes.byref(err)),
                 err, str(pmatrix_path))
    offset = None
    if offset_path is not None:
        with open(offset_path, "rb") as f:
            od = f.read()
        offset = np.empty(3)
        _parse_check(_pix_offset(od, len(od), ptr(offset), ctypes.byref(err)), err,
                     str(offset_path))
    return [_to_dict(cams[i]) for i in range(n.value)], offset


def write_pix4d(pmatrix_path: str | os.PathLike[str], cameras: Sequence[dict[str, Any]],
                offset: ArrayLike | None = None,
                offset_path: str | os.PathLike[str] | None = None) -> None:
    """Writes pmatrix.txt (and offset.xyz if both offset and offset_path are given).
    Loses sizes, convention, covariance, grids, K/R/X0.

    Parameters
    ----------
    pmatrix_path : str or os.PathLike
        The pmatrix.txt to write (replaced).
    cameras : sequence of dict
        Camera dicts as the readers return them (``name`` and ``P`` at least).
    offset : array_like, shape (3,), optional
        The offset of the object coordinates.
    offset_path : str or os.PathLike, optional
        The offset.xyz to write (only with offset).

    Returns
    -------
    None

    Raises
    ------
    porient.InvalidArgumentError
        A camera's P is not (3, 4) (cov (12, 12), K, R (3, 3), X0 (3,)), a name is too long or
        a grid's d has the wrong size.
    KeyError
        An unknown origin or yaxis, or a camera without ``name`` or ``P``.
    porient.NonFiniteError
        A matrix has a NaN or infinite entry.
    porient.DegenerateError
        A P of rank < 3.
    OSError
        A file cannot be written.
    """
    keep: list[Any] = []  # the arrays the C structs point into, alive for the call
    arr = _cam_array(cameras, keep)
    text = _call_text(lambda b, c, n: _pix_write(len(cameras), arr, b, c, n), "write_pix4d")
    with open(pmatrix_path, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
    if offset is not None and offset_path is not None:
        o = vec(offset, 3, "offset")
        t = _call_text(lambda b, c, n: _pix_write_offset(ptr(o), b, c, n), "write_pix4d")
        with open(offset_path, "w", encoding="ascii", newline="\n") as f:
            f.write(t)


def read_colmap(cameras_path: str | os.PathLike[str], images_path: str | os.PathLike[str],
                origin: str = "centre",
                yaxis: str = "down") -> list[dict[str, Any]]:
    """Cameras of a COLMAP text model (PINHOLE / SIMPLE_PINHOLE), P in the convention asked
    for (COLMAP's own is corner, down: 'centre' applies the half-pixel shift).

    Parameters
    ----------
    cameras_path, images_path : str or os.PathLike
        COLMAP's cameras.txt and images.txt.
    origin : {"corner", "centre", "image-centre"}, optional
        The pixel convention of the returned P.
    yaxis : {"down", "up"}, optional
        The direction of the y axis of the returned P.

    Returns
    -------
    cameras : list of dict
        One dict per camera, in file order (keys as in the module doc).

    Raises
    ------
    OSError
        A file cannot be read.
    KeyError
        An unknown origin or yaxis.
    porient.ParseError
        A file is not valid, or a camera model other than PINHOLE / SIMPLE_PINHOLE.
    """
    with open(cameras_path, "rb") as f:
        cd = f.read()
    with open(images_path, "rb") as f:
        idata = f.read()
    err, n = _ParseError(), c_size(0)
    o, y = ORIGINS[origin], YAXES[yaxis]
    st = _colmap_read(cd, len(cd), idata, len(idata), o, y, None, 0, ctypes.byref(n),
                      ctypes.byref(err))
    _parse_check(st, err, "colmap")
    cams = (_Camera * max(1, n.value))()
    st = _colmap_read(cd, len(cd), idata, len(idata), o, y, cams, n.value, ctypes.byref(n),
                      ctypes.byref(err))
    _parse_check(st, err, "colmap")
    return [_to_dict(cams[i]) for i in range(n.value)]


def write_colmap(cameras_path: str | os.PathLike[str], images_path: str | os.PathLike[str],
                 cameras: Sequence[dict[str, Any]], origin: str = "centre",
                 yaxis: str = "down", drop_skew: bool = False) -> None:
    """Writes COLMAP cameras.txt and images.txt (sizes must be known; skew refused unless
    drop_skew). Loses the scale of P, covariance and grids.

    Parameters
    ----------
    cameras_path, images_path : str or os.PathLike
        COLMAP's cameras.txt and images.txt to write (replaced).
    cameras : sequence of dict
        Camera dicts as the readers return them (``name`` and ``P`` at least).
    origin : {"corner", "centre", "image-centre"}, optional
        The pixel convention of the cameras' P.
    yaxis : {"down", "up"}, optional
        The direction of the y axis of the cameras' P.
    drop_skew : bool, optional
        Write cameras with skew, dropping it (COLMAP has none), instead of refusing them.

    Returns
    -------
    None

    Raises
    ------
    porient.InvalidArgumentError
        A camera's P is not (3, 4) (cov (12, 12), K, R (3, 3), X0 (3,)), a name is too long or
        a grid's d has the wrong size.
    KeyError
        An unknown origin or yaxis, or a camera without ``name`` or ``P``.
    porient.NonFiniteError
        A matrix has a NaN or infinite entry.
    porient.InvalidArgumentError
        A camera's size is unknown, or it has skew and not drop_skew.
    OSError
        A file cannot be written.
    """
    keep: list[Any] = []  # the arrays the C structs point into, alive for the call
    arr = _cam_array(cameras, keep)
    o, y, fl = ORIGINS[origin], YAXES[yaxis], 1 if drop_skew else 0
    n1, n2 = c_size(0), c_size(0)
    st = _colmap_write(len(cameras), arr, o, y, fl, None, 0, ctypes.byref(n1), None, 0,
                       ctypes.byref(n2))
    if st != PO_EWORKSPACE:
        check(st, "write_colmap")
    b1 = ctypes.create_string_buffer(n1.value + 1)
    b2 = ctypes.create_string_buffer(n2.value + 1)
    check(_colmap_write(len(cameras), arr, o, y, fl, b1, n1.value + 1, ctypes.byref(n1), b2,
                        n2.value + 1, ctypes.byref(n2)), "write_colmap")
    with open(cameras_path, "wb") as f:
        f.write(b1.raw[:n1.value])
    with open(images_path, "wb") as f:
        f.write(b2.raw[:n2.value])

