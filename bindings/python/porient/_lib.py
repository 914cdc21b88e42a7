"""Loading of libporient and the shared helpers of the binding (ctypes, numpy)."""

from __future__ import annotations

import ctypes
import errno
import os
import pathlib
from typing import Any, Callable, Iterator, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "Error", "InvalidArgumentError", "NonFiniteError", "TooFewError", "DegenerateError",
    "NoConvergenceError", "OutOfMemoryError", "LapackError", "ParseError", "PorientIOError",
    "PorientFileNotFoundError", "PorientPermissionError", "PorientIsADirectoryError",
    "PorientNotADirectoryError",
    "CheiralityError", "CancelledError", "WorkspaceError", "UnsupportedError",
]

SONAME = "libporient.so.0"
# the version of this package; the library it loads must be the same (checked below), and
# meson.build's project() has the same (tests/python/test_package.py)
PACKAGE_VERSION = "0.1.0"


def _candidates() -> Iterator[str]:
    """Where the library is looked for, in this order: $PORIENT_LIBRARY (a system or other
    library, by path), the package's own directory (the wheel of `pip install .`), a build*/
    tree of the source checkout this file is in, the system's SONAME (ldconfig's paths)."""
    env = os.environ.get("PORIENT_LIBRARY")
    if env:
        yield env
        return
    here = pathlib.Path(__file__).resolve().parent
    # a wheel holds the library under its full name (libporient.so.0.1.0): no symlinks
    bundled = sorted(here.glob(SONAME + "*"))
    if bundled:
        yield str(bundled[0])
        return
    root = here.parents[2] if len(here.parents) > 2 else here  # bindings/python/porient
    if (root / "meson.build").exists() and (root / "src" / "porient.map").exists():
        for build in sorted(root.glob("build*")):
            lib = build / "src" / SONAME
            if lib.exists():
                yield str(lib)
    yield SONAME


def _open(path: str) -> ctypes.CDLL:
    """The library at path, if its po_version() is this package's version."""
    handle = ctypes.CDLL(path)
    version = handle.po_version
    version.restype = ctypes.c_char_p
    version.argtypes = []
    found = version().decode("ascii", "replace")
    if found != PACKAGE_VERSION:
        raise OSError(f"libporient {found}, but this package is {PACKAGE_VERSION}")
    return handle


def _load() -> ctypes.CDLL:
    errors: list[str] = []
    for path in _candidates():
        try:
            return _open(path)
        except (OSError, AttributeError) as e:  # try the next place
            errors.append(f"{path}: {e}")
    raise ImportError("cannot load libporient " + PACKAGE_VERSION + " (install the package "
                      "with `pip install .`, or set PORIENT_LIBRARY to the library's path): " +
                      "; ".join(errors))


lib = _load()

c_double_p = ctypes.POINTER(ctypes.c_double)
c_size = ctypes.c_size_t
c_int = ctypes.c_int
c_int_p = ctypes.POINTER(ctypes.c_int)


class Error(Exception):
    """A porient status code other than PO_OK. `status` holds the code."""

    status: int | None = None

    def __init__(self, message: str, status: int | None = None) -> None:
        super().__init__(message)
        if status is not None:
            self.status = status

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickled with its message and status (porient.batch sends a failed item's
        exception from a worker back to the caller)."""
        return (type(self), (str(self), self.status))


class InvalidArgumentError(Error, ValueError):
    status = 1


class NonFiniteError(Error, ValueError):
    status = 2


class TooFewError(Error, ValueError):
    status = 3


class DegenerateError(Error):
    status = 4


class NoConvergenceError(Error):
    status = 5


class OutOfMemoryError(Error, MemoryError):
    status = 6


class LapackError(Error):
    status = 7


class ParseError(Error, ValueError):
    status = 8


class PorientIOError(Error, OSError):
    status = 9


class PorientFileNotFoundError(PorientIOError, FileNotFoundError):
    """A file the library could not open because it does not exist (errno ENOENT): both a
    porient.PorientIOError and Python's FileNotFoundError, with errno, strerror, filename."""


