"""porient.plot (issue 16, "Pictures"): each picture rendered to PNG with the Agg backend,
its content checked (axes, arrows, lines, bars, labels) against values computed here with
numpy from the same estimate. Set PORIENT_PLOT_DIR to keep the PNGs for looking at."""

import inspect
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.quiver import Quiver  # noqa: E402

import porient  # noqa: E402
import porient.plot as pplot  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(os.environ.get("PORIENT_TEST_DATA", ROOT / "tests" / "data"))
HOUSE = DATA / "vgg" / "model_house"
SIZE = (768, 576)


@pytest.fixture(scope="module")
def house():
    X = np.loadtxt(HOUSE / "3D" / "house.p3d")
    idx = np.loadtxt(HOUSE / "2D" / "house.nview-corners", dtype=int)
    corners = [np.loadtxt(HOUSE / "2D" / f"house.{v:03d}.corners") for v in range(10)]
    P = [np.loadtxt(HOUSE / "3D" / f"house.{v:03d}.P") for v in range(10)]
    return X, idx, corners, P


def seen(house, *views):
    X, idx, corners, _ = house
    s = np.all(idx[:, views] >= 0, axis=1)
    return s, [corners[v][idx[s, v]] for v in views]


def project(P, X):
    h = np.hstack([X, np.ones((len(X), 1))]) @ np.asarray(P).T
    return h[:, :2] / h[:, 2:]


def render(fig, tmp_path, name):
    """The figure as PNG (in PORIENT_PLOT_DIR too, if set): a real image, not blank."""
    out = pathlib.Path(os.environ.get("PORIENT_PLOT_DIR", tmp_path))
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{name}.png"
    fig.savefig(path, dpi=80)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    img = matplotlib.image.imread(path)
    w, h = fig.get_size_inches() * 80
    assert img.shape[:2] == (round(h), round(w))
    assert (img[..., :3] < 0.5).any(), "nothing dark drawn"
    assert (img[..., :3].std(axis=2) > 0.1).any(), "no colour drawn"
    plt.close(fig)
    return img


def quivers(ax):
    return [c for c in ax.collections if isinstance(c, Quiver)]


def scale_bar_label(ax):
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar
    bars = [a for a in ax.artists if isinstance(a, AnchoredSizeBar)]
    assert len(bars) == 1
    return bars[0].txt_label.get_text()


def test_import_does_not_import_matplotlib():
    """matplotlib is optional: `import porient.plot` does not load it (only a call does)."""
    code = "import sys, porient, porient.plot; sys.exit('matplotlib' in sys.modules)"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    assert subprocess.run([sys.executable, "-c", code], env=env).returncode == 0


def test_resection_residuals(house, tmp_path):
    """The DLT of Model House view 0: one arrow per point, at P X and along x − P X, y
    down, a scale bar of a round length, RMS in the title as numpy computes it."""
    X = house[0]
    s, (x,) = seen(house, 0)
    P = porient.dlt(x, X[s])
    fig = pplot.resection_residuals(P, x, X[s], image_size=SIZE)
    (ax,) = fig.axes
    (q,) = quivers(ax)
    r = x - project(P, X[s])
    assert q.N == len(x) == 298
    np.testing.assert_allclose(q.U, r[:, 0], atol=1e-9)
    np.testing.assert_allclose(q.V, r[:, 1], atol=1e-9)
    np.testing.assert_allclose(q.get_offsets(), project(P, X[s]), atol=1e-9)
    assert ax.yaxis_inverted() and ax.get_xlabel() == "x [px]"
    rms = math.sqrt(np.mean(np.sum(r * r, axis=1)))
    assert f"RMS {rms:.3g} px" in ax.get_title() and "298 points" in ax.get_title()
    scale = float(ax.get_title().split("×")[1])
    assert q.scale == pytest.approx(1 / scale)
    label = scale_bar_label(ax)
    bar = float(label.split()[0])
    assert label.endswith(" px") and bar in (0.1, 0.2, 0.5, 1.0, 2.0, 5.0)
    render(fig, tmp_path, "resection")


