#!/usr/bin/env python3
"""The pictures of porient.plot on the bundled Oxford VGG Model House data (tests/data/vgg):
README's picture, docs/img/house-000-residuals.png, and with --all every other one.

usage: PYTHONPATH=bindings/python .venv/bin/python tools/make-pictures.py [--out DIR] [--all]

  --out DIR   where the PNGs go (default: docs/img, README's picture only)
  --all       also the histogram, the epipolar lines, the trifocal transfer errors and the
              cameras in 3D (into --out; for looking at them, not committed)

The README picture: view 0 resected by porient.dlt from its 298 corner <-> 3D point
correspondences, the residual vectors x − P X over the 768 × 576 image, the reprojection
RMS 0.634 px as the tool prints it.
"""
import argparse
import pathlib
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")

import porient  # noqa: E402
import porient.plot as pplot  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
HOUSE = ROOT / "tests" / "data" / "vgg" / "model_house"
SIZE = (768, 576)  # tests/data/vgg/README.md
META = {"Software": None}  # no version string in the file: the same bytes from the same code


def load():
    X = np.loadtxt(HOUSE / "3D" / "house.p3d")
    idx = np.loadtxt(HOUSE / "2D" / "house.nview-corners", dtype=int)
    corners = [np.loadtxt(HOUSE / "2D" / f"house.{v:03d}.corners") for v in range(10)]
    P = [np.loadtxt(HOUSE / "3D" / f"house.{v:03d}.P") for v in range(10)]
    return X, idx, corners, P


def seen(idx, corners, *views):
    s = np.all(idx[:, views] >= 0, axis=1)
    return s, [corners[v][idx[s, v]] for v in views]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "docs" / "img")
    ap.add_argument("--all", action="store_true")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    X, idx, corners, P = load()
    s, (x,) = seen(idx, corners, 0)
    Pd = porient.dlt(x, X[s])
    fig = pplot.resection_residuals(Pd, x, X[s], image_size=SIZE)
    fig.axes[0].set_title("porient.dlt of Model House view 0: residual vectors x − P X\n"
                          + fig.axes[0].get_title().replace("resection: ", ""),
                          fontsize="medium")
    written = [args.out / "house-000-residuals.png"]
    fig.savefig(written[-1], dpi=100, metadata=META)
    if args.all:
        h = np.hstack([X[s], np.ones((len(x), 1))]) @ Pd.T
        r = x - h[:, :2] / h[:, 2:]
        pictures = {"house-000-histogram": pplot.residual_histogram(r)}
        both, (x1, x2) = seen(idx, corners, 0, 2)
        F, info = porient.ransac_fundamental(x1, x2, threshold=1.0)
        pictures["house-000-002-epipolar"] = pplot.epipolar_lines(F, x1, x2, info["inliers"],
                                                                  image_size=SIZE)
        t3, (y1, y2, y3) = seen(idx, corners, 0, 1, 2)
        T = porient.trifocal_from_projections(P[0], P[1], P[2])
        pictures["house-000-001-002-transfer"] = pplot.transfer_errors(T, y1, y2, y3,
                                                                       image_size=SIZE)
        D = np.diag([-1.0, -1.0, -1.0, 1.0])  # the VGG reconstruction is mirrored
        pictures["house-cameras"] = pplot.cameras_3d([p @ D for p in P], -X, image_size=SIZE)
        for name, f in pictures.items():
            written.append(args.out / f"{name}.png")
            f.savefig(written[-1], dpi=100, metadata=META)
    for w in written:
        print(f"{w} ({w.stat().st_size // 1024} KiB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
