"""EN §7: robust estimation — RANSAC/MSAC/LMedS with LO, PROSAC, DEGENSAC, M-estimators.

Every estimator (ransac_fundamental, ransac_essential, ransac_dlt, ransac_trifocal, ransac)
returns ``(model, info)``: info is a dict of the run's statistics, with the same keys for
all, listed in `ransac_fundamental`'s Returns section. ``max_iterations=0`` (the default) is
the library's automatic cap, sized by the confidence (robust.h). The same seed gives
bit-identical results. F follows the library's convention x1ᵀ F x2 = 0 (OpenCV's F is Fᵀ).
info["residuals"] holds every observation's residual (porient.residuals has their
definitions and units).
"""

from __future__ import annotations

import ctypes
from typing import Any, Callable, Iterable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._doc import fill
from ._lib import (InvalidArgumentError, NonFiniteError, TooFewError, c_double_p, c_size,
                   check, field_ptr, fn, mat, nonfinite_detail, points2, points3, ptr,
                   same_rows, too_few)
from .residuals import (dlt_residuals, essential_residuals, fundamental_residuals,
                        trifocal_residuals)
from .uncertainty import _m_weights, _robust_info

__all__ = [
    "SCORE_MSAC", "SCORE_RANSAC", "SCORE_LMEDS",
    "MEST_NONE", "MEST_HUBER", "MEST_CAUCHY", "MEST_TUKEY",
    "ransac", "robust_refine", "workspace_size", "ransac_fundamental", "ransac_essential",
    "ransac_dlt", "ransac_trifocal", "refine_fundamental", "refine_essential", "refine_dlt",
    "refine_trifocal",
]

SCORE_MSAC: int = 0
"""scoring: the MSAC cost Σ min(r², t²), a truncated quadratic (the default)."""
SCORE_RANSAC: int = 1
"""scoring: the number of inliers, r² ≤ t²."""
SCORE_LMEDS: int = 2
"""scoring: the median of r² (needs < 50% outliers; the inliers are still r² ≤ t²)."""
MEST_NONE: int = 0
"""mestimator: no final M-estimation (least squares on the inliers only)."""
MEST_HUBER: int = 1
"""mestimator: Huber, w = 1 for |r| ≤ c, c/|r| beyond."""
MEST_CAUCHY: int = 2
"""mestimator: Cauchy (Lorentz), w = 1 / (1 + (r/c)²)."""
MEST_TUKEY: int = 3
"""mestimator: Tukey's biweight, w = (1 − (r/c)²)² for |r| ≤ c, 0 beyond."""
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


def _options(n: int, threshold: float, seed: int, confidence: float, max_iterations: int,
             scoring: int, local_optimization: bool, mestimator: int, mestimator_scale: float,
             degeneracy: bool, quality: ArrayLike | None,
             progress: Callable[[int, int, int], bool] | None
             ) -> tuple[_Options, _Info, list[object]]:
    """A filled po_robust_options plus the objects that must stay alive during the call."""
    _check_options(threshold, confidence, max_iterations, scoring, mestimator,
                   mestimator_scale)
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
    keep: list[object] = []
    if quality is not None:
        q = np.ascontiguousarray(quality, dtype=np.float64).reshape(-1)
        if q.size != n:
            raise InvalidArgumentError(f"quality: {q.size} entries, must have one per "
                                       f"observation, {n}", 1)
        bad = nonfinite_detail((("quality", q),))
        if not np.isfinite(q).all():
            raise NonFiniteError(str(bad), 2)
        o.quality = field_ptr(q)
        keep.append(q)
    if progress is not None:
        cb = _PROGRESS(lambda _u, it, bound, inl: int(bool(progress(it, bound, inl))))
        o.progress = cb
        keep.append(cb)
    info = _Info()
    info.size = ctypes.sizeof(_Info)
    o.info = ctypes.pointer(info)
    return o, info, keep


def _check_options(threshold: float, confidence: float, max_iterations: int, scoring: int,
                   mestimator: int, mestimator_scale: float) -> None:
    """The options the library would refuse with PO_EINVAL, refused here with a message
    naming the option and its value."""
    def bad(name: str, rule: str, value: Any) -> None:
        raise InvalidArgumentError(f"{name}: must be {rule}, got {value!r}", 1)

    if not (float(threshold) > 0 and np.isfinite(float(threshold))):
        bad("threshold", "> 0 and finite", threshold)
    if not 0 < float(confidence) < 1:
        bad("confidence", "in (0, 1)", confidence)
    if int(max_iterations) < 0:
        bad("max_iterations", "≥ 0 (0: the automatic cap)", max_iterations)
    if int(scoring) not in (SCORE_MSAC, SCORE_RANSAC, SCORE_LMEDS):
        bad("scoring", "SCORE_MSAC (0), SCORE_RANSAC (1) or SCORE_LMEDS (2)", scoring)
    if int(mestimator) not in (MEST_NONE, MEST_HUBER, MEST_CAUCHY, MEST_TUKEY):
        bad("mestimator", "one of MEST_NONE, MEST_HUBER, MEST_CAUCHY, MEST_TUKEY (0..3)",
            mestimator)
    if not (float(mestimator_scale) >= 0 and np.isfinite(float(mestimator_scale))):
        bad("mestimator_scale", "≥ 0 and finite (0: 3·threshold)", mestimator_scale)


def _check_refine(what: str, name: str, n: int, need: int, solver: str, mestimator: int,
                  c: float, iterations: int) -> None:
    """The arguments of a refine_* the library would refuse, refused with their names."""
    msg = too_few(name, n, need, solver)
    if msg:
        raise TooFewError(f"{what}: {msg}", 3)
    if int(mestimator) not in (MEST_NONE, MEST_HUBER, MEST_CAUCHY, MEST_TUKEY):
        raise InvalidArgumentError(f"{what}: mestimator: must be one of MEST_NONE, MEST_HUBER, "
                                   f"MEST_CAUCHY, MEST_TUKEY (0..3), got {mestimator!r}", 1)
    if not (float(c) > 0 and np.isfinite(float(c))):
        raise InvalidArgumentError(f"{what}: c: must be > 0 and finite, got {c!r}", 1)
    if int(iterations) < 1:
        raise InvalidArgumentError(f"{what}: iterations: must be ≥ 1, got {iterations!r}", 1)


