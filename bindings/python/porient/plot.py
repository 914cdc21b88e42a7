"""Pictures of an orientation and its residuals (matplotlib; ``pip install "porient[plot]"``).

matplotlib is an optional dependency: it is imported on the first call of a function of this
module, not by ``import porient`` or ``import porient.plot``. Each function draws one picture
of an estimate and the observations it came from and returns the matplotlib ``Figure`` (save
it with ``fig.savefig("name.png")``; in a script without a display, select the Agg backend
first: ``matplotlib.use("Agg")``). Pass ``ax`` to draw into an axes of your own figure.

The residuals are computed here from the estimate by the binding's own functions
(`porient.project_points`, `porient.epipolar_line1` / `porient.epipolar_line2`,
`porient.trifocal_transfer`), with the conventions of the library: image points in pixels,
x to the right, y down (the picture puts y = 0 at the top), x1ᵀ F x2 = 0, T(i,j,k).

- `resection_residuals`: residual vectors of a resection (DLT camera and points) over the
  image frame, scaled, with a scale bar.
- `residual_histogram`: normalised residuals against the χ (Rayleigh for two dimensions) or
  χ² density they follow for Gaussian noise of standard deviation σ per coordinate.
- `epipolar_lines`: epipolar lines of an image pair through both images, inliers and outliers
  of a robust estimate in two colours.
- `transfer_errors`: point-transfer errors of a trifocal tensor over the frame of image 3.
- `cameras_3d`: cameras (centre and viewing pyramid) and object points in 3D.

Example (tools/make-pictures.py draws these from the bundled VGG data)::

    import matplotlib
    matplotlib.use("Agg")
    import porient, porient.plot

    P, info = porient.ransac_dlt(x, X, threshold=2.0)
    fig = porient.plot.resection_residuals(P, x, X, info["inliers"], image_size=(768, 576))
    fig.savefig("residuals.png")
    h = porient.project_points(P, X)
    r = x - h[:, :2] / h[:, 2:]                      # (n,2): two degrees of freedom each
    porient.plot.residual_histogram(r[info["inliers"]]).savefig("histogram.png")
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._lib import Error, InvalidArgumentError, NonFiniteError, mat, points2, points3
from .one_image import decompose_krx, project_points
from .three_images import trifocal_transfer
from .two_images import epipolar_line1, epipolar_line2, sampson_distance

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "resection_residuals", "residual_histogram", "epipolar_lines", "transfer_errors",
    "cameras_3d",
]

INLIER_COLOUR = "tab:blue"
OUTLIER_COLOUR = "tab:red"


def _pyplot() -> Any:
    """matplotlib.pyplot, imported on first use (ImportError that says how to install)."""
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - the tests have matplotlib
        raise ImportError("porient.plot needs matplotlib: pip install 'porient[plot]' "
                          "(or pip install matplotlib)") from e
    return plt


def _axes(ax: Axes | None, figsize: tuple[float, float], **kw: Any) -> tuple[Figure, Any]:
    """(figure, axes): a new figure with one axes, or ax and the figure it is in."""
    if ax is None:
        fig = _pyplot().figure(figsize=figsize, layout="constrained")
        return fig, fig.add_subplot(**kw)
    return ax.get_figure(root=True), ax  # type: ignore[return-value]


def _euclidean(x: ArrayLike, name: str) -> NDArray[np.float64]:
    """(n,2) Euclidean image points of (n,2) / (n,3) / (n,1,2) points, n ≥ 1, finite."""
    h = points2(x, name)
    if h.shape[0] == 0:
        raise InvalidArgumentError(f"{name}: no points", 1)
    e = h[:, :2] / h[:, 2:]
    if not np.isfinite(e).all():
        raise NonFiniteError(f"{name}: a point is NaN, infinite or at infinity", 2)
    return e


def _mask(inliers: ArrayLike | None, n: int) -> NDArray[np.bool_]:
    """The inlier flags as an (n,) bool array (all True for None)."""
    if inliers is None:
        return np.ones(n, dtype=bool)
    m = np.asarray(inliers).reshape(-1).astype(bool)
    if m.shape[0] != n:
        raise InvalidArgumentError(f"inliers: {m.shape[0]} flags for {n} observations", 1)
    return m


def _nice(v: float) -> float:
    """The largest of 1, 2, 5 times a power of ten that is ≤ v (v > 0): round numbers for
    the vector scale and the scale bar."""
    e = math.floor(math.log10(v))
    for m in (5.0, 2.0, 1.0):
        if m * 10.0 ** e <= v * (1 + 1e-12):
            return m * 10.0 ** e
    return 10.0 ** e  # pragma: no cover


def _frame(points: NDArray[np.float64], image_size: Sequence[float] | None
           ) -> tuple[float, float, float, float, bool]:
    """(x0, y0, x1, y1, is_image): the image frame (0, 0)–(w, h), or without image_size the
    bounding box of the points."""
    if image_size is not None:
        w, h = (float(v) for v in image_size)
        if not (w > 0 and h > 0):
            raise InvalidArgumentError(f"image_size: must be (width, height) > 0, got "
                                       f"{tuple(image_size)}", 1)
        return 0.0, 0.0, w, h, True
    lo, hi = points.min(axis=0), points.max(axis=0)
    pad = 0.02 * float(max(hi - lo)) if points.shape[0] > 1 else 1.0
    return float(lo[0] - pad), float(lo[1] - pad), float(hi[0] + pad), float(hi[1] + pad), False


def _image_axes(ax: Any, frame: tuple[float, float, float, float, bool], unit: str) -> None:
    """The frame as a rectangle, y down (the image's convention), equal scales."""
    x0, y0, x1, y1, is_image = frame
    from matplotlib.patches import Rectangle
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="0.3",
                           linestyle="-" if is_image else ":", linewidth=1.0))
    m = 0.03 * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - m, x1 + m)
    ax.set_ylim(y1 + m, y0 - m)  # y down
    ax.set_aspect("equal")
    ax.set_xlabel(f"x [{unit}]")
    ax.set_ylabel(f"y [{unit}]")


