#!/usr/bin/env python3
"""The accuracy of the trifocal estimates against the Cramér–Rao bound (docs/accuracy.md).

For the linear (po_trifocal_linear) and algebraic (po_trifocal_algebraic) direct estimates
and the maximum-likelihood one (po_trifocal_optimal): the RMS error of the unit tensor, in
the Hartley-conditioned coordinates of the true points (the pixel tensor's entries differ
by orders of magnitude), over noise 0.1–2 px, in a well and a badly conditioned scene; the
bound is √trace of the ML covariance (po_trifocal_optimal_covariance) at the exact data.
Writes docs/accuracy.md's table to stdout and the plot to docs/accuracy.png.

The same for the DLT (po_dlt against the maximum-likelihood resection po_refine_projection,
the bound po_refine_projection_covariance at the exact data) and the 8-point F
(po_fundamental_8pt against the Gold Standard, Hartley & Zisserman Algorithm 11.3: the
reprojection error of both images minimised over P2 and the points with P1 = [I | 0], here
with scipy's least_squares, the bound the inverse of its normal equations at the truth), the
unit P and F in the Hartley-conditioned coordinates of the true points; the plot to
docs/accuracy-dlt-f.png.

usage: PYTHONPATH=bindings/python .venv/bin/python tools/accuracy.py [TRIALS] [PART]
       PART: trifocal, dlt-f or all (default)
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


# ---- the DLT and the 8-point F ----

def cond2(x: np.ndarray) -> np.ndarray:
    """Hartley's A (3×3) with x̃ = A x for Euclidean points x (n×2)."""
    c = x.mean(axis=0)
    s = np.sqrt(2.0 / np.mean(np.sum((x - c) ** 2, axis=1)))
    return np.array([[s, 0, -s * c[0]], [0, s, -s * c[1]], [0, 0, 1.0]])


def cond3(X: np.ndarray) -> np.ndarray:
    """The same for object points (n×3): B (4×4) with X̃ = B X."""
    c = X.mean(axis=0)
    s = np.sqrt(3.0 / np.mean(np.sum((X - c) ** 2, axis=1)))
    B = np.eye(4) * s
    B[:3, 3] = -s * c
    B[3, 3] = 1.0
    return B


def unit_err(q: np.ndarray, M: np.ndarray, qc: np.ndarray) -> float:
    """‖unit(M q) − qc‖² with the sign of qc."""
    v = M @ q.reshape(-1)
    v /= np.linalg.norm(v)
    if v @ qc < 0:
        v = -v
    return float(np.sum((v - qc) ** 2))


def bound(M: np.ndarray, q: np.ndarray, cov: np.ndarray) -> float:
    """√trace of cov (of the unit q) mapped to unit(M q): J = (I − t tᵀ) M / ‖M q‖."""
    mq = M @ q
    tc = mq / np.linalg.norm(mq)
    J = (np.eye(len(q)) - np.outer(tc, tc)) @ M / np.linalg.norm(mq)
    return float(np.sqrt(np.trace(J @ cov @ J.T)))


def look_at(c: np.ndarray, target: np.ndarray) -> np.ndarray:
    z = target - c
    z = z / np.linalg.norm(z)
    x = np.cross([0.0, 1, 0], z)
    x /= np.linalg.norm(x)
    return np.vstack([x, np.cross(z, x), z])


K800 = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])


def run_dlt(n: int, half: float, seed: int, trials: int,
            depth: float = 0.0) -> dict[str, list[float]]:
    """A camera 10 units from a cube of side 2·half (depth > 0: a box reaching from 10 −
    depth to 10 + depth along the view, its width growing with the distance, so that the
    points fill the same part of the image): DLT, ML and the bound."""
    rng = np.random.default_rng(seed)
    c = np.array([0.5, -0.3, -10.0])
    P = K800 @ look_at(c, np.zeros(3)) @ np.hstack([np.eye(3), -c.reshape(3, 1)])
    P /= np.linalg.norm(P)
    X = rng.uniform(-half, half, (n, 3))
    if depth > 0.0:
        z = rng.uniform(-depth, depth, n)
        X = np.column_stack([X[:, :2] * (10.0 + z)[:, None] / 10.0, z])
    Xh = np.hstack([X, np.ones((n, 1))])
    x = project(P, Xh)
    M = np.kron(cond2(x), np.linalg.inv(cond3(X)).T)  # vec(A P B⁻¹) = (A ⊗ B⁻ᵀ) vec P
    pc = M @ P.reshape(-1)
    pc /= np.linalg.norm(pc)
    out: dict[str, list[float]] = {"direct": [], "ML": [], "bound": [], "failed": []}
    cov1, _ = porient.refine_projection_covariance(x, Xh, P, sigma=1.0)
    for sigma in NOISE:
        out["bound"].append(sigma * bound(M, P.reshape(-1), cov1))
        err: dict[str, list[float]] = {"direct": [], "ML": []}
        failed = 0
        for _ in range(trials):
            xn = x + sigma * rng.standard_normal(x.shape)
            try:
                Pd = porient.dlt(xn, Xh)
                Pm = porient.refine_projection(xn, Xh, Pd)
            except porient.Error:
                failed += 1
                continue
            err["direct"].append(unit_err(Pd, M, pc))
            err["ML"].append(unit_err(Pm, M, pc))
        for k in err:
            out[k].append(float(np.sqrt(np.mean(err[k]))))
        out["failed"].append(failed)
    return out