def _info_dict(info: _Info, mask: NDArray[np.uint8]) -> dict[str, Any]:
    """The statistics of a run as the info dict of the module's docstring."""
    return {"inliers": mask.astype(bool), "n_inliers": int(info.n_inliers),
            "iterations": int(info.iterations), "models": int(info.models),
            "local_optimizations": int(info.local_optimizations), "rms": float(info.rms),
            "score": float(info.score), "stop_reason": _STOP.get(info.stop_reason, "unknown"),
            "cap": int(info.cap), "confidence": float(info.confidence)}


def _run(cfun: Callable[..., int], what: str, n: int, args: tuple[Any, ...],
         out: NDArray[np.float64], kw: dict[str, Any],
         named: tuple[tuple[str, NDArray[np.float64]], ...] = (),
         need: tuple[int, str] | None = None) -> dict[str, Any]:
    """Call the robust entry point cfun(*args, options, out, inliers, n_inliers) and return
    the info dict (raises the porient.Error of a failure; named are the point arrays, need
    the minimal sample and its solver, for the messages: "x1: 5 points, the 7-point solver
    needs 7")."""
    if need is not None and named:
        msg = too_few(named[0][0], n, need[0], need[1])
        if msg:
            raise TooFewError(f"{what}: {msg}", 3)
    o, info, keep = _options(n, **kw)
    mask = np.zeros(n, dtype=np.uint8)
    cnt = ctypes.c_size_t(0)
    st = cfun(*args, ctypes.byref(o), ptr(out), mask.ctypes.data_as(ctypes.c_char_p),
              ctypes.byref(cnt))
    del keep
    check(st, what, named)
    return _info_dict(info, mask)


def _kw(threshold: float, seed: int, confidence: float, max_iterations: int, scoring: int,
        local_optimization: bool, mestimator: int, mestimator_scale: float, degeneracy: bool,
        quality: ArrayLike | None,
        progress: Callable[[int, int, int], bool] | None) -> dict[str, Any]:
    """The keyword options of an estimator, as _options takes them."""
    return dict(threshold=threshold, seed=seed, confidence=confidence,
                max_iterations=max_iterations, scoring=scoring,
                local_optimization=local_optimization, mestimator=mestimator,
                mestimator_scale=mestimator_scale, degeneracy=degeneracy, quality=quality,
                progress=progress)


# the options of the four built-in estimators ransac_fundamental, _essential, _dlt and
# _trifocal, the same words in each docstring (_doc.fill); the sampling ones also ransac's
_SAMPLING_OPTIONS = """
seed : int, optional
    Seed of the sampling: the same seed gives bit-identical results.
confidence : float, optional
    Requested probability of having drawn an all-inlier sample, in (0, 1).
max_iterations : int, optional
    Cap on the minimal samples drawn; 0: the automatic cap, sized by the confidence.
scoring : int, optional
    SCORE_MSAC, SCORE_RANSAC or SCORE_LMEDS.
"""
_FINAL_OPTIONS = """
local_optimization : bool, optional
    LO-RANSAC on each new best model.
mestimator : int, optional
    MEST_* of the final IRLS refinement over all observations (MEST_NONE: least squares
    on the inliers only).
mestimator_scale : float, optional
    The M-estimator's constant c, pixels; 0: 3·threshold.
"""
_MATCH_OPTIONS = """
quality : array_like, shape (n,), optional
    Match qualities, larger is better: PROSAC draws from the best matches first. None:
    uniform sampling.
progress : callable, optional
    progress(iteration, bound, inliers), called once per sample with the samples drawn,
    the current bound on them and the best inlier count; returning True cancels the run.
"""
_builtin_doc = fill(sampling_options=_SAMPLING_OPTIONS, final_options=_FINAL_OPTIONS,
                    match_options=_MATCH_OPTIONS)


_c_ransac_f = fn("po_ransac_fundamental", ctypes.c_int, c_size, c_double_p, c_double_p,
                 ctypes.POINTER(_Options), c_double_p, ctypes.c_char_p, _c_size_p)


