"""EN §7: robust estimation — RANSAC/MSAC/LMedS with LO, PROSAC, DEGENSAC, M-estimators.

Every estimator returns ``(model, info)``: info is a dict with ``inliers`` (boolean array),
``n_inliers``, ``iterations``, ``models`` (hypotheses scored), ``local_optimizations``,
``rms`` (pixels, over the inliers), ``score`` (MSAC cost), ``stop_reason`` (one of
"confidence", "max_iterations" (the cap was reached below the requested confidence),
"cancelled", "no_model", "unconfirmed" (the cap was reached after the bound of a best
model whose consensus no later sample confirmed)), ``cap`` (the cap on the samples in
force) and ``confidence`` (the confidence reached). ``max_iterations=0`` (the default) is the library's automatic cap,
sized by the confidence (robust.h). The same seed gives bit-identical
results. F follows the library's convention x1ᵀ F x2 = 0 (OpenCV's F is Fᵀ).
"""

import ctypes

import numpy as np

from ._lib import c_double_p, c_size, check, fn, mat, points2, points3, ptr

__all__ = [
    "SCORE_MSAC", "SCORE_RANSAC", "SCORE_LMEDS",
    "MEST_NONE", "MEST_HUBER", "MEST_CAUCHY", "MEST_TUKEY",
    "ransac", "robust_refine", "workspace_size", "ransac_fundamental", "ransac_essential", "ransac_dlt",
    "ransac_trifocal", "refine_fundamental", "refine_essential", "refine_dlt",
    "refine_trifocal",
]

SCORE_MSAC, SCORE_RANSAC, SCORE_LMEDS = 0, 1, 2
MEST_NONE, MEST_HUBER, MEST_CAUCHY, MEST_TUKEY = 0, 1, 2, 3
_STOP = {0: "confidence", 1: "max_iterations", 2: "cancelled", 3: "no_model", 4: "unconfirmed"}

_c_size_p = ctypes.POINTER(ctypes.c_size_t)
_PROGRESS = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_size_t,
                             ctypes.c_size_t)
_MINIMAL = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, _c_size_p, c_double_p)
_RESIDUAL = ctypes.CFUNCTYPE(ctypes.c_double, ctypes.c_void_p, c_double_p, ctypes.c_size_t)
_REFIT = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_size_t, _c_size_p, c_double_p,
                          c_double_p)
_DEGENERATE = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, _c_size_p)
_IMPROVE = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, _c_size_p, ctypes.c_double,
                            c_double_p)
_RESIDUALS = ctypes.CFUNCTYPE(None, ctypes.c_void_p, c_double_p, ctypes.c_size_t,
                              ctypes.c_size_t, c_double_p)


class _Info(ctypes.Structure):
    _fields_ = [("size", ctypes.c_size_t), ("iterations", ctypes.c_size_t),
                ("models", ctypes.c_size_t), ("local_optimizations", ctypes.c_size_t),
                ("n_inliers", ctypes.c_size_t), ("rms", ctypes.c_double),
                ("score", ctypes.c_double), ("stop_reason", ctypes.c_int),
                ("cap", ctypes.c_size_t), ("confidence", ctypes.c_double)]


class _Options(ctypes.Structure):
    _fields_ = [("size", ctypes.c_size_t), ("threshold", ctypes.c_double),
                ("confidence", ctypes.c_double), ("max_iterations", ctypes.c_size_t),
                ("seed", ctypes.c_ulong), ("scoring", ctypes.c_int),
                ("local_optimization", ctypes.c_int), ("mestimator", ctypes.c_int),
                ("mestimator_scale", ctypes.c_double), ("degeneracy", ctypes.c_int),
                ("quality", c_double_p), ("progress", _PROGRESS),
                ("progress_user", ctypes.c_void_p), ("workspace", ctypes.c_void_p),
                ("workspace_size", ctypes.c_size_t), ("info", ctypes.POINTER(_Info)),
                ("sprt", ctypes.c_int)]


class _Model(ctypes.Structure):
    _fields_ = [("size", ctypes.c_size_t), ("sample_size", ctypes.c_size_t),
                ("model_dim", ctypes.c_size_t), ("max_models", ctypes.c_size_t),
                ("min_refit", ctypes.c_size_t), ("minimal", _MINIMAL),
                ("residual", _RESIDUAL), ("refit", _REFIT), ("degenerate", _DEGENERATE),
                ("improve", _IMPROVE), ("residuals", _RESIDUALS)]