def _gs_residuals(theta: np.ndarray, x1: np.ndarray, x2: np.ndarray) -> np.ndarray:
    """Reprojection residuals of P1 = [I | 0], P2 = theta[:12] and X_i = (a, b, 1, ρ)."""
    n = x1.shape[0]
    Q = theta[:12].reshape(3, 4)
    p = theta[12:].reshape(n, 3)
    Xh = np.column_stack([p[:, 0], p[:, 1], np.ones(n), p[:, 2]])
    y = Xh @ Q.T
    return np.concatenate([(p[:, :2] - x1).ravel(), (y[:, :2] / y[:, 2:] - x2).ravel()])


def _gs_jacobian(theta: np.ndarray, x1: np.ndarray, x2: np.ndarray) -> np.ndarray:
    """The analytic Jacobian of _gs_residuals (dense, 4n × (12 + 3n))."""
    n = x1.shape[0]
    Q = theta[:12].reshape(3, 4)
    p = theta[12:].reshape(n, 3)
    Xh = np.column_stack([p[:, 0], p[:, 1], np.ones(n), p[:, 2]])
    y = Xh @ Q.T
    pi = y[:, :2] / y[:, 2:]
    J = np.zeros((4 * n, 12 + 3 * n))
    idx = np.arange(n)
    J[2 * idx, 12 + 3 * idx] = 1.0
    J[2 * idx + 1, 12 + 3 * idx + 1] = 1.0
    for i in range(2):  # ∂π_i/∂y = (e_i − π_i e_3) / y3
        D = np.zeros((n, 3))
        D[:, i] = 1.0 / y[:, 2]
        D[:, 2] = -pi[:, i] / y[:, 2]
        rows = 2 * n + 2 * idx + i
        J[rows, :12] = (D[:, :, None] * Xh[:, None, :]).reshape(n, 12)
        G = D @ Q[:, [0, 1, 3]]
        for q in range(3):
            J[rows, 12 + 3 * idx + q] = G[:, q]
    return J


def gold_standard(x1: np.ndarray, x2: np.ndarray, F0: np.ndarray) -> np.ndarray:
    """The ML F (H&Z Algorithm 11.3) from the start F0: cameras of F0, triangulated points,
    the reprojection error of both images minimised over P2 and the points (Levenberg–
    Marquardt, MINPACK)."""
    from scipy.optimize import least_squares
    P1, P2 = porient.cameras_from_fundamental(F0)
    X, _ = porient.triangulate_points(P1, P2, x1, x2)
    p0 = X[:, [0, 1, 3]] / X[:, 2:3]
    theta0 = np.concatenate([P2.reshape(-1) / np.linalg.norm(P2), p0.ravel()])
    r = least_squares(_gs_residuals, theta0, jac=_gs_jacobian, args=(x1, x2), method="lm",
                      xtol=1e-10, ftol=1e-10)
    return porient.fundamental_from_projections(P1, r.x[:12].reshape(3, 4))


def f_bound(x1: np.ndarray, x2: np.ndarray, Q: np.ndarray, p: np.ndarray,
            M: np.ndarray, fc: np.ndarray) -> float:
    """√trace of the ML covariance of the conditioned unit F at the truth (σ = 1): the
    normal equations of the Gold Standard's reprojection error (P1 = [I | 0]), inverted up to
    the gauge (any g-inverse: F is gauge-invariant), propagated to F by central differences."""
    theta = np.concatenate([Q.reshape(-1), p.ravel()])
    m = theta.size
    Jf = np.zeros((9, m))
    P1 = np.hstack([np.eye(3), np.zeros((3, 1))])

    def fvec(th: np.ndarray) -> np.ndarray:
        F = porient.fundamental_from_projections(P1, th[:12].reshape(3, 4))
        v = M @ F.reshape(-1)
        v /= np.linalg.norm(v)
        return v if v @ fc >= 0 else -v

    J = _gs_jacobian(theta, x1, x2)
    for j in range(12):
        h = 1e-6 * max(abs(theta[j]), 1e-3)
        tp, tm = theta.copy(), theta.copy()
        tp[j] += h
        tm[j] -= h
        Jf[:, j] = (fvec(tp) - fvec(tm)) / (2 * h)
    N = J.T @ J
    d = 1.0 / np.sqrt(np.diag(N))
    Ninv = d[:, None] * np.linalg.pinv(d[:, None] * N * d[None, :], rcond=1e-10) * d[None, :]
    return float(np.sqrt(np.trace(Jf @ Ninv @ Jf.T)))