@_builtin_doc
def ransac_fundamental(x1: ArrayLike, x2: ArrayLike, threshold: float = 1.0, seed: int = 0,
                       confidence: float = 0.999, max_iterations: int = 0,
                       scoring: int = SCORE_MSAC, local_optimization: bool = True,
                       mestimator: int = MEST_TUKEY, mestimator_scale: float = 0.0,
                       degeneracy: bool = True, quality: ArrayLike | None = None,
                       progress: Callable[[int, int, int], bool] | None = None
                       ) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """Robust F (3×3, x1ᵀ F x2 = 0) from (n,2)/(n,3) correspondences: 7-point LO-MSAC with
    DEGENSAC, Sampson distance threshold. Returns (F, info).

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points (pixels) in images 1 and 2, Euclidean or homogeneous;
        row i of x1 corresponds to row i of x2.
    threshold : float, optional
        Inlier threshold on the Sampson distance, pixels; > 0.
    {sampling_options}
    {final_options}
    degeneracy : bool, optional
        DEGENSAC's plane-and-parallax and the checks for repeated points.
    {match_options}

    Returns
    -------
    F : ndarray, shape (3, 3)
        x1ᵀ F x2 = 0 (OpenCV's F is F.T), unit Frobenius norm, entry of largest magnitude
        positive.
    info : dict
        Statistics of the run, with the same keys for every robust estimator (the ransac_*
        functions and ransac):

        - ``inliers``: ndarray of bool, shape (n,), True for an observation within the
          threshold (squared residual ≤ threshold²);
        - ``n_inliers``: int, their count;
        - ``iterations``: int, the minimal samples drawn (≤ cap);
        - ``models``: int, the hypotheses scored;
        - ``local_optimizations``: int, the LO runs;
        - ``rms``: float, the root mean square residual over the inliers, in the units of
          threshold (pixels for the built-in models);
        - ``score``: float, the MSAC cost Σ min(r², t²) over all observations;
        - ``stop_reason``: str, one of "confidence", "max_iterations" (the cap was reached
          below the requested confidence), "cancelled", "no_model", "unconfirmed" (the cap
          was reached after the bound of a best model whose consensus no later sample
          confirmed);
        - ``cap``: int, the cap on the samples in force (max_iterations or the automatic
          one);
        - ``confidence``: float, the confidence reached;
        - ``sigma0``, ``covariance`` (`ransac_fundamental` and `ransac_dlt` only): the
          first-order covariance for σ = 1 px of the returned F, the weighted 8-point of
          the final refit with the M-estimator's weights of F (the inliers' 1 without
          M-estimation; `porient.fundamental_covariance_weighted`, 9×9), of P likewise
          the weighted DLT (`porient.dlt_covariance_weighted`, 12×12), and σ0, which then
          estimates the noise in pixels (σ0² · covariance: the empirical covariance); None
          when the inliers do not determine the model.
        - ``residuals``: ndarray of float, shape (n,), every observation's residual under
          the returned model, inlier or not, in the units of threshold (pixels): for F the
          Sampson distance, for E the Sampson distance under F = K1⁻ᵀ E K2⁻¹, for P the
          reprojection error ‖x − P X‖, for T the transfer error into image 3 (EN (7)),
          for `ransac` √residual(model, i); NaN where an observation has none (a point at
          infinity or on an epipole). ``rms`` is their root mean square over the inliers.
          The values of the tool's ``--residuals FILE``; porient.fundamental_residuals
          etc. compute them for any estimate.

    Raises
    ------
    porient.InvalidArgumentError
        x1 or x2 has another shape, or an option is out of range (threshold ≤ 0,
        confidence outside (0, 1), an unknown scoring or mestimator, mestimator_scale < 0).
    ValueError
        x1 and x2 have different numbers of points, or quality does not have n entries.
    porient.TooFewError
        n < 7.
    porient.NonFiniteError
        A point or a quality is NaN or infinite.
    porient.DegenerateError
        No sample gave an F.
    porient.CancelledError
        progress returned True.
    """
    a, b = points2(x1, "x1"), points2(x2, "x2")
    model, info = _builtin(_c_ransac_f, "ransac_fundamental", (("x1", a), ("x2", b)), (),
                           (3, 3), (7, "the 7-point solver"),
                           _kw(threshold, seed, confidence, max_iterations, scoring,
                               local_optimization, mestimator, mestimator_scale, degeneracy,
                               quality, progress))
    info["residuals"] = fundamental_residuals(model, a, b)
    # σ0 and the covariance of the final refit: its IRLS weights at the returned F (the
    # inliers' 1 without M-estimation)
    w = (_m_weights(mestimator, info["residuals"],
                    mestimator_scale if mestimator_scale > 0 else 3.0 * threshold)
         if mestimator != MEST_NONE else info["inliers"].astype(np.float64))
    info.update(_robust_info("F", a, b, model, info["inliers"], w))  # σ0, covariance
    return model, info


_c_ransac_e = fn("po_ransac_essential", ctypes.c_int, c_size, c_double_p, c_double_p,
                 c_double_p, c_double_p, ctypes.POINTER(_Options), c_double_p, ctypes.c_char_p,
                 _c_size_p)
_c_ransac_p = fn("po_ransac_dlt", ctypes.c_int, c_size, c_double_p, c_double_p,
                 ctypes.POINTER(_Options), c_double_p, ctypes.c_char_p, _c_size_p)
_c_ransac_t = fn("po_ransac_trifocal", ctypes.c_int, c_size, c_double_p, c_double_p, c_double_p,
                 ctypes.POINTER(_Options), c_double_p, ctypes.c_char_p, _c_size_p)


def _same_rows(*named: tuple[str, NDArray[np.float64]]) -> int:
    """The common number of rows of the named point arrays (InvalidArgumentError, a
    ValueError, naming them and their counts if they differ)."""
    return same_rows(*named)


def _builtin(cfun: Callable[..., int], what: str,
             named: tuple[tuple[str, NDArray[np.float64]], ...],
             extra: tuple[tuple[str, NDArray[np.float64]], ...], shape: tuple[int, ...],
             need: tuple[int, str], kw: dict[str, Any]
             ) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """One built-in robust estimate (po_ransac_fundamental, _essential, _dlt, _trifocal):
    cfun(n, the named point arrays, the extra arrays (K1, K2), options, model, inliers,
    n_inliers) run through _run; returns the model in shape and the info dict. The wrappers
    differ only in this table row and in what they add to info."""
    n = _same_rows(*named)
    out = np.empty(int(np.prod(shape)))
    args = (n,) + tuple(ptr(arr) for _, arr in named + extra)
    info = _run(cfun, what, n, args, out, kw, named + extra, need)
    return out.reshape(shape), info


