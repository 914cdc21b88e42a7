"""Batch orientation over dask.distributed: many images, pairs or triplets at once.

``import porient.batch`` (it needs the optional dependencies of ``pip install
porient[batch]``: dask and distributed). Each function takes a sequence of items and returns
one result per item, in the items' order: the estimator's result, or the exception it raised
(a failed item is reported in its place, never dropped). The items are cut into chunks, one
dask task per chunk; a task calls the C library on each of its items in a worker, with the
GIL released during each call (ctypes releases it), so a worker with several threads runs
several items at once too.

The robust estimators are deterministic: the same items with the same options (seed among
them) give bit-identical results to a serial loop ``[porient.ransac_fundamental(x1, x2,
**options) for x1, x2 in pairs]``, whatever the cluster and the chunking.

Without a client a LocalCluster of one single-threaded worker process per core is started
for the call and closed after it (a few seconds: pass a Client to reuse one). To use a
cluster elsewhere::

    from distributed import Client
    client = Client("tcp://scheduler:8786")
    results = porient.batch.fundamental(pairs, client=client, threshold=1.0, seed=1)

The workers must be able to ``import porient`` (the same version). docs/batch.md has the
cost of a task in memory.
"""

from __future__ import annotations

import math
import os
import pickle
from contextlib import contextmanager
from typing import Any, Callable, Iterator, Sequence, TypeVar, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

try:
    from distributed import Client, LocalCluster
except ImportError as e:  # pragma: no cover — the optional dependency is missing
    raise ImportError("porient.batch needs dask.distributed: pip install 'porient[batch]' "
                      "(or dask and distributed)") from e

from . import relative, robust
from ._doc import fill

__all__ = ["fundamental", "essential", "relative_orientation", "dlt", "trifocal", "map_items",
           "default_chunk"]

T = TypeVar("T")
Result = Union[T, BaseException]
"""One item's result: the estimator's return value, or the exception it raised."""

Model = tuple[NDArray[np.float64], dict[str, Any]]


def default_chunk(n_items: int, n_workers: int) -> int:
    """Items per task when the caller gives none: about four tasks per worker (so that a slow
    task does not leave the others idle at the end), at most 500 items (a task's memory,
    docs/batch.md), at least 1.

    Parameters
    ----------
    n_items : int
        Number of items.
    n_workers : int
        Number of worker threads of the cluster (≥ 1).

    Returns
    -------
    int
        The chunk size.
    """
    return max(1, min(500, math.ceil(n_items / (4 * max(1, n_workers)))))


def _run_chunk(func: Callable[..., Any], items: bytes, options: dict[str, Any]) -> bytes:
    """The task: func(*item, **options) for each item of the pickled chunk, its result or
    its exception, pickled. One pickle each way: dask's own serialisation of a list of
    (array, dict of arrays) results, frame by frame, cost as much as the estimation of a
    chunk of small pairs (measured: 200 pairs of 60 points, 0.9 s of work, 1.8 s end to
    end; pickled, 1.0 s)."""
    out: list[Any] = []
    for item in pickle.loads(items):
        try:
            out.append(func(*item, **options))
        except Exception as e:  # noqa: BLE001 — reported per item, in its place
            out.append(e)
    return pickle.dumps(out, protocol=pickle.HIGHEST_PROTOCOL)


@contextmanager
def _client(client: Client | None) -> Iterator[Client]:
    """The caller's client, or one of a LocalCluster started and closed here."""
    if client is not None:
        yield client
        return
    with LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as own:
        yield own


def _threads(client: Client) -> int:
    """The worker threads of the client's cluster (1 if it cannot tell)."""
    try:
        workers = client.scheduler_info()["workers"]
        return max(1, sum(int(w.get("nthreads", 1)) for w in workers.values()))
    except Exception:  # noqa: BLE001 — only the chunk size depends on it
        return 1