class PorientPermissionError(PorientIOError, PermissionError):
    """A file the library may not open (EACCES, EPERM): PorientIOError and PermissionError."""


class PorientIsADirectoryError(PorientIOError, IsADirectoryError):
    """A path the library could not open as a file because it is a directory (EISDIR)."""


class PorientNotADirectoryError(PorientIOError, NotADirectoryError):
    """A path through a file where a directory should be (ENOTDIR)."""


def file_error(what: str, path: str | os.PathLike[str], write: bool) -> PorientIOError:
    """The exception of the library's PO_EIO on path, as Python's own would be: the errno
    of opening the file here the way the library did (read: open it; write: the checks
    of creating it, without creating it), the matching subclass (PorientFileNotFoundError,
    ...), errno, strerror and filename set, the message "what: [Errno 2] No such file or
    directory: 'path'". A plain PorientIOError when Python can open it (the library failed
    later, reading or writing)."""
    name = os.fspath(path)
    err: OSError | None = None
    try:
        if not write:
            with open(name, "rb"):
                pass
        else:
            parent = os.path.dirname(os.path.abspath(name))
            if os.path.isdir(name):
                err = OSError(errno.EISDIR, os.strerror(errno.EISDIR), name)
            elif not os.path.exists(parent):
                err = OSError(errno.ENOENT, os.strerror(errno.ENOENT), name)
            elif not os.path.isdir(parent):
                err = OSError(errno.ENOTDIR, os.strerror(errno.ENOTDIR), name)
            elif not os.access(parent, os.W_OK) or (os.path.exists(name) and
                                                    not os.access(name, os.W_OK)):
                err = OSError(errno.EACCES, os.strerror(errno.EACCES), name)
    except OSError as opened:
        err = opened
    if err is None or err.errno is None:
        return PorientIOError(f"{what}: {name}: {strerror(9)}", 9)
    cls: type[PorientIOError] = {
        errno.ENOENT: PorientFileNotFoundError, errno.EACCES: PorientPermissionError,
        errno.EPERM: PorientPermissionError, errno.EISDIR: PorientIsADirectoryError,
        errno.ENOTDIR: PorientNotADirectoryError}.get(err.errno, PorientIOError)
    out = cls(f"{what}: [Errno {err.errno}] {err.strerror}: {name!r}", 9)
    out.errno, out.strerror, out.filename = err.errno, err.strerror, name
    return out


class CheiralityError(Error):
    status = 10


class CancelledError(Error):
    status = 11


class WorkspaceError(Error):
    status = 12


class UnsupportedError(Error):
    status = 13


_BY_STATUS = {cls.status: cls for cls in (
    InvalidArgumentError, NonFiniteError, TooFewError, DegenerateError, NoConvergenceError,
    OutOfMemoryError, LapackError, ParseError, PorientIOError, CheiralityError,
    CancelledError, WorkspaceError, UnsupportedError)}


def fn(name: str, restype: Any, *argtypes: Any) -> Any:
    """Declare the C function `name` and return it."""
    f = getattr(lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)
    return f


def fn_addr(name: str, restype: Any, pointers: int) -> Any:
    """A handle of the C function `name` taking `pointers` pointer arguments as plain
    addresses (c_void_p, ints): for loops over the rows of an array, where an address is an
    addition and ptr()'s object per argument would be most of the cost. A handle of its own
    (lib[name] is a new function object; fn's argtypes stay as they are)."""
    f = lib[name]
    f.restype = restype
    f.argtypes = [ctypes.c_void_p] * pointers
    return f


_strerror = fn("po_strerror", ctypes.c_char_p, c_int)


def strerror(status: int) -> str:
    """The library's description of a status code.

    Parameters
    ----------
    status : int
        A porient status code: 0 (PO_OK) or the ``status`` of a `porient.Error` subclass
        (1 InvalidArgumentError … 13 UnsupportedError).

    Returns
    -------
    str
        The library's one-line description (po_strerror); an unknown code has a description
        too ("unknown status code"), never an exception.
    """
    return _strerror(int(status)).decode("utf-8")


NONFINITE, TOOFEW = 2, 3