_options_init = fn("po_robust_options_init", None, ctypes.POINTER(_Options))
_c_ransac = fn("po_ransac", ctypes.c_int, ctypes.POINTER(_Model), ctypes.c_void_p, c_size,
               ctypes.POINTER(_Options), c_double_p, ctypes.c_char_p, _c_size_p)
_c_refine = fn("po_robust_refine", ctypes.c_int, ctypes.POINTER(_Model), ctypes.c_void_p,
               c_size, ctypes.c_int, ctypes.c_double, ctypes.c_int, ctypes.c_void_p, c_size,
               c_double_p)


def _options(n, threshold, seed, confidence, max_iterations, scoring, local_optimization,
             mestimator, mestimator_scale, degeneracy, quality, progress):
    """A filled po_robust_options plus the objects that must stay alive during the call."""
    o = _Options()
    _options_init(ctypes.byref(o))
    o.threshold = float(threshold)
    o.seed = int(seed)
    o.confidence = float(confidence)
    o.max_iterations = int(max_iterations)
    o.scoring = int(scoring)
    o.local_optimization = int(bool(local_optimization))
    o.mestimator = int(mestimator)
    o.mestimator_scale = float(mestimator_scale)
    o.degeneracy = int(bool(degeneracy))
    keep = []
    if quality is not None:
        q = np.ascontiguousarray(quality, dtype=np.float64).reshape(-1)
        if q.size != n:
            raise ValueError(f"quality must have {n} entries, got {q.size}")
        o.quality = ptr(q)
        keep.append(q)
    if progress is not None:
        cb = _PROGRESS(lambda _u, it, bound, inl: int(bool(progress(it, bound, inl))))
        o.progress = cb
        keep.append(cb)
    info = _Info()
    info.size = ctypes.sizeof(_Info)
    o.info = ctypes.pointer(info)
    return o, info, keep


def _info_dict(info, mask):
    return {"inliers": mask.astype(bool), "n_inliers": int(info.n_inliers),
            "iterations": int(info.iterations), "models": int(info.models),
            "local_optimizations": int(info.local_optimizations), "rms": float(info.rms),
            "score": float(info.score), "stop_reason": _STOP.get(info.stop_reason, "unknown"),
            "cap": int(info.cap), "confidence": float(info.confidence)}


def _run(cfun, what, n, args, out, kw):
    o, info, keep = _options(n, **kw)
    mask = np.zeros(n, dtype=np.uint8)
    cnt = ctypes.c_size_t(0)
    st = cfun(*args, ctypes.byref(o), ptr(out), mask.ctypes.data_as(ctypes.c_char_p),
              ctypes.byref(cnt))
    del keep
    check(st, what)
    return _info_dict(info, mask)


def _kw(threshold, seed, confidence, max_iterations, scoring, local_optimization, mestimator,
        mestimator_scale, degeneracy, quality, progress):
    return dict(threshold=threshold, seed=seed, confidence=confidence,
                max_iterations=max_iterations, scoring=scoring,
                local_optimization=local_optimization, mestimator=mestimator,
                mestimator_scale=mestimator_scale, degeneracy=degeneracy, quality=quality,
                progress=progress)


_DOC_KW = """
    threshold (pixels), seed, confidence, max_iterations (0: the automatic cap), scoring (SCORE_*),
    local_optimization, mestimator (MEST_*), mestimator_scale (0: threshold), degeneracy,
    quality (n match qualities, larger is better: PROSAC), progress (callable
    (iteration, bound, inliers) -> True to cancel: raises CancelledError)."""


_c_ransac_f = fn("po_ransac_fundamental", ctypes.c_int, c_size, c_double_p, c_double_p,
                 ctypes.POINTER(_Options), c_double_p, ctypes.c_char_p, _c_size_p)


def ransac_fundamental(x1, x2, threshold=1.0, seed=0, confidence=0.999, max_iterations=0,
                       scoring=SCORE_MSAC, local_optimization=True, mestimator=MEST_TUKEY,
                       mestimator_scale=0.0, degeneracy=True, quality=None, progress=None):
    """Robust F (3×3, x1ᵀ F x2 = 0) from (n,2)/(n,3) correspondences: 7-point LO-MSAC with
    DEGENSAC, Sampson distance threshold. Returns (F, info)."""
    a, b = points2(x1, "x1"), points2(x2, "x2")
    _same_rows(a, b)
    F = np.empty(9)
    info = _run(_c_ransac_f, "ransac_fundamental", a.shape[0], (a.shape[0], ptr(a), ptr(b)), F,
                _kw(threshold, seed, confidence, max_iterations, scoring, local_optimization,
                    mestimator, mestimator_scale, degeneracy, quality, progress))
    return F.reshape(3, 3), info


