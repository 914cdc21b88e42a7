"""The argument checks the uncertainty modules share (uncertainty.py: one and two images;
uncertain3.py: the tests of relations and the three-image precision): a covariance matrix
or None, one point per argument, the same count in corresponding arrays, the weights of a
weighted estimate. One copy, so that both modules name a bad argument alike; the messages
are the ones the modules gave."""

from __future__ import annotations

from numpy.typing import ArrayLike, NDArray

import numpy as np

from ._lib import InvalidArgumentError, matrix, points2


def _listed(names: tuple[str, ...]) -> str:
    """'x1 and x2' for two names, 'x1, x2, x3' for more (the modules' wording)."""
    return " and ".join(names) if len(names) == 2 else ", ".join(names)


def square_cov(c: ArrayLike | None, n: int, name: str) -> NDArray[np.float64] | None:
    """None (certain) or the n×n covariance c as a contiguous flat copy
    (InvalidArgumentError naming it if it has another shape)."""
    return None if c is None else matrix(c, (n, n), name)


def one_point(*named: tuple[str, ArrayLike]) -> tuple[NDArray[np.float64], ...]:
    """Each image point (shape (2,), (3,), (1, 2), …) as a homogeneous 3-vector;
    InvalidArgumentError "x1 must be one point" or "x1 and x2 must be one point each"."""
    pts = tuple(points2(x, name).reshape(-1) for name, x in named)
    if any(p.size != 3 for p in pts):
        names = tuple(name for name, _ in named)
        each = " each" if len(names) > 1 else ""
        raise InvalidArgumentError(f"{_listed(names)} must be one point{each}", 1)
    return pts


def same_count(noun: str, *named: tuple[str, NDArray[np.float64]]) -> int:
    """The common number of rows of the named arrays; InvalidArgumentError "x1 and x2 must
    have the same number of rows" (noun "rows") if they differ."""
    n = named[0][1].shape[0]
    if any(a.shape[0] != n for _, a in named):
        names = tuple(name for name, _ in named)
        raise InvalidArgumentError(f"{_listed(names)} must have the same number of {noun}", 1)
    return int(n)


def weight_vector(w: ArrayLike, n: int, per: str) -> NDArray[np.float64]:
    """The weights w of a weighted estimate as a contiguous flat copy; ValueError "w must
    have one weight per point" (per "point") unless there are n."""
    ww = np.ascontiguousarray(np.asarray(w, dtype=np.float64).reshape(-1))
    if ww.shape[0] != n:
        raise ValueError(f"w must have one weight per {per}")
    return ww