def test_resection_outliers_and_bad_input(house, tmp_path):
    """With inlier flags: a red quiver for the outliers, the RMS of the inliers."""
    X = house[0]
    s, (x,) = seen(house, 0)
    x = x.copy()
    x[:20] += 25.0  # 20 gross errors
    P, info = porient.ransac_dlt(x, X[s], threshold=2.0)
    inl = info["inliers"]
    assert 0 < np.count_nonzero(~inl) and np.count_nonzero(~inl[:20]) == 20
    fig = pplot.resection_residuals(P, x, X[s], inl, image_size=SIZE, scale=50)
    (ax,) = fig.axes
    qi, qo = quivers(ax)
    assert (qi.N, qo.N) == (inl.sum(), (~inl).sum())
    assert "×50" in ax.get_title() and "(inliers)" in ax.get_title()
    labels = ax.get_legend_handles_labels()[1]
    assert f"outliers ({(~inl).sum()})" in labels
    render(fig, tmp_path, "resection-outliers")
    with pytest.raises(porient.InvalidArgumentError, match="inliers"):
        pplot.resection_residuals(P, x, X[s], inl[:-1])
    with pytest.raises(porient.InvalidArgumentError, match="P must have shape"):
        pplot.resection_residuals(P.T, x, X[s])
    with pytest.raises(porient.InvalidArgumentError, match="scale"):
        pplot.resection_residuals(P, x, X[s], scale=-1.0)
    with pytest.raises(porient.InvalidArgumentError, match="image_size"):
        pplot.resection_residuals(P, x, X[s], image_size=(0, 5))
    plt.close("all")


def chi_cdf_numeric(z, k, m=200001):
    g = np.linspace(0, z, m)
    f = g ** (k - 1) * np.exp(-g * g / 2) / (2 ** (k / 2 - 1) * math.gamma(k / 2))
    return np.trapezoid(f, g)


def test_residual_histogram_bars_and_curve(tmp_path):
    """Rayleigh-distributed residuals with σ given: bins bars whose area is the fraction
    shown, the density curve, and bars that follow it."""
    rng = np.random.default_rng(3)
    r = rng.normal(scale=0.5, size=(4000, 2))
    fig = pplot.residual_histogram(r, sigma=0.5, bins=25)
    (ax,) = fig.axes
    (bars,) = ax.containers
    assert len(bars) == 25 and len(ax.lines) == 1
    heights = np.array([b.get_height() for b in bars])
    widths = np.array([b.get_width() for b in bars])
    shown = np.sum(np.hypot(r[:, 0], r[:, 1]) / 0.5 <= ax.get_xlim()[1]) / len(r)
    assert np.sum(heights * widths) == pytest.approx(shown)
    centres = np.array([b.get_x() + b.get_width() / 2 for b in bars])
    expected = centres * np.exp(-centres ** 2 / 2)  # Rayleigh density, σ = 1
    assert np.max(np.abs(heights - expected)) < 0.08
    x, y = ax.lines[0].get_data()
    np.testing.assert_allclose(y, x * np.exp(-x ** 2 / 2), rtol=1e-9)
    assert "Rayleigh density" in ax.get_legend_handles_labels()[1]
    assert "σ = 0.5 px, given" in ax.get_xlabel()
    render(fig, tmp_path, "histogram-rayleigh")


def test_residual_histogram_estimated_sigma_and_chi2(tmp_path):
    """σ from the median (the median of χ_k checked by a numeric integral), χ² of k = 3,
    half-normal for scalar residuals, outliers counted beyond the axis."""
    for k in (1, 2, 3, 5):
        m = pplot._chi_quantile(0.5, k)
        assert chi_cdf_numeric(m, k) == pytest.approx(0.5, abs=1e-4)
    assert pplot._chi_quantile(0.5, 2) == pytest.approx(math.sqrt(2 * math.log(2)), abs=1e-4)
    rng = np.random.default_rng(4)
    r = rng.normal(scale=2.0, size=(3000, 3))
    r[:10] *= 100.0
    fig = pplot.residual_histogram(r, kind="chi2", bins=40)
    (ax,) = fig.axes
    assert len(ax.containers[0]) == 40
    assert "|r|² / σ²" in ax.get_xlabel() and "from the median" in ax.get_xlabel()
    sigma = float(ax.get_xlabel().split("σ = ")[1].split()[0])
    assert sigma == pytest.approx(2.0, rel=0.05)
    labels = ax.get_legend_handles_labels()[1]
    assert "χ²(3) density" in labels
    assert any("beyond" in t and t.startswith("3000 residuals") for t in labels)
    render(fig, tmp_path, "histogram-chi2")
    fig = pplot.residual_histogram(rng.normal(size=500))  # scalar, signed: k = 1
    assert "half-normal density" in fig.axes[0].get_legend_handles_labels()[1]
    render(fig, tmp_path, "histogram-halfnormal")
    for bad, kw in ((np.array([1.0, np.nan]), {}), (np.zeros((0, 2)), {}),
                    (r, {"kind": "normal"}), (r, {"sigma": 0.0}), (r, {"bins": 0}),
                    (r, {"dof": 0}), (np.zeros(5), {})):
        with pytest.raises(porient.InvalidArgumentError):
            pplot.residual_histogram(bad, **kw)
    plt.close("all")


