"""Bad input through the binding (issue 12 §6): the errors the C library now returns where
it used to return garbage with PO_OK, write what its readers refuse, or crash."""

import numpy as np
import pytest

import porient

P1 = np.array([[800.0, 0, 320, 0], [0, 800, 240, 0], [0, 0, 1, 0]])
P2 = np.array([[780.0, 30, 330, -800], [-20, 810, 250, 40], [0.02, 0.01, 1, 0.1]])


def epipoles():
    e1, e2 = porient.epipoles_from_projections(P1, P2)
    return e1 / e1[2], e2 / e2[2]


def test_distances_at_the_epipoles_are_degenerate():
    F = porient.fundamental_from_projections(P1, P2)
    e1, e2 = epipoles()
    with pytest.raises(porient.DegenerateError):
        porient.sampson_distance(F, e1[None, :2], e2[None, :2])
    with pytest.raises(porient.DegenerateError):
        porient.symmetric_epipolar_distance(F, e1[None, :2], e2[None, :2])
    d = porient.sampson_distance(F, e1[None, :2] + 1, e2[None, :2] + 1)
    assert np.all(np.isfinite(d))


def test_triangulate_optimal_at_the_epipoles_is_degenerate():
    e1, e2 = epipoles()
    with pytest.raises(porient.DegenerateError):
        porient.triangulate_optimal(P1, P2, e1, e2)


def test_conditioning_of_copies_is_degenerate():
    with pytest.raises(porient.DegenerateError):
        porient.conditioning2(np.tile([0.1, 0.7], (20, 1)))  # the mean is not exact


def test_fundamental_from_orientation_with_a_huge_entry_is_finite():
    K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
    R = np.eye(3)
    R[1, 1] = 1e300
    F = porient.fundamental_from_orientation(K, np.eye(3), K, R, [1, 0.2, 0.1])
    assert np.all(np.isfinite(F))
    np.testing.assert_allclose(np.linalg.norm(F), 1.0, rtol=1e-14)


def test_nan_is_never_incident():
    X, Y = np.array([0.3, -0.2, 0.5, 1]), np.array([1, 0.4, -0.3, 1.0])
    L = porient.join_points3(X, Y)
    assert porient.incident_point_line3(X, L)
    X[0] = np.nan
    assert not porient.incident_point_line3(X, L)


def test_grid_with_a_nan_node():
    d = np.full((2, 2, 2), 0.5)
    grid = {"nx": 2, "ny": 2, "x0": 0.0, "y0": 0.0, "dx": 10.0, "dy": 10.0, "d": d}
    np.testing.assert_allclose(porient.grid_eval(grid, 1, 1), [0.5, 0.5])
    d[1, 1, 0] = np.nan
    with pytest.raises(porient.NonFiniteError):
        porient.grid_eval(grid, 1, 1)


def test_writers_refuse_what_their_readers_refuse(tmp_path):
    cam = {"name": "a", "size": (640, 480), "P": P1}
    with pytest.raises(porient.InvalidArgumentError):
        porient.write_pix4d(tmp_path / "p.txt", [cam, dict(cam)])  # a name twice
    with pytest.raises(porient.InvalidArgumentError):
        porient.write_colmap(tmp_path / "c.txt", tmp_path / "i.txt", [cam, dict(cam)])
    flat = P1.copy()
    flat[2, :3] = 0  # singular left 3×3: po_vgg_read refuses it
    with pytest.raises(porient.DegenerateError):
        porient.write_vgg(tmp_path / "x.P", flat)
    porient.write_pix4d(tmp_path / "p.txt", [cam, dict(cam, name="caf\u00e9")])
    back, _ = porient.read_pix4d(tmp_path / "p.txt")
    assert [c["name"] for c in back] == ["a", "caf\u00e9"]


def test_writers_leave_a_short_buffer_untouched():
    # cap = needed (no room for the NUL): PO_EWORKSPACE, needed set, not a byte written
    import ctypes

    from porient import exchange as ex

    P = np.ascontiguousarray(np.hstack([np.diag([1000.0, 1000.0, 1.0]), [[1.0], [2.0], [3.0]]]))
    off = np.array([1.5, -2.25, 1e6])
    calls = [lambda b, c, n: ex._vgg_write(ex.ptr(P), b, c, n),
             lambda b, c, n: ex._pix_write_offset(ex.ptr(off), b, c, n)]
    for call in calls:
        need = ex.c_size(0)
        assert call(None, 0, ctypes.byref(need)) == ex.PO_EWORKSPACE
        full = need.value
        assert full > 0
        buf = ctypes.create_string_buffer(b"#" * (full + 8), full + 8)
        assert call(buf, full, ctypes.byref(need)) == ex.PO_EWORKSPACE
        assert need.value == full
        assert buf.raw == b"#" * (full + 8)
        assert call(buf, full + 1, ctypes.byref(need)) == 0
        assert len(buf.value) == full