def _vector_field(ax: Any, at: NDArray[np.float64], r: NDArray[np.float64],
                  inl: NDArray[np.bool_], frame: tuple[float, float, float, float, bool],
                  scale: float | None, unit: str) -> float:
    """Residual vectors r drawn at the points at, scaled so that the large ones (95th
    percentile of the inliers' lengths) are about 6% of the frame's diagonal (or by scale),
    with a scale bar; returns the scale."""
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar
    _image_axes(ax, frame, unit)
    length = np.hypot(r[:, 0], r[:, 1])
    ref = float(np.percentile(length[inl], 95)) if inl.any() else float(length.max())
    diag = math.hypot(frame[2] - frame[0], frame[3] - frame[1])
    if scale is None:
        scale = _nice(0.06 * diag / ref) if ref > 0 else 1.0
    elif not (scale > 0 and math.isfinite(scale)):
        raise InvalidArgumentError(f"scale: must be > 0, got {scale}", 1)
    for sel, colour, what in ((inl, INLIER_COLOUR, "inliers"), (~inl, OUTLIER_COLOUR,
                                                                "outliers")):
        if not sel.any():
            continue
        label = f"{what} ({int(sel.sum())})" if (~inl).any() else f"residuals ({len(r)})"
        # angles="xy", scale_units="xy": an arrow from (x, y) to (x + s u, y + s v) in data
        # coordinates, right on the y-down axis
        ax.quiver(at[sel, 0], at[sel, 1], r[sel, 0], r[sel, 1], angles="xy",
                  scale_units="xy", scale=1.0 / scale, color=colour, width=0.0025,
                  headwidth=3.5, headlength=4.0, headaxislength=3.5, label=label)
    ax.plot(at[:, 0], at[:, 1], linestyle="none", marker=".", markersize=1.5, color="0.25")
    bar = _nice(ref) if ref > 0 else 1.0
    ax.add_artist(AnchoredSizeBar(ax.transData, bar * scale, f"{bar:g} {unit}", "lower right",
                                  pad=0.4, borderpad=0.6, sep=4, frameon=True,
                                  size_vertical=0.004 * diag, color="black"))
    ax.legend(loc="upper right", fontsize="small", framealpha=0.8)
    return scale


def _rms(r: NDArray[np.float64]) -> float:
    return float(np.sqrt(np.mean(np.sum(r * r, axis=1)))) if r.size else float("nan")