ransac_fundamental.__doc__ += _DOC_KW


_c_ransac_e = fn("po_ransac_essential", ctypes.c_int, c_size, c_double_p, c_double_p,
                 c_double_p, c_double_p, ctypes.POINTER(_Options), c_double_p, ctypes.c_char_p,
                 _c_size_p)
_c_ransac_p = fn("po_ransac_dlt", ctypes.c_int, c_size, c_double_p, c_double_p,
                 ctypes.POINTER(_Options), c_double_p, ctypes.c_char_p, _c_size_p)
_c_ransac_t = fn("po_ransac_trifocal", ctypes.c_int, c_size, c_double_p, c_double_p, c_double_p,
                 ctypes.POINTER(_Options), c_double_p, ctypes.c_char_p, _c_size_p)


def _same_rows(*arrays):
    if len({a.shape[0] for a in arrays}) != 1:
        raise ValueError("the point arrays must have the same number of rows")
    return arrays[0].shape[0]


def ransac_essential(x1, x2, K1, K2, threshold=1.0, seed=0, confidence=0.999,
                     max_iterations=0, scoring=SCORE_MSAC, local_optimization=True,
                     mestimator=MEST_TUKEY, mestimator_scale=0.0, quality=None, progress=None):
    """Robust E (3×3, n1ᵀ E n2 = 0 for n = K⁻¹ x, ‖E‖ = √2) from pixel correspondences and
    the calibrations K1, K2: 5-point LO-MSAC, Sampson threshold in pixels. Returns (E, info)."""
    a, b = points2(x1, "x1"), points2(x2, "x2")
    n = _same_rows(a, b)
    k1, k2 = mat(K1, 3, 3, "K1"), mat(K2, 3, 3, "K2")
    E = np.empty(9)
    info = _run(_c_ransac_e, "ransac_essential", n, (n, ptr(a), ptr(b), ptr(k1), ptr(k2)), E,
                _kw(threshold, seed, confidence, max_iterations, scoring, local_optimization,
                    mestimator, mestimator_scale, True, quality, progress))
    return E.reshape(3, 3), info


def ransac_dlt(x, X, threshold=1.0, seed=0, confidence=0.999, max_iterations=0,
               scoring=SCORE_MSAC, local_optimization=True, mestimator=MEST_TUKEY,
               mestimator_scale=0.0, quality=None, progress=None):
    """Robust P (3×4, ‖P‖ = 1) from image points (n,2)/(n,3) and object points (n,3)/(n,4):
    6-point DLT LO-MSAC, reprojection threshold in pixels. Returns (P, info)."""
    a, b = points2(x, "x"), points3(X, "X")
    n = _same_rows(a, b)
    P = np.empty(12)
    info = _run(_c_ransac_p, "ransac_dlt", n, (n, ptr(a), ptr(b)), P,
                _kw(threshold, seed, confidence, max_iterations, scoring, local_optimization,
                    mestimator, mestimator_scale, True, quality, progress))
    return P.reshape(3, 4), info


def ransac_trifocal(x1, x2, x3, threshold=1.0, seed=0, confidence=0.999, max_iterations=0,
                    scoring=SCORE_MSAC, local_optimization=True, mestimator=MEST_TUKEY,
                    mestimator_scale=0.0, quality=None, progress=None):
    """Robust trifocal tensor (3×3×3, T[i,j,k]) from point triplets: 7-point linear LO-MSAC,
    point-transfer threshold into image 3 in pixels. Returns (T, info)."""
    a, b, c = points2(x1, "x1"), points2(x2, "x2"), points2(x3, "x3")
    n = _same_rows(a, b, c)
    T = np.empty(27)
    info = _run(_c_ransac_t, "ransac_trifocal", n, (n, ptr(a), ptr(b), ptr(c)), T,
                _kw(threshold, seed, confidence, max_iterations, scoring, local_optimization,
                    mestimator, mestimator_scale, True, quality, progress))
    return T.reshape(3, 3, 3), info


for _f in (ransac_essential, ransac_dlt, ransac_trifocal):
    _f.__doc__ += _DOC_KW


_c_refine_f = fn("po_refine_fundamental", ctypes.c_int, c_size, c_double_p, c_double_p,
                 ctypes.c_int, ctypes.c_double, ctypes.c_int, c_double_p)