def map_items(func: Callable[..., T], items: Sequence[Sequence[Any]],
              client: Client | None = None, chunk: int | None = None,
              **options: Any) -> list[Result[T]]:
    """func(*item, **options) for every item on the cluster, in chunks: the results in the
    items' order, an item's exception in its place.

    Parameters
    ----------
    func : callable
        A function the workers can unpickle (a module-level function such as
        porient.ransac_fundamental: pickled by name).
    items : sequence of tuples
        The positional arguments of each call.
    client : distributed.Client, optional
        The cluster to run on; None: a LocalCluster for this call.
    chunk : int, optional
        Items per task; None: `default_chunk`.
    **options : keyword arguments
        Keyword arguments of every call.

    Returns
    -------
    list
        One entry per item: func's return value or the exception it raised. When a whole
        task fails (a worker lost, a result that cannot be unpickled) each of its items has
        that task's exception.

    Raises
    ------
    ValueError
        chunk < 1.
    """
    items = [tuple(it) for it in items]
    if chunk is not None and int(chunk) < 1:
        raise ValueError(f"chunk: must be ≥ 1, got {chunk}")
    if not items:
        return []
    with _client(client) as c:
        size = int(chunk) if chunk is not None else default_chunk(len(items), _threads(c))
        starts = range(0, len(items), size)
        futures = [c.submit(_run_chunk, func, pickle.dumps(items[s:s + size],
                                                           protocol=pickle.HIGHEST_PROTOCOL),
                            options, pure=False) for s in starts]
        results: list[Result[T]] = []
        for s, fut in zip(starts, futures):
            n = len(items[s:s + size])
            try:
                part = pickle.loads(fut.result())
            except Exception as e:  # noqa: BLE001 — the whole task failed: each item says so
                part = [e] * n
            results.extend(part)
        return results


def fundamental(pairs: Sequence[tuple[ArrayLike, ArrayLike]], client: Client | None = None,
                *, chunk: int | None = None, **ransac_options: Any) -> list[Result[Model]]:
    """Robust F of each pair: porient.ransac_fundamental(x1, x2, **ransac_options) per pair.

    Parameters
    ----------
    pairs : sequence of (x1, x2)
        The correspondences of each pair, (n, 2) / (n, 3) / (n, 1, 2) arrays in pixels.
    client : distributed.Client, optional
        The cluster; None: a LocalCluster for this call (one worker per core).
    chunk : int, optional
        Pairs per task; None: `default_chunk`.
    **ransac_options : keyword arguments
        The keyword options of porient.ransac_fundamental (threshold, seed, confidence,
        max_iterations, scoring, ...; not progress, which cannot reach a worker), the same
        for every pair.

    Returns
    -------
    list
        Per pair, in order: (F, info) as ransac_fundamental returns it (F with
        x1ᵀ F x2 = 0; info with its per-correspondence ``residuals``), or the exception it
        raised (porient.TooFewError for a pair of fewer than 7 points, ...).
    """
    return map_items(robust.ransac_fundamental, pairs, client, chunk, **ransac_options)


# the parameters of the two batches of calibrated pairs, essential and relative_orientation
# (the same words in both docstrings, _doc.fill)
_CALIBRATED_PAIRS = """
items : sequence of (x1, x2, K1, K2)
    Pixel correspondences and the two calibration matrices of each pair.
client : distributed.Client, optional
    The cluster; None: a LocalCluster for this call.
chunk : int, optional
    Pairs per task; None: `default_chunk`.
**ransac_options : keyword arguments
    The keyword options of porient.ransac_essential, the same for every pair.
"""


@fill(calibrated_pairs=_CALIBRATED_PAIRS)
def essential(items: Sequence[tuple[ArrayLike, ArrayLike, ArrayLike, ArrayLike]],
              client: Client | None = None, *, chunk: int | None = None,
              **ransac_options: Any) -> list[Result[Model]]:
    """Robust E of each calibrated pair: porient.ransac_essential(x1, x2, K1, K2, ...).

    Parameters
    ----------
    {calibrated_pairs}

    Returns
    -------
    list
        Per pair, in order: (E, info) or the exception raised.
    """
    return map_items(robust.ransac_essential, items, client, chunk, **ransac_options)