@_builtin_doc
def ransac_essential(x1: ArrayLike, x2: ArrayLike, K1: ArrayLike, K2: ArrayLike,
                     threshold: float = 1.0, seed: int = 0, confidence: float = 0.999,
                     max_iterations: int = 0, scoring: int = SCORE_MSAC,
                     local_optimization: bool = True, mestimator: int = MEST_TUKEY,
                     mestimator_scale: float = 0.0, quality: ArrayLike | None = None,
                     progress: Callable[[int, int, int], bool] | None = None
                     ) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """Robust E (3×3, n1ᵀ E n2 = 0 for n = K⁻¹ x, ‖E‖ = √2) from pixel correspondences and
    the calibrations K1, K2: 5-point LO-MSAC, Sampson threshold in pixels. Returns (E, info).

    The checks for repeated points are always on (there is no degeneracy option).

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points in pixels in images 1 and 2, Euclidean or homogeneous;
        row i of x1 corresponds to row i of x2.
    K1, K2 : array_like, shape (3, 3)
        Calibration matrices of images 1 and 2.
    threshold : float, optional
        Inlier threshold on the Sampson distance under F = K1⁻ᵀ E K2⁻¹, pixels; > 0.
    {sampling_options}
    {final_options}
    {match_options}

    Returns
    -------
    E : ndarray, shape (3, 3)
        n1ᵀ E n2 = 0 for reduced points n = K⁻¹ x (OpenCV's E is E.T), ‖E‖_F = √2, entry of
        largest magnitude positive.
    info : dict
        Statistics of the run: the keys of `ransac_fundamental`'s info (inliers, n_inliers,
        iterations, …, stop_reason, cap, confidence).

    Raises
    ------
    porient.InvalidArgumentError
        A point array has another shape, K1 or K2 is not (3, 3), or an option is out of
        range (threshold ≤ 0, confidence outside (0, 1), an unknown scoring or mestimator,
        mestimator_scale < 0).
    ValueError
        x1 and x2 have different numbers of points, or quality does not have n entries.
    porient.TooFewError
        n < 5.
    porient.NonFiniteError
        A point or a quality is NaN or infinite.
    porient.DegenerateError
        No sample gave an E, or K1 or K2 is singular.
    porient.CancelledError
        progress returned True.
    """
    a, b = points2(x1, "x1"), points2(x2, "x2")
    named = (("x1", a), ("x2", b))
    _same_rows(*named)  # before K1, K2: the message of a count mismatch comes first
    k1, k2 = mat(K1, 3, 3, "K1"), mat(K2, 3, 3, "K2")
    model, info = _builtin(_c_ransac_e, "ransac_essential", named, (("K1", k1), ("K2", k2)),
                           (3, 3), (5, "the 5-point solver"),
                           _kw(threshold, seed, confidence, max_iterations, scoring,
                               local_optimization, mestimator, mestimator_scale, True, quality,
                               progress))
    info["residuals"] = essential_residuals(model, a, b, k1, k2)
    return model, info


@_builtin_doc
def ransac_dlt(x: ArrayLike, X: ArrayLike, threshold: float = 1.0, seed: int = 0,
               confidence: float = 0.999, max_iterations: int = 0, scoring: int = SCORE_MSAC,
               local_optimization: bool = True, mestimator: int = MEST_TUKEY,
               mestimator_scale: float = 0.0, quality: ArrayLike | None = None,
               progress: Callable[[int, int, int], bool] | None = None
               ) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """Robust P (3×4, ‖P‖ = 1) from image points (n,2)/(n,3) and object points (n,3)/(n,4):
    6-point DLT LO-MSAC, reprojection threshold in pixels. Returns (P, info).

    The checks for repeated points are always on (there is no degeneracy option).

    Parameters
    ----------
    x : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Image points (pixels), Euclidean or homogeneous.
    X : array_like, shape (n, 3), (n, 4) or (n, 1, 3)
        Object points, Euclidean or homogeneous; row i of X corresponds to row i of x.
    threshold : float, optional
        Inlier threshold on the reprojection error ‖x − P X‖, pixels; > 0.
    {sampling_options}
    {final_options}
    {match_options}

    Returns
    -------
    P : ndarray, shape (3, 4)
        Projection matrix, ‖P‖_F = 1, sign arbitrary.
    info : dict
        Statistics of the run: the keys of `ransac_fundamental`'s info (inliers, n_inliers,
        iterations, …, stop_reason, cap, confidence).

    Raises
    ------
    porient.InvalidArgumentError
        x or X has another shape, or an option is out of range (threshold ≤ 0, confidence
        outside (0, 1), an unknown scoring or mestimator, mestimator_scale < 0).
    ValueError
        x and X have different numbers of points, or quality does not have n entries.
    porient.TooFewError
        n < 6.
    porient.NonFiniteError
        A point or a quality is NaN or infinite.
    porient.DegenerateError
        No sample gave a P.
    porient.CancelledError
        progress returned True.
    """
    a, b = points2(x, "x"), points3(X, "X")
    model, info = _builtin(_c_ransac_p, "ransac_dlt", (("x", a), ("X", b)), (), (3, 4),
                           (6, "the 6-point DLT"),
                           _kw(threshold, seed, confidence, max_iterations, scoring,
                               local_optimization, mestimator, mestimator_scale, True, quality,
                               progress))
    info["residuals"] = dlt_residuals(model, a, b)
    w = (_m_weights(mestimator, info["residuals"],
                    mestimator_scale if mestimator_scale > 0 else 3.0 * threshold)
         if mestimator != MEST_NONE else info["inliers"].astype(np.float64))
    info.update(_robust_info("P", a, b, model, info["inliers"], w))  # σ0, covariance
    return model, info


@_builtin_doc
def ransac_trifocal(x1: ArrayLike, x2: ArrayLike, x3: ArrayLike, threshold: float = 1.0,
                    seed: int = 0, confidence: float = 0.999, max_iterations: int = 0,
                    scoring: int = SCORE_MSAC, local_optimization: bool = True,
                    mestimator: int = MEST_TUKEY, mestimator_scale: float = 0.0,
                    quality: ArrayLike | None = None,
                    progress: Callable[[int, int, int], bool] | None = None
                    ) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """Robust trifocal tensor (3×3×3, T[i,j,k]) from point triplets: 7-point linear LO-MSAC,
    point-transfer threshold into image 3 in pixels. Returns (T, info).

    The checks for repeated points are always on (there is no degeneracy option).

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points (pixels) in images 1, 2 and 3, Euclidean or homogeneous;
        row i of each corresponds.
    threshold : float, optional
        Inlier threshold on the point transfer error into image 3, pixels; > 0.
    {sampling_options}
    {final_options}
    {match_options}

    Returns
    -------
    T : ndarray, shape (3, 3, 3)
        Trifocal tensor T[i, j, k], unit norm.
    info : dict
        Statistics of the run: the keys of `ransac_fundamental`'s info (inliers, n_inliers,
        iterations, …, stop_reason, cap, confidence).

    Raises
    ------
    porient.InvalidArgumentError
        A point array has another shape, or an option is out of range (threshold ≤ 0,
        confidence outside (0, 1), an unknown scoring or mestimator, mestimator_scale < 0).
    ValueError
        x1, x2, x3 have different numbers of points, or quality does not have n entries.
    porient.TooFewError
        n < 7.
    porient.NonFiniteError
        A point or a quality is NaN or infinite.
    porient.DegenerateError
        No sample gave a T.
    porient.CancelledError
        progress returned True.
    """
    a, b, c = points2(x1, "x1"), points2(x2, "x2"), points2(x3, "x3")
    model, info = _builtin(_c_ransac_t, "ransac_trifocal", (("x1", a), ("x2", b), ("x3", c)),
                           (), (3, 3, 3), (7, "the linear 7-triplet solver"),
                           _kw(threshold, seed, confidence, max_iterations, scoring,
                               local_optimization, mestimator, mestimator_scale, True, quality,
                               progress))
    info["residuals"] = trifocal_residuals(model, a, b, c)
    return model, info


