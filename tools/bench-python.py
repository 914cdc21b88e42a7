#!/usr/bin/env python3
"""The Python binding's cost per call against cv2's, the speed-up of threads (every ctypes
call releases the GIL), and porient.batch on one and two dask workers.

    OPENBLAS_NUM_THREADS=1 taskset -c 0 .venv/bin/python tools/bench-python.py overhead
    OPENBLAS_NUM_THREADS=1 .venv/bin/python tools/bench-python.py threads   # 2 cores
    OPENBLAS_NUM_THREADS=1 .venv/bin/python tools/bench-python.py batch     # 2 cores

overhead: for each small function, porient's and its cv2 peer's time per call on the same
data, measured in the same run, interleaved (a pass of each in turn, the best of several
passes), and their ratio. The machine is shared: read the ratios, not the times. A ratio near
1 on the small calls means the binding adds no more per call than cv2's own wrapper (the C
work is a fraction of a µs); the issue's bound is 2.

threads: the robust fundamental of many pairs by 1 and by 2 threads (the same work split in
two), wall-clock ratio; without the GIL released in the C call the ratio would stay ≈ 1.

batch: porient.batch.fundamental over a LocalCluster of 1 and of 2 single-threaded worker
processes, the same pairs; wall-clock ratio (the cluster start is not timed).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import sys
import threading
import time
import timeit
from typing import Any, Callable

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bindings" / "python"))

import porient  # noqa: E402


def scene(n: int, seed: int = 1) -> dict[str, Any]:
    """Two cameras looking at n random points, with their projections (pixels)."""
    rng = np.random.default_rng(seed)
    K = np.array([[800.0, 0, 320], [0, 800.0, 240], [0, 0, 1]])
    r = np.array([0.05, -0.1, 0.02])
    R = porient.rotation_from_axis_angle(r)
    X0 = np.array([1.0, 0.1, -0.2])
    P1 = porient.compose_krx(K, np.eye(3), np.zeros(3))
    P2 = porient.compose_krx(K, R, X0)
    X = rng.uniform(-1, 1, (n, 3)) + [0, 0, 6]
    x1 = porient.project_points(P1, X)
    x2 = porient.project_points(P2, X)
    x1 = x1[:, :2] / x1[:, 2:]
    x2 = x2[:, :2] / x2[:, 2:]
    return dict(K=K, r=r, R=R, X0=X0, P1=P1, P2=P2, X=X, x1=x1, x2=x2,
                F=porient.fundamental_from_projections(P1, P2))


def per_call(f: Callable[[], Any], number: int, repeat: int) -> float:
    """The best of repeat passes of number calls, µs per call."""
    return min(timeit.repeat(f, number=number, repeat=repeat)) / number * 1e6


def overhead(number: int, repeat: int) -> None:
    import cv2

    s = scene(10)
    s8 = scene(8, 2)
    s7 = scene(7, 3)
    K, R, r, P2, X, x1, x2 = s["K"], s["R"], s["r"], s["P2"], s["X"], s["x1"], s["x2"]
    tvec = -R @ s["X0"]
    F_cv = s["F"].T.copy()
    x1f, x2f = x1.astype(np.float32), x2.astype(np.float32)
    x18, x28 = s8["x1"], s8["x2"]
    x17, x27 = s7["x1"], s7["x2"]
    x1h = np.hstack([x1, np.ones((10, 1))])
    x2h = np.hstack([x2, np.ones((10, 1))])
    cases: list[tuple[str, Callable[[], Any], str, Callable[[], Any]]] = [
        ("rotation_from_axis_angle(r)", lambda: porient.rotation_from_axis_angle(r),
         "Rodrigues(r)", lambda: cv2.Rodrigues(r)),
        ("rotation_to_axis_angle(R)", lambda: porient.rotation_to_axis_angle(R),
         "Rodrigues(R)", lambda: cv2.Rodrigues(R)),
        ("project_points(P, X), n=10", lambda: porient.project_points(P2, X),
         "projectPoints(X, r, t, K, None)", lambda: cv2.projectPoints(X, r, tvec, K, None)),
        ("epipolar_line2(F, x1), n=10", lambda: porient.epipolar_line2(s["F"], x1),
         "computeCorrespondEpilines(x1, 1, F)",
         lambda: cv2.computeCorrespondEpilines(x1f, 1, F_cv)),
        ("sampson_distance(F, x1, x2), n=10",
         lambda: porient.sampson_distance(s["F"], x1, x2),
         "10 × sampsonDistance(x1, x2, F)",  # cv2's takes one point
         lambda: [cv2.sampsonDistance(a, b, F_cv) for a, b in zip(x1h, x2h)]),
        ("decompose_krx(P)", lambda: porient.decompose_krx(P2),
         "decomposeProjectionMatrix(P)", lambda: cv2.decomposeProjectionMatrix(P2)),
        ("fundamental_8pt(x1, x2), n=8", lambda: porient.fundamental_8pt(x18, x28),
         "findFundamentalMat(FM_8POINT)",
         lambda: cv2.findFundamentalMat(x18, x28, cv2.FM_8POINT)),
        ("fundamental_7pt(x1, x2)", lambda: porient.fundamental_7pt(x17, x27),
         "findFundamentalMat(FM_7POINT)",
         lambda: cv2.findFundamentalMat(x17, x27, cv2.FM_7POINT)),
        ("triangulate(P1, P2, x1, x2), n=10",
         lambda: porient.triangulate_points(s["P1"], P2, x1, x2),
         "triangulatePoints(P1, P2, x1ᵀ, x2ᵀ)",
         lambda: cv2.triangulatePoints(s["P1"], P2, x1.T, x2.T)),
    ]
    print(f"{'porient':38s} {'µs':>7s}   {'cv2':38s} {'µs':>7s}   ratio")
    for name, f, peer, g in cases:
        f(), g()  # warm
        tf, tg = [], []
        for _ in range(repeat):  # interleaved: a pass of each, the best of each
            tf.append(per_call(f, number, 1))
            tg.append(per_call(g, number, 1))
        a, b = min(tf), min(tg)
        print(f"{name:38s} {a:7.2f}   {peer:38s} {b:7.2f}   {a / b:5.2f}")


def pairs_block(count: int, n: int = 60, outliers: float = 0.3, seed: int = 7
                ) -> list[tuple[np.ndarray, np.ndarray]]:
    """count pairs of n noisy correspondences, a fraction of them gross outliers."""
    rng = np.random.default_rng(seed)
    base = scene(n, seed)
    out = []
    for _ in range(count):
        x1 = base["x1"] + rng.normal(0, 0.5, (n, 2))
        x2 = base["x2"] + rng.normal(0, 0.5, (n, 2))
        bad = rng.random(n) < outliers
        x2[bad] = rng.uniform(0, 640, (int(bad.sum()), 2))
        out.append((x1, x2))
    return out


def _work(part: list[tuple[np.ndarray, np.ndarray]]) -> None:
    for a, b in part:
        porient.ransac_fundamental(a, b, threshold=1.0, seed=1)


def _spin(part: list[tuple[np.ndarray, np.ndarray]]) -> None:
    """Pure Python work of about the same length (holds the GIL throughout): the control."""
    s = 0
    for _ in part:
        for i in range(30000):
            s += i


def gil_released() -> None:
    """Whether a Python thread runs while another is inside a library call: a second thread
    makes 6 po_fundamental_8pt calls (10⁶ points each) while the main thread spins and
    records its longest stall (the longest time between two loop iterations). With the GIL
    held during a call (the control: the same C function through ctypes.PyDLL) the spinning
    thread stalls for at least a whole call; with the GIL released (ctypes.CDLL, as the
    binding calls it) only as long as the OS preempts it (short on an idle machine, up to
    tens of ms on a loaded one)."""
    import ctypes

    from porient._lib import c_double_p, lib
    rng = np.random.default_rng(0)
    n = 1_000_000
    a = np.c_[rng.uniform(0, 500, (n, 2)), np.ones(n)]
    b = np.c_[rng.uniform(0, 500, (n, 2)), np.ones(n)]
    F = np.empty(9)
    pa, pb, pF = (v.ctypes.data_as(c_double_p) for v in (a, b, F))
    stalls, call = {}, 0.0
    for dll in (ctypes.CDLL, ctypes.PyDLL):
        f = dll(lib._name)["po_fundamental_8pt"]
        f.restype, f.argtypes = ctypes.c_int, [ctypes.c_size_t, c_double_p, c_double_p,
                                               c_double_p]
        t0 = time.perf_counter()
        f(n, pa, pb, pF)
        call = time.perf_counter() - t0
        th = threading.Thread(target=lambda: [f(n, pa, pb, pF) for _ in range(6)])
        th.start()
        last, gap = time.perf_counter(), 0.0
        while th.is_alive():
            now = time.perf_counter()
            gap, last = max(gap, now - last), now
        th.join()
        stalls[dll.__name__] = gap
    print(f"GIL: longest stall of a spinning Python thread while another made 6 "
          f"po_fundamental_8pt calls of {call * 1e3:.0f} ms: {stalls['CDLL'] * 1e3:.0f} ms "
          f"through ctypes.CDLL (the binding: GIL released), {stalls['PyDLL'] * 1e3:.0f} ms "
          f"through ctypes.PyDLL (the control: GIL held) (load {os.getloadavg()[0]:.1f})")


def threads(count: int, rounds: int = 3) -> None:
    """1 thread, 2 threads, 2 processes on the same split of the same pairs, interleaved,
    the best of rounds each: 2 processes show what the machine gives two workers at the
    moment (on a loaded machine less than 2), 2 threads what the released GIL gives, the
    pure-Python control what a held GIL gives (≤ 1)."""
    import multiprocessing as mp

    pairs = pairs_block(count)

    def run(f: Callable[[Any], None], k: int, procs: bool) -> float:
        parts = [pairs[i::k] for i in range(k)]
        kind: Any = mp.get_context("fork").Process if procs else threading.Thread
        ts = [kind(target=f, args=(p,)) for p in parts]
        t0 = time.perf_counter()
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        return time.perf_counter() - t0

    gil_released()
    _work(pairs[:5])
    for f, what in ((_work, "robust fundamental"), (_spin, "pure-Python control")):
        t1 = t2 = p2 = float("inf")
        for _ in range(rounds):
            t1 = min(t1, run(f, 1, False))
            t2 = min(t2, run(f, 2, False))
            p2 = min(p2, run(f, 2, True))
        print(f"{what} of {count} pairs (n=60, 30% outliers): 1 thread {t1:.3f} s; "
              f"2 threads {t2:.3f} s, speed-up {t1 / t2:.2f}×; 2 processes {p2:.3f} s, "
              f"speed-up {t1 / p2:.2f}× (load {os.getloadavg()[0]:.1f})")


def batch(count: int, chunk: int) -> None:
    from distributed import Client, LocalCluster

    import porient.batch as pb

    pairs = pairs_block(count)
    times = {}
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            pb.fundamental(pairs[:20], client=client, chunk=10)  # warm the workers
            best = float("inf")
            for _ in range(2):
                t0 = time.perf_counter()
                res = pb.fundamental(pairs, client=client, chunk=chunk, threshold=1.0, seed=1)
                best = min(best, time.perf_counter() - t0)
            assert len(res) == count
            times[workers] = best
    print(f"batch.fundamental of {count} pairs (n=60, 30% outliers, chunks of {chunk}): "
          f"1 worker {times[1]:.3f} s, 2 workers {times[2]:.3f} s, speed-up "
          f"{times[1] / times[2]:.2f}× (load {os.getloadavg()[0]:.1f})")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("what", nargs="*", default=["overhead"],
                    choices=["overhead", "threads", "batch"])
    # short passes, many of them: on a shared core a pass is often preempted, the best of
    # many short ones is a clean one (long passes biased the ratio against the slower side)
    ap.add_argument("--number", type=int, default=200, help="calls per pass (overhead)")
    ap.add_argument("--repeat", type=int, default=60, help="passes (overhead)")
    ap.add_argument("--pairs", type=int, default=2000, help="pairs (threads, batch)")
    ap.add_argument("--chunk", type=int, default=100, help="pairs per task (batch)")
    a = ap.parse_args()
    for w in a.what:
        if w == "overhead":
            overhead(a.number, a.repeat)
        elif w == "threads":
            threads(a.pairs)
        else:
            batch(a.pairs, a.chunk)


if __name__ == "__main__":
    main()