def _relative(x1: ArrayLike, x2: ArrayLike, K1: ArrayLike, K2: ArrayLike,
              **options: Any) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                       NDArray[np.float64], dict[str, Any]]:
    """Robust E, then (R, T) from its inliers in reduced coordinates (one task's item)."""
    E, info = robust.ransac_essential(x1, x2, K1, K2, **options)
    n1 = _reduced(x1, K1)[info["inliers"]]
    n2 = _reduced(x2, K2)[info["inliers"]]
    R, T = relative.relative_orientation(E, n1, n2)
    return E, R, T, info


def _reduced(x: ArrayLike, K: ArrayLike) -> NDArray[np.float64]:
    """n = K⁻¹ x of pixel points (n,2)/(n,3)/(n,1,2), homogeneous (n,3)."""
    from ._lib import matrix, points2
    return np.linalg.solve(matrix(K, (3, 3), "K").reshape(3, 3), points2(x, "x").T).T


@fill(calibrated_pairs=_CALIBRATED_PAIRS)
def relative_orientation(items: Sequence[tuple[ArrayLike, ArrayLike, ArrayLike, ArrayLike]],
                         client: Client | None = None, *, chunk: int | None = None,
                         **ransac_options: Any) -> list[Result[tuple[Any, ...]]]:
    """Robust relative orientation of each calibrated pair: ransac_essential, then
    porient.relative_orientation on its inliers.

    Parameters
    ----------
    {calibrated_pairs}

    Returns
    -------
    list
        Per pair, in order: (E, R, T, info) with P2 = R [I | −T], T unit (camera 2's centre
        in camera 1's frame), or the exception raised (porient.CheiralityError, ...).
    """
    return map_items(_relative, items, client, chunk, **ransac_options)


def dlt(items: Sequence[tuple[ArrayLike, ArrayLike]], client: Client | None = None, *,
        chunk: int | None = None, **ransac_options: Any) -> list[Result[Model]]:
    """Robust resection (DLT) of each image: porient.ransac_dlt(x, X, **ransac_options).

    Parameters
    ----------
    items : sequence of (x, X)
        Image points (n, 2) / (n, 3) in pixels and object points (n, 3) / (n, 4) of each
        image.
    client : distributed.Client, optional
        The cluster; None: a LocalCluster for this call.
    chunk : int, optional
        Images per task; None: `default_chunk`.
    **ransac_options : keyword arguments
        The keyword options of porient.ransac_dlt, the same for every image.

    Returns
    -------
    list
        Per image, in order: (P, info) or the exception raised.
    """
    return map_items(robust.ransac_dlt, items, client, chunk, **ransac_options)


def trifocal(triplets: Sequence[tuple[ArrayLike, ArrayLike, ArrayLike]],
             client: Client | None = None, *, chunk: int | None = None,
             **ransac_options: Any) -> list[Result[Model]]:
    """Robust trifocal tensor of each triplet: porient.ransac_trifocal(x1, x2, x3, ...).

    Parameters
    ----------
    triplets : sequence of (x1, x2, x3)
        Corresponding points (n, 2) / (n, 3) of the three images, pixels.
    client : distributed.Client, optional
        The cluster; None: a LocalCluster for this call.
    chunk : int, optional
        Triplets per task; None: `default_chunk`.
    **ransac_options : keyword arguments
        The keyword options of porient.ransac_trifocal, the same for every triplet.

    Returns
    -------
    list
        Per triplet, in order: (T, info), T (3, 3, 3), or the exception raised.
    """
    return map_items(robust.ransac_trifocal, triplets, client, chunk, **ransac_options)