def test_epipolar_lines(house, tmp_path):
    """Views 0 and 2 with 30 replaced points, F by RANSAC: two images; their line segments
    lie on F x2 (image 1) and Fᵀ x1 (image 2) as numpy computes them, inliers solid and
    outliers dashed, every point drawn."""
    s, (x1, x2) = seen(house, 0, 2)
    rng = np.random.default_rng(1)
    x2 = x2.copy()
    k = rng.choice(len(x2), 30, replace=False)
    x2[k] = rng.uniform([0, 0], SIZE, (30, 2))
    F, info = porient.ransac_fundamental(x1, x2, threshold=1.0)
    inl = info["inliers"]
    n = len(x1)
    fig = pplot.epipolar_lines(F, x1, x2, inl, image_size=SIZE, max_lines=None)
    ax1, ax2 = fig.axes
    h1 = np.hstack([x1, np.ones((n, 1))])
    h2 = np.hstack([x2, np.ones((n, 1))])
    for ax, pts, lines in ((ax1, x1, h2 @ F.T), (ax2, x2, h1 @ F)):  # F x2, Fᵀ x1
        lc = [c for c in ax.collections if isinstance(c, LineCollection)]
        assert len(lc) == 2
        segs_in, segs_out = (np.array(c.get_segments()) for c in lc)
        # the lines cross the image (they run across it, nearly horizontal)
        assert (len(segs_in), len(segs_out)) == (inl.sum(), (~inl).sum())
        for segs, sel in ((segs_in, inl), (segs_out, ~inl)):
            l = lines[sel] / np.hypot(lines[sel, 0], lines[sel, 1])[:, None]
            for end in (0, 1):
                d = np.abs(np.sum(l[:, :2] * segs[:, end], axis=1) + l[:, 2])
                assert d.max() < 1e-6
            assert segs[..., 0].min() >= -1e-9 and segs[..., 0].max() <= SIZE[0] + 1e-9
        assert lc[1].get_linestyle() != lc[0].get_linestyle()
        marks = [ln for ln in ax.lines if ln.get_linestyle() == "None"]
        assert sum(len(m.get_xdata()) for m in marks) == n
        assert ax.yaxis_inverted()
    assert "F x2" in ax1.get_title() and "Fᵀ x1" in ax2.get_title()
    assert f"{inl.sum()} inliers, {(~inl).sum()} outliers" in fig._suptitle.get_text()
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert f"outliers ({(~inl).sum()})" in labels and "epipolar line of an outlier" in labels
    render(fig, tmp_path, "epipolar-all")
    fig = pplot.epipolar_lines(F, x1, x2, inl, image_size=SIZE, max_lines=40)
    for ax in fig.axes:
        assert sum(len(c.get_segments()) for c in ax.collections
                   if isinstance(c, LineCollection)) == 40
        assert "40 of 298 lines" in ax.get_title()
    render(fig, tmp_path, "epipolar")
    with pytest.raises(porient.InvalidArgumentError, match="x1"):
        pplot.epipolar_lines(F, x1[:-1], x2)
    with pytest.raises(porient.InvalidArgumentError, match="max_lines"):
        pplot.epipolar_lines(F, x1, x2, max_lines=0)
    plt.close("all")


def test_transfer_errors(house, tmp_path):
    """The tensor of the given cameras 0, 1, 2: one arrow per triplet, x3 − x̂3 with x̂3
    transferred as porient.trifocal_transfer does, RMS 0.6–0.8 px (tests/data/vgg)."""
    X, _, _, P = house
    s, (x1, x2, x3) = seen(house, 0, 1, 2)
    T = porient.trifocal_from_projections(P[0], P[1], P[2])
    fig = pplot.transfer_errors(T, x1, x2, x3, image_size=SIZE)
    (ax,) = fig.axes
    (q,) = quivers(ax)
    t = porient.trifocal_transfer(T, x1, x2)
    assert q.N == len(x3) == 298
    np.testing.assert_allclose(np.column_stack([q.U, q.V]), x3 - t, atol=1e-9)
    rms = math.sqrt(np.mean(np.sum((x3 - t) ** 2, axis=1)))
    assert 0.6 < rms < 0.9 and f"RMS {rms:.3g} px" in ax.get_title()
    assert scale_bar_label(ax).endswith(" px")
    render(fig, tmp_path, "transfer")
    with pytest.raises(porient.InvalidArgumentError):
        pplot.transfer_errors(T, x1, x2, x3[:5])


