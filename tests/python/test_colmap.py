"""COLMAP models written by pycolmap (tools/requirements.txt pins it) read back by porient's
binary and text readers, field by field, to 1e-12; and bad files."""

from __future__ import annotations

import pathlib
import struct

import numpy as np
import pytest

import porient as po

pycolmap = pytest.importorskip("pycolmap")

# every COLMAP model porient has a lens model for, with realistic parameters
CAMERAS = [
    (1, "SIMPLE_PINHOLE", [500.0, 320.0, 240.0], None),
    (2, "PINHOLE", [510.0, 505.0, 319.5, 241.25], None),
    (3, "SIMPLE_RADIAL", [500.0, 320.0, 240.0, -0.05], "colmap_simple_radial"),
    (4, "RADIAL", [500.0, 320.0, 240.0, -0.05, 0.01], "colmap_radial"),
    (5, "OPENCV", [510.0, 505.0, 319.5, 241.25, -0.1, 0.02, 1e-3, -5e-4], "colmap_opencv"),
    (7, "FULL_OPENCV", [510.0, 505.0, 319.5, 241.25, -0.1, 0.02, 1e-3, -5e-4, 0.003, 0.01,
                        -0.002, 1e-4], "colmap_full_opencv"),
]


def _model(tmp: pathlib.Path, extra_camera: bool = False) -> pycolmap.Reconstruction:
    rng = np.random.default_rng(15)
    rec = pycolmap.Reconstruction()
    cams = list(CAMERAS)
    if extra_camera:
        cams.append((9, "OPENCV_FISHEYE", [400.0, 401.0, 320.0, 240.0, 0.1, 0.01, 0.0, 0.0], None))
    for cid, model, params, _ in cams:
        rec.add_camera_with_trivial_rig(pycolmap.Camera(camera_id=cid, model=model, width=640,
                                                        height=480, params=params))
    for k, (cid, _, _, _) in enumerate(cams):
        pts = [pycolmap.Point2D(rng.uniform(0, 640, 2)) for _ in range(5 + k)]
        im = pycolmap.Image(image_id=10 + k, name=f"img_{k}.jpg", camera_id=cid,
                            points2D=pycolmap.Point2DList(pts))
        q = rng.normal(size=4)
        pose = pycolmap.Rigid3d(pycolmap.Rotation3d(q / np.linalg.norm(q)), rng.normal(size=3))
        rec.add_image_with_trivial_frame(im, pose)
    for j in range(4):
        pid = rec.add_point3D(rng.normal(size=3), pycolmap.Track(),
                              np.array([j, 2 * j, 3 * j], dtype=np.uint8))
        for k in range(j + 1):
            rec.add_observation(pid, pycolmap.TrackElement(10 + k, j))
    (tmp / "bin").mkdir()
    (tmp / "txt").mkdir()
    rec.write_binary(str(tmp / "bin"))
    rec.write_text(str(tmp / "txt"))
    return rec


def _compare(rec: pycolmap.Reconstruction, m: dict, tol: float) -> None:
    assert len(m["cameras"]) == rec.num_cameras()
    want = {cid: (model, params, lens) for cid, model, params, lens in CAMERAS}
    for c in m["cameras"]:
        ref = rec.cameras[c["camera_id"]]
        assert c["model"] == ref.model.name == want[c["camera_id"]][0]
        assert c["size"] == (ref.width, ref.height)
        np.testing.assert_allclose(c["params"], ref.params, rtol=tol, atol=0)
        np.testing.assert_allclose(c["K"], ref.calibration_matrix(), rtol=tol, atol=tol)
        lens = want[c["camera_id"]][2]
        if lens is None:
            assert c["distortion"] is None or c["distortion"].model == "none"
        else:
            d = c["distortion"]
            assert d.model == lens
            # the lens reproduces pycolmap's own projection of a ray
            ray = np.array([[0.3, -0.2, 1.0]])
            px = ref.img_from_cam(ray)[0]
            ideal = [ref.calibration_matrix()[0, 0] * 0.3 + ref.principal_point_x,
                     ref.calibration_matrix()[1, 1] * -0.2 + ref.principal_point_y]
            np.testing.assert_allclose(po.distort_points(d, ideal)[0], px, atol=1e-9)
    assert len(m["images"]) == rec.num_images()
    for im in m["images"]:
        ref = rec.images[im["image_id"]]
        assert im["name"] == ref.name and im["camera_id"] == ref.camera_id
        pose = ref.cam_from_world()
        q = pose.rotation.quat  # x y z w
        np.testing.assert_allclose(im["q"], [q[3], q[0], q[1], q[2]], atol=tol)
        np.testing.assert_allclose(im["t"], pose.translation, atol=tol)
        xy = np.array([p.xy for p in ref.points2D])
        np.testing.assert_allclose(im["xy"], xy, rtol=tol, atol=tol)
        ids = [p.point3D_id if p.has_point3D() else -1 for p in ref.points2D]
        assert list(im["point3d_ids"]) == ids
    assert len(m["points3d"]) == rec.num_points3D()
    for p in m["points3d"]:
        ref = rec.points3D[p["point3d_id"]]
        np.testing.assert_allclose(p["X"], ref.xyz, rtol=tol, atol=tol)
        assert p["rgb"] == tuple(int(v) for v in ref.color)
        assert sorted(p["track"]) == sorted((e.image_id, e.point2D_idx)
                                            for e in ref.track.elements)