def resection_residuals(P: ArrayLike, x: ArrayLike, X: ArrayLike,
                        inliers: ArrayLike | None = None,
                        image_size: Sequence[float] | None = None, scale: float | None = None,
                        unit: str = "px", ax: Axes | None = None) -> Figure:
    """Residual vectors of a resection over the image frame: x − x̂ with x̂ = P X, drawn at
    x̂, scaled, with a scale bar.

    Parameters
    ----------
    P : array_like, shape (3, 4)
        The estimated projection matrix (e.g. of `porient.dlt` or `porient.ransac_dlt`).
    x : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        The observed image points, pixels (x right, y down).
    X : array_like, shape (n, 3), (n, 4) or (n, 1, 3)
        The object points; row i of X belongs to row i of x.
    inliers : array_like of bool, shape (n,), optional
        Inlier flags (``info["inliers"]`` of a robust estimate): outliers are drawn in red
        and left out of the automatic scale and the RMS. None: all are inliers.
    image_size : (float, float), optional
        (width, height) of the image in pixels: the frame drawn. None: the points' extent.
    scale : float, optional
        The vectors' magnification. None: a round number that draws the longer inlier
        residuals (95th percentile) at about 6% of the frame's diagonal.
    unit : str, optional
        The unit of the image coordinates, for the labels.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into. None: a new figure.

    Returns
    -------
    fig : matplotlib.figure.Figure
        The figure: one axes, y down, one quiver (arrow set) for the inliers and one for the
        outliers if there are any, an anchored scale bar labelled with its length in `unit`.

    Raises
    ------
    porient.InvalidArgumentError
        P is not (3, 4), x or X has another shape, their row counts or the number of
        inlier flags differ, image_size or scale is not positive.
    porient.NonFiniteError
        A point is NaN, infinite or at infinity (or projects there).
    ImportError
        matplotlib is not installed.
    """
    P = mat(P, 3, 4, "P")
    xe, Xh = _euclidean(x, "x"), points3(X, "X")
    if xe.shape[0] != Xh.shape[0]:
        raise InvalidArgumentError(f"x: {xe.shape[0]} points, X: {Xh.shape[0]}", 1)
    proj = _euclidean(project_points(P, Xh), "P X")
    r = xe - proj
    inl = _mask(inliers, len(r))
    fig, ax = _axes(ax, (7.0, 5.8))
    s = _vector_field(ax, proj, r, inl, _frame(xe, image_size), scale, unit)
    ax.set_title(f"resection: {len(r)} points, RMS {_rms(r[inl]):.3g} {unit}"
                 f"{' (inliers)' if (~inl).any() else ''}, vectors ×{s:g}")
    return fig


def _chi_pdf(z: NDArray[np.float64], k: int) -> NDArray[np.float64]:
    """Density of the χ distribution with k degrees of freedom (k = 2: Rayleigh, k = 1: the
    half-normal): the length of a k-vector of standard normal coordinates."""
    z = np.maximum(z, 1e-300)
    return np.exp((k - 1) * np.log(z) - 0.5 * z * z - (0.5 * k - 1) * math.log(2.0)
                  - math.lgamma(0.5 * k))


def _chi2_pdf(y: NDArray[np.float64], k: int) -> NDArray[np.float64]:
    """Density of χ²(k): the squared length of k standard normal coordinates."""
    y = np.maximum(y, 1e-300)
    return np.exp((0.5 * k - 1) * np.log(y) - 0.5 * y - 0.5 * k * math.log(2.0)
                  - math.lgamma(0.5 * k))


def _chi_quantile(p: float, k: int) -> float:
    """The p-quantile of χ_k, from its density integrated on a fine grid (no scipy)."""
    z = np.linspace(0.0, math.sqrt(k) + 12.0, 20001)
    f = _chi_pdf(z, k)
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(z))])
    return float(np.interp(p, cdf / cdf[-1], z))