_c_refine_e = fn("po_refine_essential", ctypes.c_int, c_size, c_double_p, c_double_p,
                 c_double_p, c_double_p, ctypes.c_int, ctypes.c_double, ctypes.c_int, c_double_p)
_c_refine_p = fn("po_refine_dlt", ctypes.c_int, c_size, c_double_p, c_double_p, ctypes.c_int,
                 ctypes.c_double, ctypes.c_int, c_double_p)
_c_refine_t = fn("po_refine_trifocal", ctypes.c_int, c_size, c_double_p, c_double_p,
                 c_double_p, ctypes.c_int, ctypes.c_double, ctypes.c_int, c_double_p)


def refine_fundamental(x1, x2, F, mestimator=MEST_CAUCHY, c=1.0, iterations=20):
    """M-estimation (IRLS) of F (x1ᵀ F x2 = 0) over all correspondences from the start F."""
    a, b = points2(x1, "x1"), points2(x2, "x2")
    n = _same_rows(a, b)
    out = mat(F, 3, 3, "F").reshape(-1)
    check(_c_refine_f(n, ptr(a), ptr(b), int(mestimator), float(c), int(iterations), ptr(out)),
          "refine_fundamental")
    return out.reshape(3, 3)


def refine_essential(x1, x2, K1, K2, E, mestimator=MEST_CAUCHY, c=1.0, iterations=20):
    """M-estimation of E over all pixel correspondences (Sampson residual in pixels)."""
    a, b = points2(x1, "x1"), points2(x2, "x2")
    n = _same_rows(a, b)
    k1, k2 = mat(K1, 3, 3, "K1"), mat(K2, 3, 3, "K2")
    out = mat(E, 3, 3, "E").reshape(-1)
    check(_c_refine_e(n, ptr(a), ptr(b), ptr(k1), ptr(k2), int(mestimator), float(c),
                      int(iterations), ptr(out)), "refine_essential")
    return out.reshape(3, 3)


def refine_dlt(x, X, P, mestimator=MEST_CAUCHY, c=1.0, iterations=20):
    """M-estimation of P over all correspondences (reprojection residual)."""
    a, b = points2(x, "x"), points3(X, "X")
    n = _same_rows(a, b)
    out = mat(P, 3, 4, "P").reshape(-1)
    check(_c_refine_p(n, ptr(a), ptr(b), int(mestimator), float(c), int(iterations), ptr(out)),
          "refine_dlt")
    return out.reshape(3, 4)


def refine_trifocal(x1, x2, x3, T, mestimator=MEST_CAUCHY, c=2.0, iterations=20):
    """M-estimation of the trifocal tensor over all triplets (transfer residual)."""
    a, b, cc = points2(x1, "x1"), points2(x2, "x2"), points2(x3, "x3")
    n = _same_rows(a, b, cc)
    out = np.ascontiguousarray(T, dtype=np.float64).reshape(-1).copy()
    if out.size != 27:
        raise ValueError("T must have 27 elements")
    check(_c_refine_t(n, ptr(a), ptr(b), ptr(cc), int(mestimator), float(c), int(iterations),
                      ptr(out)), "refine_trifocal")
    return out.reshape(3, 3, 3)