def test_cameras_3d(house, tmp_path):
    """The ten Model House cameras: 8 pyramid edges each, opening towards the points once
    the mirror is undone; the given (mirrored) reconstruction is reported."""
    X, _, _, P = house
    D = np.diag([-1.0, -1.0, -1.0, 1.0])
    fig = pplot.cameras_3d([p @ D for p in P], -X, image_size=SIZE)
    (ax,) = fig.axes
    assert ax.name == "3d"
    (edges,) = [c for c in ax.collections if isinstance(c, LineCollection)]
    segs = edges._segments3d
    assert len(segs) == 80
    for i, p in enumerate(P):  # the four rays of camera i start at its centre ...
        c = np.linalg.svd(p @ D)[2][-1]
        c = c[:3] / c[3]
        for e in range(4):
            np.testing.assert_allclose(segs[8 * i + e][0], c, atol=1e-6)
        # ... and their far ends are in front of it: positive depth, as most points
        K, R, X0 = porient.decompose_krx(p @ D)
        depth = (R @ (np.array([segs[8 * i + e][1] for e in range(4)]) - X0).T)[2]
        assert (depth > 0).all()
        assert np.mean((R @ (-X - X0).T)[2] > 0) > 0.9
    labels = ax.get_legend_handles_labels()[1]
    assert labels == ["cameras (10)", "points (672)"]
    assert [t.get_text() for t in ax.texts] == [f" {i}" for i in range(10)]
    assert "mirrored" not in ax.get_title()
    render(fig, tmp_path, "cameras")
    fig = pplot.cameras_3d(P, X, labels=[f"v{i}" for i in range(10)])
    assert "most points behind 10 of them: a mirrored reconstruction?" in fig.axes[0].get_title()
    render(fig, tmp_path, "cameras-mirrored")
    with pytest.raises(porient.InvalidArgumentError):
        pplot.cameras_3d([])
    with pytest.raises(porient.InvalidArgumentError, match="labels"):
        pplot.cameras_3d(P, labels=["a"])


def test_into_given_axes():
    """ax / axes: the picture goes into the caller's figure, which is returned."""
    rng = np.random.default_rng(5)
    fig = plt.figure()
    a = fig.add_subplot(1, 3, 1)
    b, c = fig.add_subplot(1, 3, 2), fig.add_subplot(1, 3, 3)
    assert pplot.residual_histogram(rng.normal(size=(50, 2)), ax=a) is fig
    F = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # y1 = y2
    x = rng.uniform(0, 100, (10, 2))
    assert pplot.epipolar_lines(F, x, x + [5.0, 0.0], axes=[b, c]) is fig
    assert len(fig.axes) == 3
    plt.close(fig)


@pytest.mark.parametrize("name", pplot.__all__)
def test_typed_and_documented(name):
    """Every function of porient.plot: type hints, numpydoc Parameters naming each
    parameter, Returns, Raises."""
    f = getattr(pplot, name)
    sig = inspect.signature(f)
    assert all(p.annotation is not inspect.Parameter.empty for p in sig.parameters.values())
    assert sig.return_annotation == "Figure"
    doc = inspect.getdoc(f)
    for section in ("Parameters\n----------", "Returns\n-------", "Raises\n------"):
        assert section in doc, (name, section)
    for p in sig.parameters:
        assert any(line.split(" : ")[0].replace(" ", "").split(",").count(p)
                   for line in doc.splitlines() if " : " in line and not line.startswith(" ")), p


def test_make_pictures_and_readme(tmp_path):
    """tools/make-pictures.py draws README's picture (and with --all the others) from the
    bundled VGG data; README shows the committed one, small, with the command."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "make-pictures.py"), "--out",
                        str(tmp_path), "--all"], env=env, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == ["house-000-001-002-transfer.png", "house-000-002-epipolar.png",
                     "house-000-histogram.png", "house-000-residuals.png", "house-cameras.png"]
    img = matplotlib.image.imread(tmp_path / "house-000-residuals.png")
    committed = ROOT / "docs" / "img" / "house-000-residuals.png"
    assert committed.stat().st_size < 150 * 1024
    assert matplotlib.image.imread(committed).shape == img.shape
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "](docs/img/house-000-residuals.png)" in readme
    assert "PYTHONPATH=bindings/python .venv/bin/python tools/make-pictures.py" in readme


def test_points_checked():
    """No points, or a NaN point: the binding's errors, before anything is drawn."""
    before = plt.get_fignums()
    P = np.hstack([np.eye(3), np.zeros((3, 1))])
    X = np.array([[0.0, 0, 5], [1, 0, 5], [0, 1, 5]])
    x = project(P, X)
    with pytest.raises(porient.InvalidArgumentError, match="no points"):
        pplot.resection_residuals(P, np.zeros((0, 2)), np.zeros((0, 3)))
    x[1, 0] = np.nan
    with pytest.raises(porient.NonFiniteError, match="x: a point"):
        pplot.resection_residuals(P, x, X)
    with pytest.raises(porient.NonFiniteError):
        pplot.epipolar_lines(np.eye(3), x, x)
    assert plt.get_fignums() == before