def check(status: int, what: str = "",
          arrays: Sequence[tuple[str, NDArray[Any] | None]] = (),
          too_few: str | None = None) -> None:
    """Raise the exception of a status code (no-op for PO_OK), its message saying which
    argument and what was wrong where the caller can tell: for PO_ENONFINITE the first of
    the named arrays with a NaN or infinite entry and where ("x1: row 3 is [nan 2. 1.]");
    for PO_ETOOFEW the caller's too_few ("x1: 5 points, the 7-point solver needs 7"). The
    library's description follows in parentheses."""
    if status == 0:
        return
    cls = _BY_STATUS.get(status, Error)
    msg = strerror(status)
    detail = None
    if status == NONFINITE:
        detail = nonfinite_detail(arrays)
    elif status == TOOFEW:
        detail = too_few
    if detail:
        msg = f"{detail} ({msg})"
    raise cls(f"{what}: {msg}" if what else msg, status)


def nonfinite_detail(arrays: Sequence[tuple[str, NDArray[Any] | None]]) -> str | None:
    """Where the first non-finite entry of the named arrays is, or None (all finite: then an
    intermediate result overflowed)."""
    for name, a in arrays:
        if a is None:
            continue
        v = np.asarray(a, dtype=np.float64)
        bad = ~np.isfinite(v)
        if not bad.any():
            continue
        idx = tuple(int(k) for k in np.argwhere(bad)[0])
        if v.ndim == 2 and v.shape[1] <= 4:  # point rows
            return f"{name}: row {idx[0]} is {v[idx[0]]}, not finite"
        where = idx[0] if len(idx) == 1 else idx
        return f"{name}: entry {where} is {v[idx]}, not finite"
    if arrays:
        return "the inputs are finite, an intermediate result overflowed"
    return None


def too_few(name: str, have: int, need: int, solver: str, unit: str = "points") -> str | None:
    """The message of too few observations ("x1: 5 points, the 7-point solver needs 7"), or
    None when there are enough (the library's PO_ETOOFEW had another reason)."""
    if have >= need:
        return None
    return f"{name}: {have} {unit}, {solver} needs {need}"


def same_rows(*named: tuple[str, NDArray[Any]], unit: str = "points") -> int:
    """The common number of rows of the named arrays; InvalidArgumentError naming them and
    their counts when they differ ("x1, x2: 60 and 59 points, they must be as many")."""
    counts = [int(a.shape[0]) for _, a in named]
    if len(set(counts)) != 1:
        names = ", ".join(n for n, _ in named)
        have = ", ".join(str(c) for c in counts[:-1]) + f" and {counts[-1]}"
        raise InvalidArgumentError(f"{names}: {have} {unit}, they must be as many", 1)
    return counts[0]


_from_buffer: Callable[[Any], Any] = ctypes.c_double.from_buffer  # takes an ndarray


def ptr(a: NDArray[Any] | None) -> Any:
    """The data of a C-contiguous float64 array as a C double* argument (None for None).

    c_double.from_buffer(a) (a c_double over a's first element, which ctypes passes by
    reference to a c_double_p parameter, and which holds a reference to a) costs ~0.4 µs;
    a.ctypes.data_as costs ~3 µs (numpy's _ctypes object is built on every access), and
    was most of the binding's own cost per call (tools/bench-python.py). from_buffer needs
    a writable buffer of at least one double: a read-only or empty array (the caller's own,
    passed through by np.ascontiguousarray) takes the slow way.
    """
    if a is None:
        return None
    try:
        return _from_buffer(a)
    except (TypeError, ValueError, BufferError):
        return a.ctypes.data_as(c_double_p)


def addr(a: NDArray[Any]) -> int:
    """The address of a's data as an int, for fn_addr's handles (a must stay alive)."""
    try:
        return ctypes.addressof(_from_buffer(a))
    except (TypeError, ValueError, BufferError):
        return int(a.ctypes.data)


def field_ptr(a: NDArray[Any]) -> Any:
    """A POINTER(c_double) to a's data, for a struct field (ptr's c_double is an argument
    only: a field of type c_double_p takes a pointer object)."""
    return a.ctypes.data_as(c_double_p)