_c_refine_f = fn("po_refine_fundamental", ctypes.c_int, c_size, c_double_p, c_double_p,
                 ctypes.c_int, ctypes.c_double, ctypes.c_int, c_double_p)
_c_refine_e = fn("po_refine_essential", ctypes.c_int, c_size, c_double_p, c_double_p,
                 c_double_p, c_double_p, ctypes.c_int, ctypes.c_double, ctypes.c_int, c_double_p)
_c_refine_p = fn("po_refine_dlt", ctypes.c_int, c_size, c_double_p, c_double_p, ctypes.c_int,
                 ctypes.c_double, ctypes.c_int, c_double_p)
_c_refine_t = fn("po_refine_trifocal", ctypes.c_int, c_size, c_double_p, c_double_p,
                 c_double_p, ctypes.c_int, ctypes.c_double, ctypes.c_int, c_double_p)


def refine_fundamental(x1: ArrayLike, x2: ArrayLike, F: ArrayLike, mestimator: int = MEST_CAUCHY,
                       c: float = 1.0, iterations: int = 20) -> NDArray[np.float64]:
    """M-estimation (IRLS) of F (x1ᵀ F x2 = 0) over all correspondences from the start F.

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points (pixels) in images 1 and 2, Euclidean or homogeneous.
    F : array_like, shape (3, 3)
        The start, x1ᵀ F x2 = 0 (the transpose of OpenCV's).
    mestimator : int, optional
        MEST_HUBER, MEST_CAUCHY or MEST_TUKEY.
    c : float, optional
        The M-estimator's constant on the Sampson distance, pixels; > 0.
    iterations : int, optional
        Most reweighting steps (fewer once the weighted cost no longer decreases); ≥ 1.

    Returns
    -------
    F : ndarray, shape (3, 3)
        The refined F, x1ᵀ F x2 = 0 (a new array; the start is not changed).

    Raises
    ------
    porient.InvalidArgumentError
        A point array or F has another shape, or mestimator, c or iterations is invalid.
    ValueError
        x1 and x2 have different numbers of points.
    porient.TooFewError
        n < 8, or fewer than 8 correspondences of nonzero weight.
    porient.NonFiniteError
        A point or the start is NaN or infinite.
    porient.DegenerateError
        The first refit failed.
    """
    a, b = points2(x1, "x1"), points2(x2, "x2")
    n = _same_rows(("x1", a), ("x2", b))
    out = mat(F, 3, 3, "F").reshape(-1)
    _check_refine("refine_fundamental", "x1", n, 8, "the weighted 8-point refit", mestimator,
                  c, iterations)
    check(_c_refine_f(n, ptr(a), ptr(b), int(mestimator), float(c), int(iterations), ptr(out)),
          "refine_fundamental", (("x1", a), ("x2", b), ("F", out)),
          "fewer than 8 correspondences of nonzero weight")
    return out.reshape(3, 3)


def refine_essential(x1: ArrayLike, x2: ArrayLike, K1: ArrayLike, K2: ArrayLike, E: ArrayLike,
                     mestimator: int = MEST_CAUCHY, c: float = 1.0,
                     iterations: int = 20) -> NDArray[np.float64]:
    """M-estimation of E over all pixel correspondences (Sampson residual in pixels).

    Parameters
    ----------
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points in pixels in images 1 and 2, Euclidean or homogeneous.
    K1, K2 : array_like, shape (3, 3)
        Calibration matrices of images 1 and 2.
    E : array_like, shape (3, 3)
        The start, n1ᵀ E n2 = 0 for n = K⁻¹ x (the transpose of OpenCV's).
    mestimator : int, optional
        MEST_HUBER, MEST_CAUCHY or MEST_TUKEY.
    c : float, optional
        The M-estimator's constant on the Sampson distance, pixels; > 0.
    iterations : int, optional
        Most reweighting steps (fewer once the weighted cost no longer decreases); ≥ 1.

    Returns
    -------
    E : ndarray, shape (3, 3)
        The refined E, n1ᵀ E n2 = 0, ‖E‖_F = √2 (a new array).

    Raises
    ------
    porient.InvalidArgumentError
        A point array, K1, K2 or E has another shape, or mestimator, c or iterations is
        invalid.
    ValueError
        x1 and x2 have different numbers of points.
    porient.TooFewError
        n < 6, or fewer than 6 correspondences of nonzero weight.
    porient.NonFiniteError
        A point or the start is NaN or infinite.
    porient.DegenerateError
        The first refit failed, or K1 or K2 is singular.
    """
    a, b = points2(x1, "x1"), points2(x2, "x2")
    n = _same_rows(("x1", a), ("x2", b))
    k1, k2 = mat(K1, 3, 3, "K1"), mat(K2, 3, 3, "K2")
    out = mat(E, 3, 3, "E").reshape(-1)
    _check_refine("refine_essential", "x1", n, 6, "the weighted linear refit", mestimator, c,
                  iterations)
    check(_c_refine_e(n, ptr(a), ptr(b), ptr(k1), ptr(k2), int(mestimator), float(c),
                      int(iterations), ptr(out)), "refine_essential",
          (("x1", a), ("x2", b), ("K1", k1), ("K2", k2), ("E", out)),
          "fewer than 6 correspondences of nonzero weight")
    return out.reshape(3, 3)