def run_f(n: int, base: tuple[float, float, float], seed: int,
          trials: int) -> dict[str, list[float]]:
    """Camera 1 K[I|0], camera 2 at `base` slightly rotated, points in [−2, 2]² × [6, 12]."""
    rng = np.random.default_rng(seed)
    b = np.array(base)
    a = np.array([0.05, -0.1, 0.08])  # a small rotation (Rodrigues)
    th = np.linalg.norm(a)
    S = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]]) / th
    R = np.eye(3) + np.sin(th) * S + (1 - np.cos(th)) * S @ S
    P1 = K800 @ np.hstack([np.eye(3), np.zeros((3, 1))])
    P2 = K800 @ R @ np.hstack([np.eye(3), -b.reshape(3, 1)])
    X = np.column_stack([rng.uniform(-2, 2, (n, 2)), rng.uniform(6, 12, n), np.ones(n)])
    x1, x2 = project(P1, X), project(P2, X)
    F = porient.fundamental_from_projections(P1, P2)
    A1, A2 = cond2(x1), cond2(x2)
    M = np.kron(np.linalg.inv(A1).T, np.linalg.inv(A2).T)  # F̃ = A1⁻ᵀ F A2⁻¹
    fc = M @ F.reshape(-1)
    fc /= np.linalg.norm(fc)
    # the truth in the frame of P1 = [I | 0]: H = diag(K⁻¹, 1), X' = H⁻¹ X
    H = np.eye(4)
    H[:3, :3] = np.linalg.inv(K800)
    Q = P2 @ H
    Xp = (np.linalg.inv(H) @ X.T).T
    p = Xp[:, [0, 1, 3]] / Xp[:, 2:3]
    b1 = f_bound(x1, x2, Q, p, M, fc)
    out: dict[str, list[float]] = {"direct": [], "ML": [], "bound": [], "failed": []}
    for sigma in NOISE:
        out["bound"].append(sigma * b1)
        err: dict[str, list[float]] = {"direct": [], "ML": []}
        failed = 0
        for _ in range(trials):
            y1 = x1 + sigma * rng.standard_normal(x1.shape)
            y2 = x2 + sigma * rng.standard_normal(x2.shape)
            try:
                Fd = porient.fundamental_8pt(y1, y2)
                Fm = gold_standard(y1, y2, Fd)
            except (porient.Error, ValueError, np.linalg.LinAlgError):
                failed += 1
                continue
            err["direct"].append(unit_err(Fd, M, fc))
            err["ML"].append(unit_err(Fm, M, fc))
        for k in err:
            out[k].append(float(np.sqrt(np.mean(err[k]))))
        out["failed"].append(failed)
    return out


def dlt_f(trials: int) -> None:
    cases = {
        "DLT, well conditioned (50 points in a cube ±2 at distance 10)":
            lambda: run_dlt(50, 2.0, 11, trials),
        "DLT, badly conditioned (10 points at distances 1–19)":
            lambda: run_dlt(10, 2.0, 12, trials, 9.0),
        "8-point F, well conditioned (50 points, base 1 at depth 6–12)":
            lambda: run_f(50, (1.0, 0.2, 0.1), 13, trials),
        "8-point F, badly conditioned (12 points, base 0.3)":
            lambda: run_f(12, (0.3, 0.06, 0.0), 14, trials),
    }
    results = {name: f() for name, f in cases.items()}
    print(f"RMS error of the unit P / F (conditioned coordinates), {trials} trials a noise "
          "level\n")
    for name, r in results.items():
        print(f"**{name}**\n")
        print("| σ (px) | direct | ML | Cramér–Rao bound | direct / bound | ML / bound |"
              " failed |")
        print("|---|---|---|---|---|---|---|")
        for i, s in enumerate(NOISE):
            print(f"| {s:g} | {r['direct'][i]:.3e} | {r['ML'][i]:.3e} | {r['bound'][i]:.3e} | "
                  f"{r['direct'][i] / r['bound'][i]:.2f} | {r['ML'][i] / r['bound'][i]:.2f} | "
                  f"{r['failed'][i]} |")
        print()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.2))
    for ax, (name, r) in zip(axes.ravel(), results.items()):
        for k, style in (("direct", "o-"), ("ML", "^-"), ("bound", "k--")):
            label = {"direct": "direct (DLT / 8-point)", "ML": "maximum likelihood",
                     "bound": "Cramér–Rao bound"}[k]
            ax.loglog(NOISE, r[k], style, label=label)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("image noise σ (px)")
        ax.set_ylabel("RMS error of the unit P / F (conditioned)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "accuracy-dlt-f.png", dpi=110)


def main() -> None:
    trials = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    part = sys.argv[2] if len(sys.argv) > 2 else "all"
    if part not in ("trifocal", "dlt-f", "all"):
        sys.exit("PART: trifocal, dlt-f or all")
    if part in ("dlt-f", "all"):
        dlt_f(trials)
    if part == "dlt-f":
        return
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