class _PyModel:
    """Adapts Python callables to the C model interface (exceptions count as failures)."""

    def __init__(self, sample_size, model_dim, max_models, min_refit, minimal, residual, refit,
                 degenerate, residuals=None):
        self.dim = model_dim
        m = _Model()
        m.size = ctypes.sizeof(_Model)
        m.sample_size, m.model_dim, m.max_models = sample_size, model_dim, max_models
        m.min_refit = min_refit or 0
        self.sample_size, self.max_models = sample_size, max_models

        def c_minimal(_u, idx, out):
            try:
                models = minimal(np.ctypeslib.as_array(idx, (sample_size,)).copy())
            except Exception:  # noqa: BLE001 — a failing solver yields no model
                return 0
            models = [np.asarray(mm, dtype=np.float64).reshape(-1) for mm in models]
            k = 0
            for mm in models[:max_models]:
                if mm.size != model_dim:
                    return 0
                for j in range(model_dim):
                    out[k * model_dim + j] = mm[j]
                k += 1
            return k

        def c_residual(_u, model, i):
            try:
                return float(residual(np.ctypeslib.as_array(model, (model_dim,)).copy(), int(i)))
            except Exception:  # noqa: BLE001
                return float("inf")

        def c_refit(_u, k, idx, w, model):
            try:
                ii = np.ctypeslib.as_array(idx, (k,)).copy()
                ww = np.ctypeslib.as_array(w, (k,)).copy() if w else np.ones(k)
                cur = np.ctypeslib.as_array(model, (model_dim,)).copy()
                new = refit(ii, ww, cur)
            except Exception:  # noqa: BLE001
                return 1
            if new is None:
                return 1
            new = np.asarray(new, dtype=np.float64).reshape(-1)
            if new.size != model_dim or not np.all(np.isfinite(new)):
                return 1
            for j in range(model_dim):
                model[j] = new[j]
            return 0

        def c_degenerate(_u, idx):
            try:
                return int(bool(degenerate(np.ctypeslib.as_array(idx, (sample_size,)).copy())))
            except Exception:  # noqa: BLE001
                return 1

        def c_residuals(_u, model, i0, count, r2):
            try:
                r = np.asarray(residuals(np.ctypeslib.as_array(model, (model_dim,)).copy(),
                                         int(i0), int(count)), dtype=np.float64).reshape(-1)
                if r.size != count:
                    raise ValueError("residuals must return count values")
            except Exception:  # noqa: BLE001 — outliers, as c_residual's failures
                r = np.full(count, np.inf)
            np.ctypeslib.as_array(r2, (count,))[:] = r

        self._cbs = [_MINIMAL(c_minimal), _RESIDUAL(c_residual)]
        m.minimal, m.residual = self._cbs
        if refit is not None:
            self._cbs.append(_REFIT(c_refit))
            m.refit = self._cbs[-1]
        if degenerate is not None:
            self._cbs.append(_DEGENERATE(c_degenerate))
            m.degenerate = self._cbs[-1]
        if residuals is not None:
            self._cbs.append(_RESIDUALS(c_residuals))
            m.residuals = self._cbs[-1]
        self.model = m


def ransac(n, sample_size, model_dim, minimal, residual, refit=None, degenerate=None,
           max_models=1, min_refit=0, threshold=1.0, seed=0, confidence=0.999,
           max_iterations=0, scoring=SCORE_MSAC, local_optimization=True,
           mestimator=MEST_TUKEY, mestimator_scale=0.0, quality=None, progress=None,
           residuals=None):
    """The generic engine over a model of Python callables (the plug-in point):
    minimal(idx) -> list of models (each model_dim values), residual(model, i) -> squared
    residual (threshold² units), optional refit(idx, w, current) -> model or None, optional
    degenerate(idx) -> bool, optional residuals(model, i0, count) -> the count squared
    residuals of observations i0..i0+count−1 at once (the batch hook: the same values as
    residual, one call per up to 64 observations in the scoring passes). Returns
    (model, info)."""
    pm = _PyModel(sample_size, model_dim, max_models, min_refit, minimal, residual, refit,
                  degenerate, residuals)
    out = np.empty(model_dim)
    info = _run(lambda *a: _c_ransac(ctypes.byref(pm.model), None, *a), "ransac", int(n),
                (int(n),), out,
                _kw(threshold, seed, confidence, max_iterations, scoring, local_optimization,
                    mestimator, mestimator_scale, True, quality, progress))
    return out, info


ransac.__doc__ += _DOC_KW


_c_ws_size = fn("po_robust_workspace_size", c_size, ctypes.POINTER(_Model), c_size)


def workspace_size(n, sample_size=None, model_dim=None, max_models=1):
    """Bytes of workspace a robust run over n observations needs: for the built-in models
    (no arguments) or for a caller's model of that sample size, dimension and number of
    models per sample (po_robust_workspace_size)."""
    if sample_size is None:
        return int(_c_ws_size(None, int(n)))
    pm = _PyModel(int(sample_size), int(model_dim), int(max_models), 0, lambda idx: [],
                  lambda model, i: 0.0, None, None)  # the size depends on the shape only
    return int(_c_ws_size(ctypes.byref(pm.model), int(n)))


def robust_refine(n, model_dim, residual, refit, start, mestimator=MEST_TUKEY, c=1.0,
                  iterations=10, sample_size=1, min_refit=0, residuals=None):
    """M-estimator IRLS over all n observations of a Python model (see ransac), from start."""
    pm = _PyModel(sample_size, model_dim, 1, min_refit, lambda idx: [], residual, refit, None,
                  residuals)
    m = np.ascontiguousarray(start, dtype=np.float64).reshape(-1).copy()
    if m.size != model_dim:
        raise ValueError(f"start must have {model_dim} values")
    check(_c_refine(ctypes.byref(pm.model), None, int(n), int(mestimator), float(c),
                    int(iterations), None, 0, ptr(m)), "robust_refine")
    return m