def refine_dlt(x: ArrayLike, X: ArrayLike, P: ArrayLike, mestimator: int = MEST_CAUCHY,
               c: float = 1.0, iterations: int = 20) -> NDArray[np.float64]:
    """M-estimation of P over all correspondences (reprojection residual).

    Parameters
    ----------
    x : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Image points (pixels), Euclidean or homogeneous.
    X : array_like, shape (n, 3), (n, 4) or (n, 1, 3)
        Object points, Euclidean or homogeneous; row i of X corresponds to row i of x.
    P : array_like, shape (3, 4)
        The start.
    mestimator : int, optional
        MEST_HUBER, MEST_CAUCHY or MEST_TUKEY.
    c : float, optional
        The M-estimator's constant on the reprojection error, pixels; > 0.
    iterations : int, optional
        Most reweighting steps (fewer once the weighted cost no longer decreases); ≥ 1.

    Returns
    -------
    P : ndarray, shape (3, 4)
        The refined projection matrix (a new array).

    Raises
    ------
    porient.InvalidArgumentError
        x, X or P has another shape, or mestimator, c or iterations is invalid.
    ValueError
        x and X have different numbers of points.
    porient.TooFewError
        n < 6, or fewer than 6 correspondences of nonzero weight.
    porient.NonFiniteError
        A point or the start is NaN or infinite.
    porient.DegenerateError
        The first refit failed.
    """
    a, b = points2(x, "x"), points3(X, "X")
    n = _same_rows(("x", a), ("X", b))
    out = mat(P, 3, 4, "P").reshape(-1)
    _check_refine("refine_dlt", "x", n, 6, "the weighted DLT", mestimator, c, iterations)
    check(_c_refine_p(n, ptr(a), ptr(b), int(mestimator), float(c), int(iterations), ptr(out)),
          "refine_dlt", (("x", a), ("X", b), ("P", out)),
          "fewer than 6 correspondences of nonzero weight")
    return out.reshape(3, 4)


def refine_trifocal(x1: ArrayLike, x2: ArrayLike, x3: ArrayLike, T: ArrayLike,
                    mestimator: int = MEST_CAUCHY, c: float = 2.0,
                    iterations: int = 20) -> NDArray[np.float64]:
    """M-estimation of the trifocal tensor over all triplets (transfer residual).

    Parameters
    ----------
    x1, x2, x3 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points (pixels) in images 1, 2 and 3, Euclidean or homogeneous.
    T : array_like, 27 elements
        The start, T[i, j, k] (any shape of 27 elements, read in row-major order).
    mestimator : int, optional
        MEST_HUBER, MEST_CAUCHY or MEST_TUKEY.
    c : float, optional
        The M-estimator's constant on the transfer error into image 3, pixels; > 0.
    iterations : int, optional
        Most reweighting steps (fewer once the weighted cost no longer decreases); ≥ 1.

    Returns
    -------
    T : ndarray, shape (3, 3, 3)
        The refined tensor (a new array).

    Raises
    ------
    porient.InvalidArgumentError
        A point array has another shape, or mestimator, c or iterations is invalid.
    ValueError
        T does not have 27 elements, or x1, x2, x3 have different numbers of points.
    porient.TooFewError
        n < 7, or fewer than 7 triplets of nonzero weight.
    porient.NonFiniteError
        A point or the start is NaN or infinite.
    porient.DegenerateError
        The first refit failed.
    """
    a, b, cc = points2(x1, "x1"), points2(x2, "x2"), points2(x3, "x3")
    n = _same_rows(("x1", a), ("x2", b), ("x3", cc))
    out = np.ascontiguousarray(T, dtype=np.float64).reshape(-1).copy()
    if out.size != 27:
        raise InvalidArgumentError(f"T: must have 27 elements (3, 3, 3), got shape "
                                   f"{np.shape(T)}", 1)
    _check_refine("refine_trifocal", "x1", n, 7, "the linear trifocal refit", mestimator, c,
                  iterations)
    check(_c_refine_t(n, ptr(a), ptr(b), ptr(cc), int(mestimator), float(c), int(iterations),
                      ptr(out)), "refine_trifocal", (("x1", a), ("x2", b), ("x3", cc), ("T", out)),
          "fewer than 7 triplets of weight ≥ 0.5")
    return out.reshape(3, 3, 3)


