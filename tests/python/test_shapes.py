"""Arrays as OpenCV users pass them (issue 16): points as (n,2), (n,3) and cv2's (n,1,2),
float32 or float64, or lists, give the same results; a matrix argument must have its
shape, not only its number of entries (a (4,3) array for a 3×4 P was silently reshaped)."""

import numpy as np
import pytest

import porient

rng = np.random.default_rng(7)
K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
P = porient.compose_krx(K, porient.rotation_from_opk(0.1, -0.2, 0.3), [0.5, -0.3, -6])
X = rng.uniform(-1, 1, (12, 3))
xh = (P @ np.c_[X, np.ones(12)].T).T
x = xh[:, :2] / xh[:, 2:]


def test_point_layouts_agree():
    """(n,2), (n,3) homogeneous at another scale, (n,1,2) float32 and a list: one DLT."""
    ref = porient.dlt(x, X)
    for pts, tol in ((3.0 * np.c_[x, np.ones(12)], 1e-9),
                     (x.reshape(-1, 1, 2), 1e-12),
                     (x.tolist(), 1e-12),
                     (x.astype(np.float32).reshape(-1, 1, 2), 1e-3)):
        Pn = porient.dlt(pts, X)
        Pn = Pn * np.sign(np.vdot(Pn, ref))
        assert np.abs(Pn - ref).max() < tol * np.abs(ref).max()
    X1 = X.reshape(-1, 1, 3).astype(np.float32)
    assert porient.dlt(x, X1).shape == (3, 4)


def test_point_layout_errors_name_the_argument():
    with pytest.raises(porient.InvalidArgumentError, match=r"x1: image points must be \(n,2\)"):
        porient.fundamental_8pt(np.zeros((8, 4)), x[:8])
    with pytest.raises(porient.InvalidArgumentError, match=r"got shape \(8, 2, 1\)"):
        porient.fundamental_8pt(x[:8, :, None], x[:8])


@pytest.mark.parametrize("call", [
    lambda: porient.decompose_krx(P.T),                  # (4,3): the example
    lambda: porient.decompose_krx(P.reshape(-1)),        # flat 12
    lambda: porient.epipoles_from_fundamental(np.eye(3).reshape(-1)),
    lambda: porient.essential_project(np.eye(3)[:, :2]),
    lambda: porient.calibration_to_params(K.reshape(1, 9)),
    lambda: porient.trifocal_epipoles(np.zeros(27)),
    lambda: porient.fundamental_from_projections(P, P.T),
])
def test_matrix_of_another_shape_is_an_error(call):
    with pytest.raises(porient.InvalidArgumentError, match="must (be a|have shape)"):
        call()


def test_matrix_as_nested_list_is_accepted():
    assert np.allclose(porient.decompose_krx(P.tolist())[0], porient.decompose_krx(P)[0])