def residual_histogram(residuals: ArrayLike, dof: int | None = None, sigma: float | None = None,
                       kind: str = "rayleigh", bins: int = 30, unit: str = "px",
                       ax: Axes | None = None) -> Figure:
    """Histogram of normalised residuals against the density they follow for Gaussian noise.

    A residual of k components, each normal with standard deviation σ, has a length |r| / σ
    distributed as χ_k (kind "rayleigh": the Rayleigh distribution for k = 2, the half-normal
    for k = 1) and a squared length |r|² / σ² as χ²(k) (kind "chi2"). The bars are scaled so
    that their area is the fraction of residuals they hold (residuals beyond the axis are
    counted in the legend): where bars and curve differ, the noise is not that Gaussian.

    Parameters
    ----------
    residuals : array_like, shape (n,) or (n, k)
        Residual vectors (rows, e.g. x − P X of a resection: k = 2), or signed or unsigned
        scalar residuals (e.g. `porient.sampson_distance`: k = 1).
    dof : int, optional
        Degrees of freedom k of one residual. None: the number of columns, 1 for (n,).
    sigma : float, optional
        The standard deviation of one coordinate, in `unit`. None: estimated from the median
        length, σ̂ = median |r| / median of χ_k, which outliers hardly move.
    kind : {"rayleigh", "chi2"}, optional
        Histogram of |r| / σ against χ_k, or of |r|² / σ² against χ²(k).
    bins : int, optional
        Number of bars, ≥ 1.
    unit : str, optional
        The unit of the residuals, for the labels.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into. None: a new figure.

    Returns
    -------
    fig : matplotlib.figure.Figure
        The figure: one axes with `bins` bars and one line, the expected density.

    Raises
    ------
    porient.InvalidArgumentError
        residuals is empty, not 1-D or 2-D, or has a NaN or infinite entry; dof, sigma or
        bins is not positive; kind is another word.
    ImportError
        matplotlib is not installed.
    """
    a = np.asarray(residuals, dtype=np.float64)
    if a.ndim not in (1, 2) or a.size == 0:
        raise InvalidArgumentError(f"residuals: must be (n,) or (n,k) with n > 0, got shape "
                                   f"{a.shape}", 1)
    if not np.isfinite(a).all():
        raise InvalidArgumentError("residuals: has a NaN or infinite entry", 1)
    length = np.abs(a) if a.ndim == 1 else np.sqrt(np.sum(a * a, axis=1))
    k = dof if dof is not None else (1 if a.ndim == 1 else a.shape[1])
    if k < 1:
        raise InvalidArgumentError(f"dof: must be ≥ 1, got {k}", 1)
    if kind not in ("rayleigh", "chi2"):
        raise InvalidArgumentError(f"kind: must be 'rayleigh' or 'chi2', got {kind!r}", 1)
    if bins < 1:
        raise InvalidArgumentError(f"bins: must be ≥ 1, got {bins}", 1)
    if sigma is None:
        given = "from the median"
        sigma = float(np.median(length)) / _chi_quantile(0.5, k)
        if not sigma > 0:
            raise InvalidArgumentError("residuals: the median length is 0, give sigma", 1)
    elif not (sigma > 0 and math.isfinite(sigma)):
        raise InvalidArgumentError(f"sigma: must be > 0, got {sigma}", 1)
    else:
        given = "given"
    z = length / sigma
    top = _chi_quantile(0.999, k)
    if kind == "chi2":
        z, top = z * z, top * top
    zmax = max(top, float(np.quantile(z, 0.98)))
    inside = z[z <= zmax]
    n = len(z)
    fig, ax = _axes(ax, (6.4, 4.2))
    width = zmax / bins
    ax.hist(inside, bins=np.linspace(0.0, zmax, bins + 1).tolist(),
            weights=np.full(len(inside), 1.0 / (n * width)), color="tab:blue", alpha=0.6,
            edgecolor="white", linewidth=0.5,
            label=f"{n} residuals" + (f" ({n - len(inside)} beyond {zmax:.3g})"
                                      if len(inside) < n else ""))
    g = np.linspace(zmax / 400.0, zmax, 400)
    if kind == "chi2":
        curve = _chi2_pdf(g, k)
        ax.plot(g, curve, color="black", label=f"χ²({k}) density")
        ax.set_xlabel(f"squared normalised residual |r|² / σ²  (σ = {sigma:.3g} {unit}, "
                      f"{given})")
    else:
        name = {1: "half-normal", 2: "Rayleigh"}.get(k, f"χ with {k} degrees of freedom")
        curve = _chi_pdf(g, k)
        ax.plot(g, curve, color="black", label=f"{name} density")
        ax.set_xlabel(f"normalised residual |r| / σ  (σ = {sigma:.3g} {unit}, {given})")
    heights = np.histogram(inside, bins=np.linspace(0.0, zmax, bins + 1))[0] / (n * width)
    # the whole curve in view, except χ²(1)'s pole at 0
    peak = float(curve.max()) if not (kind == "chi2" and k == 1) else 0.0
    ax.set_ylim(0.0, 1.15 * max(float(heights.max()), peak))
    ax.set_xlim(0.0, zmax)
    ax.set_ylabel("density")
    ax.set_title(f"normalised residuals, {k} degree{'s' if k > 1 else ''} of freedom each")
    ax.legend(fontsize="small")
    return fig