class _PyModel:
    """Adapts Python callables to the C model interface (exceptions count as failures)."""

    def __init__(self, sample_size: int, model_dim: int, max_models: int, min_refit: int,
                 minimal: Callable[[NDArray[np.uintp]], Iterable[ArrayLike]],
                 residual: Callable[[NDArray[np.float64], int], float],
                 refit: Callable[[NDArray[np.uintp], NDArray[np.float64], NDArray[np.float64]],
                                 ArrayLike | None] | None,
                 degenerate: Callable[[NDArray[np.uintp]], bool] | None,
                 residuals: Callable[[NDArray[np.float64], int, int], ArrayLike] | None = None
                 ) -> None:
        self.dim = model_dim
        m = _Model()
        m.size = ctypes.sizeof(_Model)
        m.sample_size, m.model_dim, m.max_models = sample_size, model_dim, max_models
        m.min_refit = min_refit or 0
        self.sample_size, self.max_models = sample_size, max_models

        def c_minimal(_u: Any, idx: Any, out: Any) -> int:
            try:
                models = minimal(np.ctypeslib.as_array(idx, (sample_size,)).copy())
            except Exception:  # noqa: BLE001 — a failing solver yields no model
                return 0
            flat = [np.asarray(mm, dtype=np.float64).reshape(-1) for mm in models]
            k = 0
            for mm in flat[:max_models]:
                if mm.size != model_dim:
                    return 0
                for j in range(model_dim):
                    out[k * model_dim + j] = mm[j]
                k += 1
            return k

        def c_residual(_u: Any, model: Any, i: int) -> float:
            try:
                return float(residual(np.ctypeslib.as_array(model, (model_dim,)).copy(), int(i)))
            except Exception:  # noqa: BLE001
                return float("inf")

        self._cbs: list[Any] = [_MINIMAL(c_minimal), _RESIDUAL(c_residual)]
        m.minimal, m.residual = self._cbs
        # the optional hooks are defined where their callable is known not to be None
        if refit is not None:
            def c_refit(_u: Any, k: int, idx: Any, w: Any, model: Any) -> int:
                try:
                    ii = np.ctypeslib.as_array(idx, (k,)).copy()
                    ww = np.ctypeslib.as_array(w, (k,)).copy() if w else np.ones(k)
                    cur = np.ctypeslib.as_array(model, (model_dim,)).copy()
                    new = refit(ii, ww, cur)
                except Exception:  # noqa: BLE001
                    return 1
                if new is None:
                    return 1
                fit = np.asarray(new, dtype=np.float64).reshape(-1)
                if fit.size != model_dim or not np.all(np.isfinite(fit)):
                    return 1
                for j in range(model_dim):
                    model[j] = fit[j]
                return 0

            self._cbs.append(_REFIT(c_refit))
            m.refit = self._cbs[-1]
        if degenerate is not None:
            def c_degenerate(_u: Any, idx: Any) -> int:
                try:
                    return int(bool(degenerate(np.ctypeslib.as_array(idx, (sample_size,)).copy())))
                except Exception:  # noqa: BLE001
                    return 1

            self._cbs.append(_DEGENERATE(c_degenerate))
            m.degenerate = self._cbs[-1]
        if residuals is not None:
            def c_residuals(_u: Any, model: Any, i0: int, count: int, r2: Any) -> None:
                try:
                    r = np.asarray(residuals(np.ctypeslib.as_array(model, (model_dim,)).copy(),
                                             int(i0), int(count)), dtype=np.float64).reshape(-1)
                    if r.size != count:
                        raise ValueError("residuals must return count values")
                except Exception:  # noqa: BLE001 — outliers, as c_residual's failures
                    r = np.full(count, np.inf)
                np.ctypeslib.as_array(r2, (count,))[:] = r

            self._cbs.append(_RESIDUALS(c_residuals))
            m.residuals = self._cbs[-1]
        self.model = m


@fill(sampling_options=_SAMPLING_OPTIONS)
def ransac(n: int, sample_size: int, model_dim: int,
           minimal: Callable[[NDArray[np.uintp]], Iterable[ArrayLike]],
           residual: Callable[[NDArray[np.float64], int], float],
           refit: Callable[[NDArray[np.uintp], NDArray[np.float64], NDArray[np.float64]],
                           ArrayLike | None] | None = None,
           degenerate: Callable[[NDArray[np.uintp]], bool] | None = None,
           max_models: int = 1, min_refit: int = 0, threshold: float = 1.0, seed: int = 0,
           confidence: float = 0.999, max_iterations: int = 0, scoring: int = SCORE_MSAC,
           local_optimization: bool = True, mestimator: int = MEST_TUKEY,
           mestimator_scale: float = 0.0, quality: ArrayLike | None = None,
           progress: Callable[[int, int, int], bool] | None = None,
           residuals: Callable[[NDArray[np.float64], int, int], ArrayLike] | None = None
           ) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """The generic engine over a model of Python callables (the plug-in point):
    minimal(idx) -> list of models (each model_dim values), residual(model, i) -> squared
    residual (threshold² units), optional refit(idx, w, current) -> model or None, optional
    degenerate(idx) -> bool, optional residuals(model, i0, count) -> the count squared
    residuals of observations i0..i0+count−1 at once (the batch hook: the same values as
    residual, one call per up to 64 observations in the scoring passes). Returns
    (model, info).

    Observations are the indices 0..n−1 into the caller's data; idx arguments are ndarrays of
    uintp (size_t), models ndarrays of model_dim float64 values (copies: the callables may
    keep them). An exception in a callable counts as a failure: no model from minimal, an
    outlier (inf) from residual and residuals, a failed refit, a degenerate sample.

    Parameters
    ----------
    n : int
        Number of observations.
    sample_size : int
        Observations in a minimal sample, 1..64.
    model_dim : int
        Values per model, 1..256.
    minimal : callable
        minimal(idx) -> the models of the minimal sample idx (shape (sample_size,)): an
        iterable of up to max_models array_likes of model_dim values each (empty: none).
    residual : callable
        residual(model, i) -> float, the squared residual of observation i, in threshold²
        units (NaN counts as an outlier).
    refit : callable, optional
        refit(idx, w, current) -> model or None: the weighted non-minimal estimate from the
        k ≥ min_refit observations idx (shape (k,)) with weights w (shape (k,)), current the
        model so far; None: failure. Without it, local optimisation and the M-estimator are
        skipped.
    degenerate : callable, optional
        degenerate(idx) -> True if the minimal sample idx is degenerate (it is skipped).
    max_models : int, optional
        The most models minimal returns, 1..64 (more are ignored).
    min_refit : int, optional
        The fewest observations refit accepts (≥ sample_size); 0: sample_size.
    threshold : float, optional
        Inlier threshold: residual ≤ threshold² is an inlier; > 0.
    {sampling_options}
    local_optimization : bool, optional
        LO-RANSAC on each new best model (needs refit).
    mestimator : int, optional
        MEST_* of the final IRLS refinement over all observations (MEST_NONE: least squares
        on the inliers only; needs refit).
    mestimator_scale : float, optional
        The M-estimator's constant c, in the units of threshold; 0: 3·threshold.
    quality : array_like, shape (n,), optional
        Observation qualities, larger is better: PROSAC draws from the best first. None:
        uniform sampling.
    progress : callable, optional
        progress(iteration, bound, inliers), called once per sample with the samples drawn,
        the current bound on them and the best inlier count; returning True cancels the run.
    residuals : callable, optional
        residuals(model, i0, count) -> array_like of the count squared residuals of
        observations i0..i0+count−1, the values residual gives (count ≤ 64); None: residual
        alone.

    Returns
    -------
    model : ndarray, shape (model_dim,)
        The best model after local optimisation and the final refinement.
    info : dict
        Statistics of the run: the keys of `ransac_fundamental`'s info (inliers, n_inliers,
        iterations, …, stop_reason, cap, confidence).

    Raises
    ------
    porient.InvalidArgumentError
        sample_size, model_dim, max_models or min_refit is out of range, or an option is
        (threshold ≤ 0, confidence outside (0, 1), an unknown scoring or mestimator,
        mestimator_scale < 0).
    ValueError
        quality does not have n entries.
    porient.TooFewError
        n < sample_size.
    porient.NonFiniteError
        A quality is NaN or infinite.
    porient.DegenerateError
        No sample gave a model.
    porient.CancelledError
        progress returned True.
    """
    pm = _PyModel(sample_size, model_dim, max_models, min_refit, minimal, residual, refit,
                  degenerate, residuals)
    out = np.empty(model_dim)
    info = _run(lambda *a: _c_ransac(ctypes.byref(pm.model), None, *a), "ransac", int(n),
                (int(n),), out,
                _kw(threshold, seed, confidence, max_iterations, scoring, local_optimization,
                    mestimator, mestimator_scale, True, quality, progress))
    info["residuals"] = _own_residuals(residual, residuals, out, int(n))
    return out, info


