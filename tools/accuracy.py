#!/usr/bin/env python3
"""The accuracy of the trifocal estimates against the Cramér–Rao bound (docs/accuracy.md).

For the linear (po_trifocal_linear) and algebraic (po_trifocal_algebraic) direct estimates
and the maximum-likelihood one (po_trifocal_optimal): the RMS error of the unit tensor, in
the Hartley-conditioned coordinates of the true points (the pixel tensor's entries differ
by orders of magnitude), over noise 0.1–2 px, in a well and a badly conditioned scene; the
bound is √trace of the ML covariance (po_trifocal_optimal_covariance) at the exact data.
Writes docs/accuracy.md's table to stdout and the plot to docs/accuracy.png.

usage: PYTHONPATH=bindings/python .venv/bin/python tools/accuracy.py [TRIALS]
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np

import porient

ROOT = pathlib.Path(__file__).resolve().parent.parent
NOISE = [0.1, 0.25, 0.5, 1.0, 2.0]


def scene(rng: np.random.Generator, n: int, base: float) -> tuple[list[np.ndarray], np.ndarray]:
    """Three cameras (c = 800 px) at spread `base` looking at n points around (0, 0, 10)."""
    Ps = []
    for _ in range(3):
        c = rng.uniform(-base, base, 3)
        z = np.array([0.0, 0, 10]) + rng.uniform(-0.5, 0.5, 3) - c
        z /= np.linalg.norm(z)
        x = np.cross([0.0, 1, 0], z)
        x /= np.linalg.norm(x)
        R = np.vstack([x, np.cross(z, x), z])
        K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
        Ps.append(K @ R @ np.hstack([np.eye(3), -c.reshape(3, 1)]))
    X = np.hstack([rng.uniform(-3, 3, (n, 2)), rng.uniform(8, 12, (n, 1)), np.ones((n, 1))])
    return Ps, X


def project(P: np.ndarray, X: np.ndarray) -> np.ndarray:
    y = (P @ X.T).T
    return y[:, :2] / y[:, 2:]


def conditioning_map(xs: list[np.ndarray]) -> np.ndarray:
    """27×27 M with T̃ = M T in the Hartley-conditioned coordinates of the points xs."""
    A = []
    for x in xs:
        c = x.mean(axis=0)
        s = np.sqrt(2.0 / np.mean(np.sum((x - c) ** 2, axis=1)))
        A.append(np.array([[s, 0, -s * c[0]], [0, s, -s * c[1]], [0, 0, 1.0]]))
    A1i = np.linalg.inv(A[0])
    return np.einsum("ai,jb,kc->ijkabc", A1i, A[1], A[2]).reshape(27, 27)


def unit(T: np.ndarray, ref: np.ndarray) -> np.ndarray:
    t = T.reshape(-1) / np.linalg.norm(T)
    return t if t @ ref >= 0 else -t


def run(n: int, base: float, seed: int, trials: int) -> dict[str, list[float]]:
    rng = np.random.default_rng(seed)
    Ps, X = scene(rng, n, base)
    xs = [project(P, X) for P in Ps]
    M = conditioning_map(xs)
    Tt = porient.trifocal_from_projections(*Ps)
    tc_true = M @ Tt.reshape(-1)
    tc_true /= np.linalg.norm(tc_true)
    _, P2, P3, _ = porient.trifocal_optimal(*xs)
    out: dict[str, list[float]] = {"linear": [], "algebraic": [], "optimal": [], "bound": [],
                                   "failed": []}
    for sigma in NOISE:
        cov, _ = porient.trifocal_optimal_covariance(*xs, P2, P3, sigma=sigma)
        # the bound in the conditioned unit tensor: J = (I − t tᵀ) M / ‖M T‖ at the truth
        Tu = unit(Tt, Tt.reshape(-1))
        mt = M @ Tu
        J = (np.eye(27) - np.outer(tc_true, tc_true)) @ M / np.linalg.norm(mt)
        out["bound"].append(float(np.sqrt(np.trace(J @ cov @ J.T))))
        err: dict[str, list[float]] = {"linear": [], "algebraic": [], "optimal": []}
        failed = 0
        for _ in range(trials):
            noisy = [x + sigma * rng.standard_normal(x.shape) for x in xs]
            try:
                est = {"linear": porient.trifocal_linear(*noisy),
                       "algebraic": porient.trifocal_algebraic(*noisy),
                       "optimal": porient.trifocal_optimal(*noisy)[0]}
            except porient.Error:
                failed += 1
                continue
            for k, T in est.items():
                tc = M @ T.reshape(-1)
                tc /= np.linalg.norm(tc)
                if tc @ tc_true < 0:
                    tc = -tc
                err[k].append(float(np.sum((tc - tc_true) ** 2)))
        for k in err:
            out[k].append(float(np.sqrt(np.mean(err[k]))))
        out["failed"].append(failed)
    return out


def main() -> None:
    trials = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    cases = {"well conditioned (30 points, base ±2 at distance 10)": (30, 2.0, 1),
             "badly conditioned (9 points, base ±0.8)": (9, 0.8, 2)}
    results = {name: run(*args, trials) for name, args in cases.items()}
    print(f"RMS error of the unit tensor (conditioned coordinates), {trials} trials a noise "
          "level\n")
    for name, r in results.items():
        print(f"**{name}**\n")
        print("| σ (px) | linear | algebraic | optimal (ML) | Cramér–Rao bound | ML / bound |"
              " failed |")
        print("|---|---|---|---|---|---|---|")
        for i, s in enumerate(NOISE):
            print(f"| {s:g} | {r['linear'][i]:.3e} | {r['algebraic'][i]:.3e} | "
                  f"{r['optimal'][i]:.3e} | {r['bound'][i]:.3e} | "
                  f"{r['optimal'][i] / r['bound'][i]:.2f} | {r['failed'][i]} |")
        print()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, (name, r) in zip(axes, results.items()):
        for k, style in (("linear", "o-"), ("algebraic", "s-"), ("optimal", "^-"),
                         ("bound", "k--")):
            label = "Cramér–Rao bound" if k == "bound" else k
            ax.loglog(NOISE, r[k], style, label=label)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("image noise σ (px)")
        ax.set_ylabel("RMS error of the unit tensor (conditioned)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "accuracy.png", dpi=110)


if __name__ == "__main__":
    main()