def _clip_line(l: NDArray[np.float64], frame: tuple[float, float, float, float, bool]
               ) -> NDArray[np.float64] | None:
    """The segment of the line l (a x + b y + c = 0) inside the frame, (2,2), or None."""
    x0, y0, x1, y1 = frame[:4]
    a, b, c = l
    hits = []
    if abs(b) > 0:  # crossings with the vertical edges
        for x in (x0, x1):
            y = -(a * x + c) / b
            if y0 <= y <= y1:
                hits.append((x, y))
    if abs(a) > 0:  # and with the horizontal ones
        for y in (y0, y1):
            x = -(b * y + c) / a
            if x0 <= x <= x1:
                hits.append((x, y))
    if len(hits) < 2:
        return None
    h = np.array(hits)
    # the two crossings farthest apart (a corner may be hit twice)
    d = np.sum((h[:, None, :] - h[None, :, :]) ** 2, axis=2)
    i, j = np.unravel_index(int(np.argmax(d)), d.shape)
    return None if d[i, j] == 0 else h[[i, j]]


def _line_subset(n: int, max_lines: int | None) -> NDArray[np.intp]:
    """Indices of the lines drawn: all, or max_lines spread evenly over the n."""
    if max_lines is None or n <= max_lines:
        return np.arange(n)
    if max_lines < 1:
        raise InvalidArgumentError(f"max_lines: must be ≥ 1, got {max_lines}", 1)
    return np.unique(np.round(np.linspace(0, n - 1, max_lines)).astype(np.intp))


def _epipolar_panel(ax: Any, pts: NDArray[np.float64], lines: NDArray[np.float64],
                    inl: NDArray[np.bool_], which: NDArray[np.intp],
                    frame: tuple[float, float, float, float, bool], title: str,
                    unit: str) -> int:
    """One image: its points and the epipolar lines `which` of the other image's points,
    clipped to the frame; returns the number of lines drawn."""
    from matplotlib.collections import LineCollection
    _image_axes(ax, frame, unit)
    drawn = 0
    for sel, colour, style, what in ((inl, INLIER_COLOUR, "-", "inliers"),
                                     (~inl, OUTLIER_COLOUR, "--", "outliers")):
        segs = [s for s in (_clip_line(lines[i], frame) for i in which if sel[i])
                if s is not None]
        if segs:
            ax.add_collection(LineCollection(segs, colors=colour, linewidths=0.7,
                                             linestyles=style, alpha=0.8,
                                             label=f"epipolar line of an {what[:-1]}"))
            drawn += len(segs)
        if sel.any():
            ax.plot(pts[sel, 0], pts[sel, 1], linestyle="none",
                    marker="o" if what == "inliers" else "x", markersize=2.5,
                    color=colour, label=f"{what} ({int(sel.sum())})")
    ax.set_title(title, fontsize="medium")
    return drawn


