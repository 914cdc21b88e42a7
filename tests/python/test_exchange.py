"""Binding tests for the exchange format, grids and converters (DE §3.1.2)."""

import os
import pathlib

import numpy as np
import pytest

import porient

DATA = pathlib.Path(os.environ.get("PORIENT_TEST_DATA",
                                   pathlib.Path(__file__).resolve().parents[1] / "data"))
HOUSE = DATA / "vgg" / "model_house"
rng = np.random.default_rng(11)


def vgg_P(i):
    return np.loadtxt(HOUSE / "3D" / f"house.{i:03d}.P")


def random_cameras(n):
    cams = []
    for i in range(n):
        q = rng.normal(size=4)
        R = porient.rotation_from_quaternion(q / np.linalg.norm(q))
        K = np.array([[1000 + i, 0.5, 640], [0, 1010, 480], [0, 0, 1.0]])
        X0 = rng.uniform(-1e5, 1e5, 3)
        P = K @ R @ np.hstack([np.eye(3), -X0[:, None]]) * rng.uniform(-3, 3)
        cam = {"name": f"img{i}.tif", "size": (1280, 960), "P": P}
        if i % 2:
            A = rng.normal(size=(12, 12))
            cam["cov"] = A @ A.T
        if i % 3 == 0:
            cam["grid"] = {"nx": 3, "ny": 2, "x0": 0.0, "y0": 0.0, "dx": 640.0, "dy": 960.0,
                           "d": rng.normal(size=(2, 3, 2))}
        cams.append(cam)
    return cams


def test_round_trip_bit_identical(tmp_path):
    cams = random_cameras(7)
    path = tmp_path / "c.pcam"
    porient.write_cameras(path, cams, units="mm", offset=[4.5e5, 5.2e6, 0.1], origin="corner")
    hdr, back = porient.read_cameras(path, with_header=True)
    assert hdr["units"] == "mm" and hdr["origin"] == "corner" and hdr["yaxis"] == "down"
    assert hdr["offset"].tolist() == [4.5e5, 5.2e6, 0.1]
    assert [c["name"] for c in back] == [c["name"] for c in cams]
    for a, b in zip(cams, back):
        assert b["size"] == (1280, 960)
        assert np.array_equal(a["P"], b["P"])  # the same doubles
        assert ("cov" in b) == ("cov" in a)
        if "cov" in a:
            assert np.array_equal(a["cov"], b["cov"])
        if "grid" in a:
            assert np.array_equal(a["grid"]["d"], b["grid"]["d"])
    # writing again gives the same text
    assert porient.format_cameras(back, units="mm", offset=hdr["offset"], origin="corner") == \
        path.read_text()


def test_readers_agree_and_io_errors(tmp_path):
    """read_cameras (po_exchange_read_path), parse_cameras (two-call po_exchange_read) and
    parse_cameras_alloc (po_exchange_read_alloc) give the same cameras; a missing file is an
    I/O error, a bad file a ParseError with its line, through every reader."""
    cams = random_cameras(5)
    path = tmp_path / "c.pcam"
    porient.write_cameras(path, cams)
    text = path.read_bytes()
    assert text == porient.format_cameras(cams).encode()  # write_path = buffer writer
    a = porient.read_cameras(path)
    b = porient.parse_cameras(text)
    c = porient.parse_cameras_alloc(text)
    for x, y, z in zip(a, b, c):
        assert x["name"] == y["name"] == z["name"]
        assert np.array_equal(x["P"], y["P"]) and np.array_equal(x["P"], z["P"])
        if "grid" in x:
            assert np.array_equal(x["grid"]["d"], z["grid"]["d"])
    with pytest.raises(porient.PorientIOError):
        porient.read_cameras(tmp_path / "missing.pcam")
    with pytest.raises(porient.PorientIOError):
        porient.write_cameras(tmp_path / "no" / "such" / "dir.pcam", cams)
    bad = text.replace(b"end", b"", 1)
    with pytest.raises(porient.ParseError, match="line"):
        porient.parse_cameras_alloc(bad)