def vec(x: ArrayLike, n: int, name: str = "argument") -> NDArray[np.float64]:
    """A contiguous float64 copy of x with exactly n elements (any shape of that size)."""
    a = np.ascontiguousarray(x, dtype=np.float64).reshape(-1)
    if a.size != n:
        raise InvalidArgumentError(f"{name} must have {n} elements, got {a.size}", 1)
    return a.copy()


def mat(x: ArrayLike, rows: int, cols: int, name: str = "argument") -> NDArray[np.float64]:
    """A contiguous float64 (rows, cols) copy of x, which must have that shape: a matrix of
    another shape with the same number of entries (a (4,3) array for a 3×4 P, a flat 9-vector
    for F) is an error, not silently reshaped."""
    return matrix(x, (rows, cols), name).reshape(rows, cols)  # one shape check: matrix


def matrix(x: ArrayLike, shape: Sequence[int], name: str = "argument") -> NDArray[np.float64]:
    """A contiguous flat float64 copy of the row-major matrix or tensor x, which must have
    the given shape ((3,3) for K, R, F, E; (3,4) for P; (3,3,3) for T): as mat, no reshaping
    of an array of another shape."""
    a = np.asarray(x, dtype=np.float64)
    if a.shape != tuple(shape):
        dims = ",".join(str(k) for k in shape)
        raise InvalidArgumentError(f"{name} must have shape ({dims}), got shape {a.shape}", 1)
    return np.array(a, dtype=np.float64, order="C").reshape(-1)


def _point_rows(x: ArrayLike, dims: tuple[int, ...], name: str, what: str) -> NDArray[np.float64]:
    """x as a 2-D float64 array of rows of one of the widths dims: (n,k), a single point
    (k,), or OpenCV's (n,1,k); lists and float32 are converted."""
    a = np.asarray(x, dtype=np.float64)
    if a.ndim == 1:
        a = a.reshape(1, -1)
    elif a.ndim == 3 and a.shape[1] == 1:  # cv2's (n,1,2) point arrays
        a = a.reshape(a.shape[0], a.shape[2])
    if a.ndim != 2 or a.shape[1] not in dims:
        shapes = " or ".join(f"(n,{k})" for k in dims)
        raise InvalidArgumentError(f"{name}: {what} must be {shapes} (or (n,1,{dims[0]})), "
                                   f"got shape {np.shape(x)}", 1)
    return a


def points2(x: ArrayLike, name: str = "points") -> NDArray[np.float64]:
    """Image points (n,2) Euclidean or (n,3) homogeneous (also (n,1,2), cv2's shape) ->
    contiguous (n,3) float64."""
    return _homogeneous(_point_rows(x, (2, 3), name, "image points"), 2)


def points3(X: ArrayLike, name: str = "object points") -> NDArray[np.float64]:
    """Object points (n,3) Euclidean or (n,4) homogeneous (also (n,1,3)) -> contiguous (n,4)
    float64."""
    return _homogeneous(_point_rows(X, (3, 4), name, "object points"), 3)


def _homogeneous(a: NDArray[np.float64], k: int) -> NDArray[np.float64]:
    """The rows a of k Euclidean or k+1 homogeneous coordinates as a contiguous (n, k+1)
    array (a itself when it already is one); filled in place, a third of np.hstack's cost."""
    if a.shape[1] == k + 1:
        return np.ascontiguousarray(a)
    out = np.empty((a.shape[0], k + 1))
    out[:, :k] = a
    out[:, k] = 1.0
    return out


def rows(x: ArrayLike, width: int, name: str = "argument") -> NDArray[np.float64]:
    """An (n, width) contiguous float64 array (a single row is accepted as (width,))."""
    a = np.asarray(x, dtype=np.float64)
    if a.ndim == 1:
        a = a.reshape(1, -1)
    if a.ndim != 2 or a.shape[1] != width:
        raise InvalidArgumentError(f"{name} must be (n,{width}), got {a.shape}", 1)
    return np.ascontiguousarray(a)