def epipolar_lines(F: ArrayLike, x1: ArrayLike, x2: ArrayLike, inliers: ArrayLike | None = None,
                   image_size: Sequence[float] | None = None,
                   image_size2: Sequence[float] | None = None, max_lines: int | None = 40,
                   unit: str = "px", axes: Sequence[Axes] | None = None) -> Figure:
    """Epipolar lines of an image pair: in image 1 the lines F x2 of the points of image 2,
    in image 2 the lines Fᵀ x1 of the points of image 1, with the points; inliers blue and
    solid, outliers red and dashed.

    A correct F puts each inlier on the line of its partner; an outlier lies off its line.

    Parameters
    ----------
    F : array_like, shape (3, 3)
        Fundamental matrix with x1ᵀ F x2 = 0 (the transpose of OpenCV's), any scale.
    x1, x2 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points (pixels) of images 1 and 2; row i of x1 corresponds to
        row i of x2.
    inliers : array_like of bool, shape (n,), optional
        Inlier flags (``info["inliers"]`` of `porient.ransac_fundamental`). None: all.
    image_size, image_size2 : (float, float), optional
        (width, height) of images 1 and 2 in pixels (image_size2 defaults to image_size).
        None: the extent of the points.
    max_lines : int, optional
        At most this many lines per image, spread evenly over the correspondences (every
        point is drawn). None: all lines.
    unit : str, optional
        The unit of the image coordinates, for the labels.
    axes : sequence of two matplotlib.axes.Axes, optional
        Axes for images 1 and 2. None: a new figure with two side by side.

    Returns
    -------
    fig : matplotlib.figure.Figure
        The figure: two axes, in each a line collection of the inliers' lines and one of the
        outliers' (those crossing the frame), the points as markers.

    Raises
    ------
    porient.InvalidArgumentError
        F is not (3, 3), x1 or x2 has another shape, their row counts or the number of
        inlier flags differ, image_size is not positive, max_lines < 1.
    porient.NonFiniteError
        An input has a NaN or infinite entry, or a point is at infinity.
    ImportError
        matplotlib is not installed.
    """
    F = mat(F, 3, 3, "F")
    p1, p2 = _euclidean(x1, "x1"), _euclidean(x2, "x2")
    if p1.shape != p2.shape:
        raise InvalidArgumentError(f"x1: {p1.shape[0]} points, x2: {p2.shape[0]}", 1)
    n = p1.shape[0]
    inl = _mask(inliers, n)
    which = _line_subset(n, max_lines)
    l1, l2 = epipolar_line1(F, p2), epipolar_line2(F, p1)
    if axes is None:
        fig = _pyplot().figure(figsize=(12.0, 5.6), layout="constrained")
        ax1, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    else:
        if len(axes) != 2:
            raise InvalidArgumentError(f"axes: needs two axes, got {len(axes)}", 1)
        ax1, ax2 = axes
        fig = ax1.get_figure(root=True)
    size2 = image_size2 if image_size2 is not None else image_size
    shown = f"{len(which)} of {n} lines" if len(which) < n else f"{n} lines"
    _epipolar_panel(ax1, p1, l1, inl, which, _frame(p1, image_size),
                    f"image 1: epipolar lines F x2 ({shown})", unit)
    _epipolar_panel(ax2, p2, l2, inl, which, _frame(p2, size2),
                    f"image 2: epipolar lines Fᵀ x1 ({shown})", unit)
    try:
        d = sampson_distance(F, p1[inl], p2[inl]) if inl.any() else np.zeros(0)
        stats = f", Sampson distance of the inliers: median {np.median(d):.3g} {unit}" \
            if d.size else ""
    except Error:  # a point on an epipole: no distance, no statistic
        stats = ""
    handles, labels = [], []
    for a in (ax1, ax2):  # one legend for both images: the entries of either, once
        for h, t in zip(*a.get_legend_handles_labels()):
            if t not in labels:
                handles.append(h)
                labels.append(t)
    fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize="small",
               frameon=False)
    fig.suptitle(f"{n} correspondences, {int(inl.sum())} inliers, {int((~inl).sum())} "
                 f"outliers{stats}", fontsize="medium")
    return fig