def test_derived_krx_match_decomposition():
    P = vgg_P(3)
    text = porient.format_cameras([{"name": "h3", "size": (768, 576), "P": P}], derived=True)
    cam = porient.parse_cameras(text)[0]
    K, R, X0 = porient.decompose_krx(P)
    np.testing.assert_allclose(cam["K"], K, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(cam["R"], R, atol=1e-12)
    np.testing.assert_allclose(cam["X0"], X0, atol=1e-12)


def test_parse_errors_carry_line():
    good = (DATA / "exchange" / "good.pcam").read_text()
    cams = porient.parse_cameras(good)
    assert cams[0]["name"] == "house.000"
    assert np.array_equal(cams[0]["P"], vgg_P(0))
    assert cams[1]["grid"]["d"].shape == (2, 3, 2)
    bad = good.replace("size 768 576", "size 768,5 576", 1)
    with pytest.raises(porient.ParseError, match="line 8:"):
        porient.parse_cameras(bad)
    index = (DATA / "exchange" / "bad" / "index.txt").read_text().split("\n")
    for row in index:
        if not row or row.startswith("#"):
            continue
        name, line, why = row.split(" ", 2)
        with pytest.raises(porient.ParseError, match=f"line {line}:") as e:
            porient.read_cameras(DATA / "exchange" / "bad" / name)
        assert why in str(e.value), (name, str(e.value))


def test_grid_correct_uncorrect():
    g = {"nx": 4, "ny": 3, "x0": -0.5, "y0": -0.5, "dx": 256.0, "dy": 288.0,
         "d": rng.uniform(-2, 2, size=(3, 4, 2))}
    for _ in range(50):
        xa = rng.uniform(0, 768, 2)
        x = porient.correct_point(g, xa)
        np.testing.assert_allclose(x, xa - porient.grid_eval(g, *xa), atol=1e-12)
        np.testing.assert_allclose(porient.uncorrect_point(g, x), xa, atol=1e-9)
    # at a node the value is the node's
    np.testing.assert_allclose(porient.grid_eval(g, -0.5 + 256, -0.5 + 288), g["d"][1, 1])
    with pytest.raises(porient.InvalidArgumentError):
        porient.grid_eval(dict(g, nx=1, d=np.zeros((3, 1, 2))), 0, 0)


def test_convention_and_offset():
    np.testing.assert_array_equal(porient.convention_matrix("centre", "down"),
                                  [[1, 0, -0.5], [0, 1, -0.5], [0, 0, 1]])
    P = vgg_P(1)
    o = np.array([1000.0, -2000.0, 30.0])
    Pw = porient.camera_remove_offset(P, o)
    X = np.array([0.3, -0.1, -5.0])
    a = P @ np.append(X, 1)
    b = Pw @ np.append(X + o, 1)
    np.testing.assert_allclose(a, b, rtol=1e-9)


def test_vgg_pix4d(tmp_path):
    P = porient.read_vgg(HOUSE / "3D" / "house.002.P")
    assert np.array_equal(P, vgg_P(2))
    porient.write_vgg(tmp_path / "x.P", P)
    assert np.array_equal(porient.read_vgg(tmp_path / "x.P"), P)
    cams = [{"name": f"h{i}", "P": vgg_P(i)} for i in range(3)]
    porient.write_pix4d(tmp_path / "p.txt", cams, offset=[1, 2, 3.5], offset_path=tmp_path / "o.xyz")
    back, off = porient.read_pix4d(tmp_path / "p.txt", tmp_path / "o.xyz")
    assert off.tolist() == [1, 2, 3.5]
    for a, b in zip(cams, back):
        assert np.array_equal(a["P"], b["P"]) and b["size"] == (0, 0)
    (tmp_path / "bad.txt").write_text("a 1 2 3\n")
    with pytest.raises(porient.ParseError, match="line 1:"):
        porient.read_pix4d(tmp_path / "bad.txt")


def test_colmap_against_opencv_projection(tmp_path):
    cv2 = pytest.importorskip("cv2")
    # a COLMAP model written by hand: PINHOLE, quaternion w first, world -> camera
    q = np.array([0.9, 0.1, -0.3, 0.2])
    q /= np.linalg.norm(q)
    t = np.array([0.2, -0.1, 5.0])
    (tmp_path / "cameras.txt").write_text("1 PINHOLE 640 480 700 710 320 240\n")
    (tmp_path / "images.txt").write_text(
        "# comment\n3 " + " ".join("%.17g" % v for v in q) + " 0.2 -0.1 5 1 view.png\n\n")
    X = rng.uniform(-1, 1, size=(20, 3))
    # OpenCV's projection with the rotation from the quaternion (scipy-free: Rodrigues)
    w, x, y, z = q
    angle = 2 * np.arccos(w)
    rvec = np.array([x, y, z]) / np.sin(angle / 2) * angle
    K = np.array([[700, 0, 320], [0, 710, 240], [0, 0, 1.0]])
    uv, _ = cv2.projectPoints(X, rvec, t, K, None)  # COLMAP pixel convention: corner
    uv = uv.reshape(-1, 2)
    for origin, shift in (("corner", 0.0), ("centre", 0.5)):
        cam = porient.read_colmap(tmp_path / "cameras.txt", tmp_path / "images.txt",
                                  origin=origin)[0]
        assert cam["name"] == "view.png" and cam["size"] == (640, 480)
        h = (cam["P"] @ np.hstack([X, np.ones((20, 1))]).T).T
        np.testing.assert_allclose(h[:, :2] / h[:, 2:], uv - shift, atol=1e-9)
        porient.write_colmap(tmp_path / "c2.txt", tmp_path / "i2.txt", [cam], origin=origin)
        back = porient.read_colmap(tmp_path / "c2.txt", tmp_path / "i2.txt", origin=origin)[0]
        Pa, Pb = cam["P"] / np.linalg.norm(cam["P"]), back["P"] / np.linalg.norm(back["P"])
        assert min(np.abs(Pa - Pb).max(), np.abs(Pa + Pb).max()) < 1e-13
    with pytest.raises(porient.UnsupportedError):
        porient.write_colmap(tmp_path / "c3.txt", tmp_path / "i3.txt",
                             [{"name": "h", "size": (768, 576), "P": vgg_P(0)}])
