#!/usr/bin/env python3
"""Writes the small COLMAP model of the tool's import tests (tests/python/test_tool_import.py)
by pycolmap (pinned in tools/requirements.txt), binary into colmap-bin/ and text into
colmap-txt/: four cameras, one per lens model COLMAP uses most (SIMPLE_RADIAL, its default;
RADIAL, OPENCV, FULL_OPENCV) and a PINHOLE, five images, a few 3D points with their tracks.
Deterministic (seeded); rerun it to regenerate:
    .venv/bin/python tests/data/cameras/make-colmap.py
"""
import pathlib
import shutil

import numpy as np
import pycolmap

HERE = pathlib.Path(__file__).resolve().parent
W, H = 640, 480
CAMERAS = [
    (1, "SIMPLE_RADIAL", [500.0, 320.0, 240.0, -0.05]),
    (2, "RADIAL", [505.0, 321.0, 239.0, -0.05, 0.01]),
    (3, "OPENCV", [510.0, 505.0, 319.5, 241.25, -0.1, 0.02, 1e-3, -5e-4]),
    (4, "FULL_OPENCV", [510.0, 505.0, 319.5, 241.25, -0.1, 0.02, 1e-3, -5e-4, 0.003, 0.01,
                        -0.002, 1e-4]),
    (5, "PINHOLE", [500.0, 501.0, 320.0, 240.0]),
]


def main() -> None:
    rng = np.random.default_rng(17)
    rec = pycolmap.Reconstruction()
    for cid, model, params in CAMERAS:
        rec.add_camera_with_trivial_rig(pycolmap.Camera(camera_id=cid, model=model, width=W,
                                                        height=H, params=params))
    X = rng.uniform(-1, 1, (6, 3))
    for k, (cid, _, _) in enumerate(CAMERAS):
        # a camera 5 units from the points, looking at them, turned a little
        angle = 0.2 * (k - 2)
        R = pycolmap.Rotation3d(np.array([0.0, np.sin(angle / 2), 0.0, np.cos(angle / 2)]))
        t = np.array([0.1 * k, -0.05 * k, 5.0])
        pose = pycolmap.Rigid3d(R, t)
        cam = rec.cameras[cid]
        xy = [cam.img_from_cam(pose * x) for x in X]
        im = pycolmap.Image(image_id=10 + k, name=f"view{k}.jpg", camera_id=cid,
                            points2D=pycolmap.Point2DList([pycolmap.Point2D(p) for p in xy]))
        rec.add_image_with_trivial_frame(im, pose)
    for j in range(len(X)):
        pid = rec.add_point3D(X[j], pycolmap.Track(), np.array([j, 2 * j, 3 * j], dtype=np.uint8))
        for k in range(len(CAMERAS)):
            rec.add_observation(pid, pycolmap.TrackElement(10 + k, j))
    for sub, write in (("colmap-bin", rec.write_binary), ("colmap-txt", rec.write_text)):
        d = HERE / sub
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir()
        write(str(d))


if __name__ == "__main__":
    main()
