#!/usr/bin/env python3
"""Results of two libporient builds side by side (issue 13: "every public function gives the
same results as before to 1e-12 relative, or the difference is explained").

usage: tools/compare-results.py BASE_LIB NEW_LIB [--all]
   e.g. tools/compare-results.py /tmp/base/build/src/libporient.so.0 build/src/libporient.so.0

Each library is loaded in a child process of its own (PORIENT_LIBRARY selects it) through
this tree's Python binding; a C function the library lacks becomes a stub that raises, so a
binding call that needs it is reported as "missing" instead of failing the import. Every case
below calls one public function on deterministic inputs: a synthetic three-camera scene
(fixed seed, pixel noise, 5 % outliers for the robust calls) and the VGG data (tests/data/vgg:
model house and corridor, views 0-1-2). The children pickle the outputs; the parent prints per
function the largest relative difference ‖a − b‖∞ / ‖b‖∞ over its cases and arrays (0 is bit
for bit), flags those above 1e-12, and lists the functions that raise in one build only. A
homogeneous result that comes out with the other sign is a difference (the same code path
gives the same sign). --all prints every function, not just the summary of equal ones.
"""
from __future__ import annotations

import ctypes
import os
import pathlib
import pickle
import subprocess
import sys
from typing import Any, Callable

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
VGG = ROOT / "tests" / "data" / "vgg"
TOL = 1e-12


# ---- child: run the cases on one library ----------------------------------------------

class Missing(Exception):
    pass


def _tolerant_cdll() -> None:
    """A C function the library lacks: a stub that raises Missing when called."""
    get, item = ctypes.CDLL.__getattr__, ctypes.CDLL.__getitem__

    class Stub:
        def __init__(self, name: str) -> None:
            self.name, self.restype, self.argtypes = name, None, None

        def __call__(self, *a: Any) -> Any:
            raise Missing(self.name)

    def ga(self: Any, name: str) -> Any:
        try:
            return get(self, name)
        except AttributeError:
            if name.startswith("po_"):
                return Stub(name)
            raise

    def gi(self: Any, name: Any) -> Any:
        try:
            return item(self, name)
        except AttributeError:
            if isinstance(name, str) and name.startswith("po_"):
                return Stub(name)
            raise

    ctypes.CDLL.__getattr__ = ga  # type: ignore[method-assign]
    ctypes.CDLL.__getitem__ = gi  # type: ignore[method-assign]


def _vgg(name: str, prefix: str, views: tuple[int, ...]) -> dict[str, Any]:
    d = VGG / name
    P = [np.loadtxt(d / "3D" / f"{prefix}.{v:03d}.P") for v in views]
    X = np.loadtxt(d / "3D" / f"{prefix}.p3d")
    corners = [np.loadtxt(d / "2D" / f"{prefix}.{v:03d}.corners") for v in views]
    rows = [ln.split() for ln in (d / "2D" / f"{prefix}.nview-corners").read_text().splitlines()]
    keep, xs = [], [[] for _ in views]
    for i, r in enumerate(rows):
        idx = [r[v] for v in views]
        if all(e not in ("*", "-1") for e in idx):
            keep.append(i)
            for k, e in enumerate(idx):
                xs[k].append(corners[k][int(e)])
    return {"P": P, "X": X[keep], "x": [np.array(a) for a in xs]}