def _own_residuals(residual: Callable[[NDArray[np.float64], int], float],
                   residuals: Callable[[NDArray[np.float64], int, int], ArrayLike] | None,
                   model: NDArray[np.float64], n: int) -> NDArray[np.float64]:
    """√ of the caller's squared residuals of the final model, per observation (in the
    units of threshold); inf where the callable fails, as the engine counts it."""
    r2 = np.full(n, np.inf)
    if residuals is not None:
        for i0 in range(0, n, 64):
            k = min(64, n - i0)
            try:
                v = np.asarray(residuals(model.copy(), i0, k), dtype=np.float64).reshape(-1)
                if v.size == k:
                    r2[i0:i0 + k] = v
            except Exception:  # noqa: BLE001 — outliers, as in the run
                pass
    else:
        for i in range(n):
            try:
                r2[i] = float(residual(model.copy(), i))
            except Exception:  # noqa: BLE001
                pass
    with np.errstate(invalid="ignore"):
        return np.sqrt(r2)


_c_ws_size = fn("po_robust_workspace_size", c_size, ctypes.POINTER(_Model), c_size)


def workspace_size(n: int, sample_size: int | None = None, model_dim: int | None = None,
                   max_models: int = 1) -> int:
    """Bytes of workspace a robust run over n observations needs: for the built-in models
    (no arguments) or for a caller's model of that sample size, dimension and number of
    models per sample (po_robust_workspace_size).

    Parameters
    ----------
    n : int
        Number of observations.
    sample_size : int, optional
        Observations in a minimal sample of the caller's model; None: the built-in models.
    model_dim : int, optional
        Values per model of the caller's model (required with sample_size).
    max_models : int, optional
        The most models its minimal solver returns per sample.

    Returns
    -------
    int
        Bytes; 0 for an invalid model, or when the workspace of n observations would not fit
        in size_t.

    Raises
    ------
    TypeError
        sample_size is given without model_dim.
    """
    if sample_size is None:
        return int(_c_ws_size(None, int(n)))
    if model_dim is None:
        raise TypeError("workspace_size: model_dim is required with sample_size")
    pm = _PyModel(int(sample_size), int(model_dim), int(max_models), 0, lambda idx: [],
                  lambda model, i: 0.0, None, None)  # the size depends on the shape only
    return int(_c_ws_size(ctypes.byref(pm.model), int(n)))


def robust_refine(n: int, model_dim: int,
                  residual: Callable[[NDArray[np.float64], int], float],
                  refit: Callable[[NDArray[np.uintp], NDArray[np.float64], NDArray[np.float64]],
                                  ArrayLike | None],
                  start: ArrayLike, mestimator: int = MEST_TUKEY, c: float = 1.0,
                  iterations: int = 10, sample_size: int = 1, min_refit: int = 0,
                  residuals: Callable[[NDArray[np.float64], int, int], ArrayLike] | None = None
                  ) -> NDArray[np.float64]:
    """M-estimator IRLS over all n observations of a Python model (see ransac), from start.

    Parameters
    ----------
    n : int
        Number of observations.
    model_dim : int
        Values per model, 1..256.
    residual : callable
        residual(model, i) -> float, the squared residual of observation i (as in ransac).
    refit : callable
        refit(idx, w, current) -> model or None, the weighted estimate (as in ransac).
    start : array_like, model_dim values
        The start model.
    mestimator : int, optional
        MEST_HUBER, MEST_CAUCHY or MEST_TUKEY.
    c : float, optional
        The M-estimator's constant, in the units of sqrt(residual); > 0.
    iterations : int, optional
        Most reweighting steps (fewer once the weighted cost no longer decreases); ≥ 1.
    sample_size : int, optional
        The model's minimal sample size (the default of min_refit).
    min_refit : int, optional
        The fewest observations refit accepts (≥ sample_size); 0: sample_size.
    residuals : callable, optional
        residuals(model, i0, count) -> the count squared residuals at once (as in ransac).

    Returns
    -------
    model : ndarray, shape (model_dim,)
        The refined model (a new array).

    Raises
    ------
    ValueError
        start does not have model_dim values.
    porient.InvalidArgumentError
        model_dim, sample_size or min_refit is out of range, or mestimator, c or iterations
        is invalid.
    porient.TooFewError
        n < min_refit, or fewer than min_refit observations of nonzero weight.
    porient.NonFiniteError
        start is NaN or infinite.
    porient.DegenerateError
        The first refit failed.
    """
    pm = _PyModel(sample_size, model_dim, 1, min_refit, lambda idx: [], residual, refit, None,
                  residuals)
    m = np.ascontiguousarray(start, dtype=np.float64).reshape(-1).copy()
    if m.size != model_dim:
        raise ValueError(f"start must have {model_dim} values")
    check(_c_refine(ctypes.byref(pm.model), None, int(n), int(mestimator), float(c),
                    int(iterations), None, 0, ptr(m)), "robust_refine")
    return m
