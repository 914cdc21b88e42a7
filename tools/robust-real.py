#!/usr/bin/env python3
"""Issue 12 §4 on real matches: po_ransac_fundamental against OpenCV's USAC_MAGSAC on the
Middlebury motorcycle pair of scikit-image (SIFT matches by OpenCV), each of the raw and
the ratio-tested matches thinned to 90% outliers by seeds 0..N−1 (motorcycle_case of
tests/python/test_robust_outliers.py). Prints per thinning the true-match Sampson RMS of
both and their ratio (porient / USAC_MAGSAC: the test asks ≤ 1.05), then the worst ratio,
the count beyond 1.05 and the summed times of both in the same run (the best of --repeat
runs each, one OpenCV thread; pin it: OPENBLAS_NUM_THREADS=1 taskset -c 0).

usage: PYTHONPATH=bindings/python tools/robust-real.py [--seeds 30] [--repeat 3]
       [--outliers 0.9] [--ratio 1.0 --ratio 0.8]

About 60 s for the 60 thinnings on one core: not in the default test suite (the failing
thinnings of the past are parametrised cases of test_fundamental_real_matches_90_percent).
"""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests",
                                "python"))
import cv2  # noqa: E402

import porient  # noqa: E402
import test_robust_outliers as tro  # noqa: E402


def best_time(f, repeat):
    """f's result and its fastest wall time over `repeat` calls"""
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return out, best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--outliers", type=float, default=0.9)
    ap.add_argument("--ratio", type=float, action="append")
    a = ap.parse_args()
    cv2.setNumThreads(1)
    mot = tro.motorcycle_matches()
    worst, beyond, t_po, t_cv, rows = 0.0, 0, 0.0, 0.0, 0
    print("ratio_max seed   n  true  porient  magsac   ratio  stop        iters")
    for ratio_max in a.ratio or [1.0, 0.8]:
        for seed in range(a.seeds):
            x1, x2, true = tro.motorcycle_case(mot, ratio_max, a.outliers, seed)
            (F, info), tp = best_time(
                lambda: porient.ransac_fundamental(x1, x2, threshold=1.0), a.repeat)
            Fcv, tc = best_time(lambda: tro.magsac(x1, x2), a.repeat)
            e = tro.rms(F, x1[true], x2[true])
            ecv = tro.rms(Fcv, x1[true], x2[true])
            r = e / ecv
            worst = max(worst, r)
            beyond += r > 1.05
            t_po += tp
            t_cv += tc
            rows += 1
            print(f"{ratio_max:9.1f} {seed:4d} {len(x1):4d} {int(true.sum()):5d} {e:8.4f} "
                  f"{ecv:7.4f} {r:7.3f}{' *' if r > 1.05 else '  '} "
                  f"{info['stop_reason']:11s} {info['iterations']:6d}", flush=True)
    print(f"worst ratio {worst:.3f}; {beyond} of {rows} beyond 1.05")
    print(f"time porient {t_po:.3f} s, USAC_MAGSAC {t_cv:.3f} s, ratio {t_po / t_cv:.3f}")


if __name__ == "__main__":
    main()