def transfer_errors(T: ArrayLike, x1: ArrayLike, x2: ArrayLike, x3: ArrayLike,
                    inliers: ArrayLike | None = None,
                    image_size: Sequence[float] | None = None, scale: float | None = None,
                    unit: str = "px", ax: Axes | None = None) -> Figure:
    """Point-transfer errors of a trifocal tensor over the frame of image 3: x3 − x̂3 with
    x̂3 transferred from x1 and x2 (`porient.trifocal_transfer`, EN (7)), drawn at x̂3,
    scaled, with a scale bar.

    Parameters
    ----------
    T : array_like, shape (3, 3, 3)
        Trifocal tensor, T[i, j, k] = T(i,j,k), any scale.
    x1, x2, x3 : array_like, shape (n, 2), (n, 3) or (n, 1, 2)
        Corresponding image points (pixels) of images 1, 2 and 3.
    inliers : array_like of bool, shape (n,), optional
        Inlier flags (``info["inliers"]`` of `porient.ransac_trifocal`): outliers in red,
        left out of the automatic scale and the RMS. None: all.
    image_size : (float, float), optional
        (width, height) of image 3 in pixels. None: the extent of the points x3.
    scale : float, optional
        The vectors' magnification. None: automatic, as `resection_residuals`.
    unit : str, optional
        The unit of the image coordinates, for the labels.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into. None: a new figure.

    Returns
    -------
    fig : matplotlib.figure.Figure
        The figure: one axes, y down, one quiver for the inliers and one for the outliers if
        there are any, a scale bar.

    Raises
    ------
    porient.InvalidArgumentError
        T is not (3, 3, 3), a point array has another shape, the row counts or the number
        of inlier flags differ, image_size or scale is not positive.
    porient.DegenerateError
        The transfer of a point is undefined (x2 on the epipole).
    porient.NonFiniteError
        A point is NaN, infinite or at infinity.
    ImportError
        matplotlib is not installed.
    """
    p1, p2, p3 = _euclidean(x1, "x1"), _euclidean(x2, "x2"), _euclidean(x3, "x3")
    if not p1.shape == p2.shape == p3.shape:
        raise InvalidArgumentError(f"x1, x2, x3: {p1.shape[0]}, {p2.shape[0]}, {p3.shape[0]} "
                                   "points", 1)
    t = trifocal_transfer(T, p1, p2).reshape(-1, 2)
    r = p3 - t
    inl = _mask(inliers, len(r))
    fig, ax = _axes(ax, (7.0, 5.8))
    s = _vector_field(ax, t, r, inl, _frame(p3, image_size), scale, unit)
    ax.set_title(f"transfer into image 3: {len(r)} triplets, RMS {_rms(r[inl]):.3g} {unit}"
                 f"{' (inliers)' if (~inl).any() else ''}, vectors ×{s:g}", fontsize="medium")
    return fig


def _pyramid(P: NDArray[np.float64], size: float, image_size: Sequence[float] | None
             ) -> tuple[NDArray[np.float64], list[NDArray[np.float64]]]:
    """The centre X0 of the camera P and the 8 edges of its viewing pyramid: the rays through
    the image corners, x = K R (X − X0) (P = λ K R [I | −X0]) at depth `size` along R's
    third row, where the points in front of the camera are."""
    K, R, X0 = decompose_krx(P)
    if image_size is not None:
        w, h = (float(v) for v in image_size)
    else:  # the principal point at the centre of the image
        w, h = 2.0 * K[0, 2], 2.0 * K[1, 2]
    corners = np.array([[0.0, 0.0, 1.0], [w, 0.0, 1.0], [w, h, 1.0], [0.0, h, 1.0]])
    # X − X0 = Rᵀ K⁻¹ x has depth (K⁻¹ x)₃ = 1 along R's third row
    rays = (R.T @ np.linalg.solve(K, corners.T)).T
    c = X0 + size * rays
    edges = [np.array([X0, c[i]]) for i in range(4)]
    edges += [np.array([c[i], c[(i + 1) % 4]]) for i in range(4)]
    return X0, edges