def _synthetic() -> dict[str, Any]:
    rng = np.random.default_rng(20261222)
    n = 200
    X = np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(6, 10, n)])
    K = np.array([[800.0, 0.5, 320.0], [0.0, 790.0, 240.0], [0.0, 0.0, 1.0]])
    import porient
    Rs = [np.eye(3), porient.rotation_from_axis_angle([0.02, -0.15, 0.03]),
          porient.rotation_from_axis_angle([-0.04, 0.12, -0.02])]
    X0s = [np.zeros(3), np.array([1.0, 0.1, 0.2]), np.array([-0.8, 0.3, -0.1])]
    P = [porient.compose_krx(K, R, c) for R, c in zip(Rs, X0s)]
    x = [porient.project_points(Pk, X)[:, :2] / porient.project_points(Pk, X)[:, 2:]
         + rng.normal(0, 0.5, (n, 2)) for Pk in P]
    xo = [a.copy() for a in x]  # 5 % outliers for the robust calls
    for a in xo:
        bad = rng.choice(n, n // 20, replace=False)
        a[bad] += rng.uniform(-80, 80, (len(bad), 2))
    return {"P": P, "X": X, "x": x, "xo": xo, "K": K, "R": Rs, "X0": X0s}


def _cases(s: dict[str, Any]) -> list[tuple[str, Callable[[], Any]]]:
    """(public function, call) pairs on the scene s (synthetic or VGG)."""
    import porient as p
    P1, P2, P3 = s["P"]
    x1, x2, x3 = s["x"]
    X = s["X"]
    Xh = np.column_stack([X, np.ones(len(X))])
    F = p.fundamental_from_projections(P1, P2)
    T = p.trifocal_from_projections(P1, P2, P3)
    K1, R1, C1 = p.decompose_krx(P1)
    K2, R2, C2 = p.decompose_krx(P2)
    K3, R3, C3 = p.decompose_krx(P3)
    E = p.essential_from_fundamental(F, K1, K2)
    R12 = R2 @ R1.T
    n8 = slice(0, 8)
    L = p.join_points3(Xh[0], Xh[1])
    l2 = p.join_points2(np.r_[x2[0], 1], np.r_[x2[1], 1])
    l3 = p.join_points2(np.r_[x3[0], 1], np.r_[x3[1], 1])
    l1 = p.join_points2(np.r_[x1[0], 1], np.r_[x1[1], 1])
    lines_img = [p.project_line(Pk, p.join_points3(Xh[2 * i], Xh[2 * i + 1]))
                 for Pk in (P1,) for i in range(20)]
    lines_obj = [p.join_points3(Xh[2 * i], Xh[2 * i + 1]) for i in range(20)]
    cases: list[tuple[str, Callable[[], Any]]] = [
        ("join_points3", lambda: p.join_points3(Xh[0], Xh[1])),
        ("meet_line_plane", lambda: p.meet_line_plane(L, np.array([0.1, 0.2, 1.0, -7.0]))),
        ("meet_planes", lambda: p.meet_planes([0.1, 0.2, 1.0, -7.0], [1.0, 0.0, 0.3, 0.5])),
        ("join_point_line", lambda: p.join_point_line(Xh[3], L)),
        ("line_dual", lambda: p.line_dual(L)),
        ("line_plucker", lambda: p.line_plucker(L)),
        ("join_matrix_point", lambda: p.join_matrix_point(Xh[0])),
        ("join_matrix_line", lambda: p.join_matrix_line(L)),
        ("normalize", lambda: p.normalize(Xh[5])),
        ("normalize_euclidean", lambda: p.normalize_euclidean(3.0 * Xh[5])),
        ("conditioning2", lambda: p.conditioning2(x1)),
        ("conditioning3", lambda: p.conditioning3(X)),
        ("test_point_line2", lambda: p.test_point_line2(np.r_[x1[2], 1], np.diag([0.25, 0.25, 0]),
                                                         l1, None)),
        ("decompose_krx", lambda: p.decompose_krx(P2)),
        ("decompose_krx_ex", lambda: p.decompose_krx_ex(P2, True)),
        ("calibration_to_params", lambda: p.calibration_to_params(K2)),
        ("compose_krx", lambda: p.compose_krx(K2, R2, C2)),
        ("rotation_to_opk", lambda: p.rotation_to_opk(R2)),
        ("rotation_to_axis_angle", lambda: p.rotation_to_axis_angle(R2)),
        ("rotation_to_quaternion", lambda: p.rotation_to_quaternion(R2)),
        ("rotation_from_opk", lambda: p.rotation_from_opk(0.1, -0.2, 0.3)),
        ("projection_centre", lambda: p.projection_centre(P2)),
        ("projection_ray", lambda: p.projection_ray(P2, x2[:5])),
        ("project_points", lambda: p.project_points(P2, X)),
        ("line_projection_matrix", lambda: p.line_projection_matrix(P2)),
        ("project_line", lambda: p.project_line(P2, L)),
        ("dlt", lambda: p.dlt(x1, X)),
        ("dlt n=6", lambda: p.dlt(x1[:6], X[:6])),
        ("dlt_residuals", lambda: p.dlt_residuals(P1, x1, X)),
        ("dlt_lines", lambda: p.dlt_lines(lines_img, lines_obj)),
        ("dlt_covariance", lambda: p.dlt_covariance(x1, X, p.dlt(x1, X))),
        ("refine_projection", lambda: p.refine_projection(x1, X, p.dlt(x1, X))),
        ("refine_projection_covariance",
         lambda: p.refine_projection_covariance(x1, X, p.dlt(x1, X))),
        ("decompose_krx_covariance", lambda: p.decompose_krx_covariance(
            P1, p.dlt_covariance(x1, X, P1)[0])),
        ("resection", lambda: p.resection(x1, X, K1)),
        ("resection_p3p", lambda: p.resection_p3p(x1[:3], X[:3])),
        ("refine_resection", lambda: p.refine_resection(x1, X, K1, R1, C1)),
        ("fundamental_from_projections", lambda: F),
        ("fundamental_8pt n=8", lambda: p.fundamental_8pt(x1[n8], x2[n8])),
        ("fundamental_8pt", lambda: p.fundamental_8pt(x1, x2)),
        ("fundamental_7pt", lambda: p.fundamental_7pt(x1[:7], x2[:7])),
        ("fundamental_residuals", lambda: p.fundamental_residuals(F, x1, x2)),
        ("fundamental_covariance", lambda: p.fundamental_covariance(x1, x2, F)),
        ("fundamental_from_essential", lambda: p.fundamental_from_essential(E, K1, K2)),
        ("fundamental_from_orientation",
         lambda: p.fundamental_from_orientation(K1, R1, K2, R2, C2 - C1)),
        ("epipoles_from_fundamental", lambda: p.epipoles_from_fundamental(F)),
        ("epipoles_from_projections", lambda: p.epipoles_from_projections(P1, P2)),
        ("epipolar_line1", lambda: p.epipolar_line1(F, x2)),
        ("epipolar_line2", lambda: p.epipolar_line2(F, x1)),
        ("epipolar_line1 (one point)", lambda: p.epipolar_line1(F, x2[4])),
        ("epipolar_line2 (one point)", lambda: p.epipolar_line2(F, x1[4])),
        ("epipolar_line_covariance", lambda: p.epipolar_line_covariance(F, x1[0])),
        ("cameras_from_fundamental", lambda: p.cameras_from_fundamental(F)),
        ("sampson_distance", lambda: p.sampson_distance(F, x1, x2)),
        ("symmetric_epipolar_distance", lambda: p.symmetric_epipolar_distance(F, x1, x2)),
        ("test_epipolar", lambda: p.test_epipolar(F, x1[3], x2[3])),
        ("essential_from_fundamental", lambda: E),
        ("essential_from_orientation", lambda: p.essential_from_orientation(R12, [1, 0.1, 0.2])),
        ("essential_project", lambda: p.essential_project(E + 1e-3 * np.eye(3))),
        ("essential_8pt", lambda: p.essential_8pt(_calib(K1, x1), _calib(K2, x2))),
        ("essential_5pt", lambda: p.essential_5pt(_calib(K1, x1[:5]), _calib(K2, x2[:5]))),
        ("essential_residuals", lambda: p.essential_residuals(E, x1, x2, K1, K2)),
        ("essential_covariance", lambda: p.essential_covariance(
            _calib(K1, x1), _calib(K2, x2), E, 1e-3)),
        ("relative_orientation", lambda: p.relative_orientation(
            E, _calib(K1, x1), _calib(K2, x2))),
        ("focal_lengths_from_fundamental",
         lambda: p.focal_lengths_from_fundamental(F, K1[:2, 2], K2[:2, 2])),
        ("triangulate", lambda: p.triangulate(P1, P2, x1[0], x2[0])),
        ("triangulate_optimal", lambda: p.triangulate_optimal(P1, P2, x1[0], x2[0])),
        ("triangulate_points", lambda: p.triangulate_points(P1, P2, x1, x2)),
        ("triangulate_points optimal", lambda: p.triangulate_points(P1, P2, x1, x2, True)),
        ("triangulate_covariance", lambda: p.triangulate_covariance(P1, P2, x1[0], x2[0])),
        ("homography", lambda: p.homography(x1[:30], x2[:30])),
        ("trifocal_from_projections", lambda: T),
        ("trifocal_transfer", lambda: p.trifocal_transfer(T, x1, x2)),
        ("trifocal_transfer_line", lambda: p.trifocal_transfer_line(T, l2, l3)),
        ("trifocal_residuals", lambda: p.trifocal_residuals(T, x1, x2, x3)),
        ("trifocal_residual_ppp", lambda: p.trifocal_residual_ppp(T, x1[0], x2[0], x3[0])),
        ("trifocal_residual_pll", lambda: p.trifocal_residual_pll(T, x1[0], l2, l3)),
        ("trifocal_residual_lll", lambda: p.trifocal_residual_lll(T, l1, l2, l3)),
        ("trifocal_residual_det_points", lambda: p.trifocal_residual_det_points(
            P1, P2, P3, x1[0], x2[0], x3[0])),
        ("trifocal_epipoles", lambda: p.trifocal_epipoles(T)),
        ("trifocal_fundamental", lambda: p.trifocal_fundamental(T)),
        ("trifocal_projections", lambda: p.trifocal_projections(T)),
        ("trifocal_linear", lambda: p.trifocal_linear(x1, x2, x3)),
        ("trifocal_algebraic", lambda: p.trifocal_algebraic(x1, x2, x3)),
        ("trifocal_optimal", lambda: p.trifocal_optimal(x1, x2, x3)),
        ("trifocal_euclidean", lambda: p.trifocal_euclidean(x1, x2, x3, K1, K2, K3)),
        ("trifocal_orientation", lambda: p.trifocal_orientation(T, K1, K2, K3, x1, x2)),
        ("trifocal_transfer_covariance", lambda: p.trifocal_transfer_covariance(
            T, x1[0], x2[0])),
        ("trifocal_linear_covariance", lambda: p.trifocal_linear_covariance(
            x1, x2, x3, p.trifocal_linear(x1, x2, x3))),
        ("refine_fundamental", lambda: p.refine_fundamental(x1, x2, p.fundamental_8pt(x1, x2))),
        ("refine_dlt", lambda: p.refine_dlt(x1, X, p.dlt(x1, X))),
        ("refine_trifocal", lambda: p.refine_trifocal(x1, x2, x3, p.trifocal_linear(x1, x2, x3))),
    ]
    xo = s.get("xo")
    if xo is not None:  # the robust calls, on the data with outliers
        o1, o2, o3 = xo
        cases += [
            ("ransac_fundamental", lambda: p.ransac_fundamental(o1, o2, seed=7)),
            ("ransac_dlt", lambda: p.ransac_dlt(o1, X, seed=7)),
            ("ransac_homography", lambda: p.ransac_homography(o1, o2, seed=7)),
            ("ransac_essential", lambda: p.ransac_essential(o1, o2, s["K"], s["K"], seed=7)),
            ("ransac_resection", lambda: p.ransac_resection(o1, X, s["K"], seed=7)),
            ("ransac_trifocal", lambda: p.ransac_trifocal(o1, o2, o3, seed=7)),
        ]
    return cases


def _calib(K: Any, x: Any) -> Any:
    """x in normalised camera coordinates K⁻¹ (x, 1)"""
    h = np.column_stack([x, np.ones(len(x))]) @ np.linalg.inv(K).T
    return h[:, :2] / h[:, 2:]


def _arrays(v: Any) -> list[np.ndarray]:
    """every number of a result, as float arrays (tuples, lists, dicts, scalars)"""
    if isinstance(v, dict):
        return [a for k in sorted(v) for a in _arrays(v[k])]
    if isinstance(v, (list, tuple)):
        return [a for e in v for a in _arrays(e)]
    if isinstance(v, (bool, int, float, np.number, np.ndarray)):
        a = np.asarray(v, dtype=np.float64)
        return [a.reshape(-1)]
    return []


def child(out: str) -> None:
    _tolerant_cdll()
    sys.path.insert(0, str(ROOT / "bindings" / "python"))
    scenes = {"synthetic": _synthetic(), "house": _vgg("model_house", "house", (0, 1, 2)),
              "corridor": _vgg("corridor", "bt", (0, 1, 2))}
    res: dict[tuple[str, str], Any] = {}
    for sname, s in scenes.items():
        for name, call in _cases(s):
            try:
                res[(name, sname)] = ("ok", _arrays(call()))
            except Missing as e:
                res[(name, sname)] = ("missing", str(e))
            except Exception as e:  # noqa: BLE001 - the status is the result
                res[(name, sname)] = ("raised", type(e).__name__)
    with open(out, "wb") as f:
        pickle.dump(res, f)


# ---- parent ------------------------------------------------------------------------------

def run(lib: str, out: str) -> dict[tuple[str, str], Any]:
    env = dict(os.environ, PORIENT_LIBRARY=os.path.abspath(lib), OPENBLAS_NUM_THREADS="1")
    subprocess.run([sys.executable, __file__, "--child", out], env=env, check=True)
    with open(out, "rb") as f:
        return pickle.load(f)


def reldiff(a: list[np.ndarray], b: list[np.ndarray]) -> float:
    if len(a) != len(b) or any(x.shape != y.shape for x, y in zip(a, b)):
        return float("inf")
    worst = 0.0
    for x, y in zip(a, b):
        if x.size == 0:
            continue
        same = (x == y) | (np.isnan(x) & np.isnan(y))
        if same.all():
            continue
        scale = np.nanmax(np.abs(y)) if np.isfinite(y).any() else 1.0
        worst = max(worst, float(np.nanmax(np.abs(x - y)[~same]) / (scale or 1.0)))
    return worst


def main() -> None:
    if len(sys.argv) > 2 and sys.argv[1] == "--child":
        child(sys.argv[2])
        return
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 2:
        sys.exit(__doc__)
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        base = run(args[0], os.path.join(d, "base.pkl"))
        new = run(args[1], os.path.join(d, "new.pkl"))
    funcs: dict[str, list[str]] = {}
    for key in base:
        funcs.setdefault(key[0], []).append(key[1])
    print(f"| function | scenes | max rel. diff | note |\n|---|---|---|---|")
    for name in funcs:
        worst, notes = 0.0, []
        for sname in funcs[name]:
            b, n = base[(name, sname)], new.get((name, sname))
            if b[0] != "ok" or n is None or n[0] != "ok":
                if b != n:
                    notes.append(f"{sname}: base {b[0]} {b[1] if b[0] != 'ok' else ''}, "
                                 f"new {n[0] if n else '-'} {n[1] if n and n[0] != 'ok' else ''}")
                elif b[0] != "ok":
                    notes.append(f"{sname}: both {b[0]} {b[1]}")
                continue
            worst = max(worst, reldiff(n[1], b[1]))
        flag = " **> 1e-12**" if worst > TOL else ""
        if worst > 0.0 or notes or "--all" in sys.argv:
            print(f"| {name} | {len(funcs[name])} | {worst:.1e}{flag} | {'; '.join(notes)} |")
    def equal(f: str, s: str) -> bool:
        b, n = base[(f, s)], new.get((f, s))
        if b[0] != "ok" or n is None or n[0] != "ok":
            return b == n
        return reldiff(n[1], b[1]) == 0.0
    same = [f for f in funcs if all(equal(f, s) for s in funcs[f])]
    print(f"\n{len(same)} of {len(funcs)} functions bit for bit equal on every scene"
          + ("" if "--all" in sys.argv else ": " + ", ".join(same)))


if __name__ == "__main__":
    main()