def test_binary_and_text(tmp_path: pathlib.Path) -> None:
    rec = _model(tmp_path)
    _compare(rec, po.read_colmap_model(tmp_path / "bin"), 1e-12)
    _compare(rec, po.read_colmap_model(tmp_path / "txt"), 1e-12)


def test_unsupported_model(tmp_path: pathlib.Path) -> None:
    _model(tmp_path, extra_camera=True)
    with pytest.raises(po.UnsupportedError, match="OPENCV_FISHEYE"):
        po.read_colmap_model(tmp_path / "bin")
    with pytest.raises(po.UnsupportedError, match="OPENCV_FISHEYE"):
        po.read_colmap_model(tmp_path / "txt")
    m = po.read_colmap_model(tmp_path / "bin", keep_unsupported=True)
    fish = [c for c in m["cameras"] if c["camera_id"] == 9][0]
    assert fish["model"] == "OPENCV_FISHEYE" and fish["distortion"] is None
    assert len(fish["params"]) == 8


def test_bad_files(tmp_path: pathlib.Path) -> None:
    _model(tmp_path)
    b = tmp_path / "bin"
    cams, imgs, pts = ((b / n).read_bytes() for n in ("cameras.bin", "images.bin",
                                                      "points3D.bin"))
    for cut in (1, 7, 30, len(cams) - 1):
        with pytest.raises(po.ParseError, match="cameras.bin: truncated"):
            po.parse_colmap_model(cams[:cut], imgs, pts)
    with pytest.raises(po.ParseError, match="images.bin"):
        po.parse_colmap_model(cams, imgs[:-3], pts)
    with pytest.raises(po.ParseError, match="points3D.bin"):
        po.parse_colmap_model(cams, imgs, pts[:-1])
    with pytest.raises(po.ParseError, match="after the last"):
        po.parse_colmap_model(cams + b"\0", imgs, pts)
    # a count larger than the data: refused before anything is allocated
    with pytest.raises(po.ParseError, match="truncated"):
        po.parse_colmap_model(struct.pack("<Q", 2**40) + cams[8:], imgs, pts)
    # an unknown model id (the first camera's, at byte 12)
    bad = bytearray(cams)
    bad[12:16] = struct.pack("<i", 99)
    with pytest.raises(po.ParseError, match="unknown model id 99"):
        po.parse_colmap_model(bytes(bad), imgs, pts)
    # a NaN parameter (the first camera's f at byte 32)
    bad = bytearray(cams)
    bad[32:40] = struct.pack("<d", float("nan"))
    with pytest.raises(po.ParseError, match="NaN"):
        po.parse_colmap_model(bytes(bad), imgs, pts)
    # an image whose camera is missing: drop all but the first camera
    first = struct.pack("<Q", 1) + cams[8:8 + 24 + 3 * 8]
    with pytest.raises(po.ParseError, match="not in cameras"):
        po.parse_colmap_model(first, imgs, pts)
    # text: wrong parameter count, NaN, missing points line
    t = tmp_path / "txt"
    ct, it = (t / "cameras.txt").read_bytes(), (t / "images.txt").read_bytes()
    with pytest.raises(po.ParseError, match="parameters"):
        po.parse_colmap_model(ct.replace(b" -0.050000000000000003\n", b"\n", 1), it,
                              binary=False)
    with pytest.raises(po.ParseError, match="line"):
        po.parse_colmap_model(ct.replace(b"SIMPLE_PINHOLE 640 480 500",
                                         b"SIMPLE_PINHOLE 640 480 nan"), it, binary=False)
    lines = it.rstrip(b"\n").split(b"\n")
    with pytest.raises(po.ParseError, match="2D points line is missing"):
        po.parse_colmap_model(ct, b"\n".join(lines[:-1]) + b"\n", binary=False)
    with pytest.raises(po.InvalidArgumentError):
        po.parse_colmap_model("text", it)  # type: ignore[arg-type]