def cameras_3d(cameras: Sequence[ArrayLike], X: ArrayLike | None = None,
               image_size: Sequence[float] | None = None, size: float | None = None,
               labels: Sequence[str] | None = None, ax: Axes | None = None) -> Figure:
    """Cameras and object points in 3D: each camera as its centre and viewing pyramid (the
    rays through the image corners, cut at one depth), the points as dots.

    The pyramid opens to the side of the camera's positive depth (P = λ K R [I | −X0] with
    K11, K22 > 0, det R = +1: the side of R's third row). Points behind every camera are
    reported in the title: the signature of a mirrored reconstruction, which projects like
    the true one (e.g. the VGG data: use P diag(−1, −1, −1, 1) and −X instead).

    Parameters
    ----------
    cameras : sequence of array_like, shape (3, 4)
        Projection matrices.
    X : array_like, shape (m, 3), (m, 4) or (m, 1, 3), optional
        Object points.
    image_size : (float, float), optional
        (width, height) of the images in pixels, for the pyramids' corners. None: twice the
        principal point of each camera.
    size : float, optional
        Depth of the pyramids, in the units of X. None: a tenth of the scene's extent.
    labels : sequence of str, optional
        A label per camera. None: 0, 1, 2, …
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        3D axes to draw into. None: a new figure.

    Returns
    -------
    fig : matplotlib.figure.Figure
        The figure: one 3D axes with a line collection of 8 edges per camera, one marker
        per camera centre and, with X, one scatter of the m points.

    Raises
    ------
    porient.InvalidArgumentError
        No camera, a camera is not (3, 4), X has another shape, labels do not match, size or
        image_size is not positive.
    porient.DegenerateError
        A camera's left 3×3 is singular (camera at infinity).
    ImportError
        matplotlib is not installed.
    """
    Ps = [mat(P, 3, 4, f"cameras[{i}]") for i, P in enumerate(cameras)]
    if not Ps:
        raise InvalidArgumentError("cameras: no camera", 1)
    if labels is not None and len(labels) != len(Ps):
        raise InvalidArgumentError(f"labels: {len(labels)} for {len(Ps)} cameras", 1)
    if image_size is not None and not all(float(v) > 0 for v in image_size):
        raise InvalidArgumentError(f"image_size: must be > 0, got {tuple(image_size)}", 1)
    Xe = None
    if X is not None:
        Xh = points3(X, "X")
        Xe = Xh[:, :3] / Xh[:, 3:]
    centres = np.array([decompose_krx(P)[2] for P in Ps])
    every = centres if Xe is None else np.vstack([centres, Xe])
    extent = float(max(np.ptp(every, axis=0))) if len(every) > 1 else 1.0
    if size is None:
        size = 0.1 * extent if extent > 0 else 1.0
    elif not (size > 0 and math.isfinite(size)):
        raise InvalidArgumentError(f"size: must be > 0, got {size}", 1)
    from mpl_toolkits.mplot3d.art3d import Line3DCollection
    fig, ax3 = _axes(ax, (7.0, 6.0), projection="3d")
    edges: list[NDArray[np.float64]] = []
    behind = 0
    for i, P in enumerate(Ps):
        X0, e = _pyramid(P, size, image_size)
        edges += e
        if Xe is not None:
            # the depth's sign: the third row of λ K R applied to X − X0, times sign λ
            # (= sign det of P's left 3×3), i.e. (R (X − X0))₃
            w = (P[:, :3] @ (Xe - X0).T)[2] * np.sign(np.linalg.det(P[:, :3]))
            behind += int(np.count_nonzero(w < 0) > len(Xe) / 2)
        ax3.text(X0[0], X0[1], X0[2], f" {labels[i] if labels else i}", fontsize="x-small")
    ax3.add_collection3d(Line3DCollection(edges, colors="tab:red", linewidths=0.8))
    ax3.scatter(centres[:, 0], centres[:, 1], centres[:, 2], color="tab:red", s=12,
                depthshade=False, label=f"cameras ({len(Ps)})")
    if Xe is not None:
        ax3.scatter(Xe[:, 0], Xe[:, 1], Xe[:, 2], color="tab:blue", s=2, depthshade=False,
                    label=f"points ({len(Xe)})")
    every = np.vstack([every] + edges)
    mid, half = 0.5 * (every.max(axis=0) + every.min(axis=0)), 0.5 * float(max(np.ptp(every,
                                                                                  axis=0)))
    half = half if half > 0 else 1.0
    ax3.set_xlim(mid[0] - half, mid[0] + half)
    ax3.set_ylim(mid[1] - half, mid[1] + half)
    ax3.set_zlim(mid[2] - half, mid[2] + half)
    ax3.set_box_aspect((1.0, 1.0, 1.0))
    ax3.set_xlabel("X")
    ax3.set_ylabel("Y")
    ax3.set_zlabel("Z")
    note = (f"; most points behind {behind} of them: a mirrored reconstruction?"
            if behind else "")
    ax3.set_title(f"{len(Ps)} cameras{f', {len(Xe)} points' if Xe is not None else ''}{note}",
                  fontsize="medium")
    ax3.legend(loc="upper left", fontsize="small")
    return fig
