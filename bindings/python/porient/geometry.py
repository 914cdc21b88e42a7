"""EN §2: homogeneous points, lines, planes; Plücker lines; join and meet."""

import ctypes

import numpy as np

from ._lib import c_double_p, c_int, c_size, check, fn, ptr, rows, vec

__all__ = [
    "join_points2", "meet_lines2", "join_points3", "meet_planes", "join_point_line",
    "meet_line_plane", "line_dual", "line_plucker", "join_matrix_point", "join_matrix_line",
    "skew", "normalize", "normalize_euclidean", "incident_point_line2", "incident_point_plane",
    "incident_point_line3", "lines_intersect", "conditioning2", "conditioning3",
]


def _binary(name, na, nb, nout):
    f = fn(name, None, c_double_p, c_double_p, c_double_p)

    def call(a, b):
        a, b, out = vec(a, na, "first"), vec(b, nb, "second"), np.empty(nout)
        f(ptr(a), ptr(b), ptr(out))
        return out

    return call


join_points2 = _binary("po_join_points2", 3, 3, 3)
join_points2.__doc__ = "Line l = x ∧ y = x × y through two 2D points (3-vectors)."
meet_lines2 = _binary("po_meet_lines2", 3, 3, 3)
meet_lines2.__doc__ = "Point x = l ∩ m = l × m of two 2D lines."
join_points3 = _binary("po_join_points3", 4, 4, 6)
join_points3.__doc__ = "Plücker line L = X ∧ Y = (X4·Y − Y4·X ; X × Y), DE (1)."
meet_planes = _binary("po_meet_planes", 4, 4, 6)
meet_planes.__doc__ = "Line L = A ∩ B of two planes (L̄ = A ∧ B)."
join_point_line = _binary("po_join_point_line", 4, 6, 4)
join_point_line.__doc__ = "Plane A = X ∧ L through a point and a line."
meet_line_plane = _binary("po_meet_line_plane", 6, 4, 4)
meet_line_plane.__doc__ = "Point X = A ∩ L of a line and a plane."


def _unary(name, nin, nout, shape):
    f = fn(name, None, c_double_p, c_double_p)

    def call(a):
        a, out = vec(a, nin), np.empty(nout)
        f(ptr(a), ptr(out))
        return out.reshape(shape)

    return call


line_dual = _unary("po_line_dual", 6, 6, (6,))
line_dual.__doc__ = "Dual line L̄ = (L4, L5, L6, L1, L2, L3)."
join_matrix_point = _unary("po_join_matrix_point", 4, 24, (6, 4))
join_matrix_point.__doc__ = "A(X), 6×4: X ∧ Y = A(X) Y."
join_matrix_line = _unary("po_join_matrix_line", 6, 16, (4, 4))
join_matrix_line.__doc__ = "B(L), 4×4 as printed in EN §2."
skew = _unary("po_skew", 3, 9, (3, 3))
skew.__doc__ = "Skew-symmetric S(x) with S(x) y = x × y."

_plucker = fn("po_line_plucker", ctypes.c_double, c_double_p)


def line_plucker(L):
    """Plücker condition L1·L4 + L2·L5 + L3·L6 (zero for a valid line)."""
    return float(_plucker(ptr(vec(L, 6))))


_normalize = fn("po_normalize", c_int, c_size, c_double_p)
_normalize_e = fn("po_normalize_euclidean", c_int, c_size, c_double_p)


def normalize(v):
    """Spherically normalised copy v/‖v‖; raises DegenerateError for v = 0."""
    a = np.array(v, dtype=np.float64).reshape(-1)
    check(_normalize(a.size, ptr(a)), "normalize")
    return a


def normalize_euclidean(v):
    """Copy with last coordinate 1; raises DegenerateError for an element at infinity."""
    a = np.array(v, dtype=np.float64).reshape(-1)
    check(_normalize_e(a.size, ptr(a)), "normalize_euclidean")
    return a


def _incidence(name, na, nb):
    f = fn(name, c_int, c_double_p, c_double_p, ctypes.c_double)

    def call(a, b, tol=1e-12):
        return bool(f(ptr(vec(a, na)), ptr(vec(b, nb)), float(tol)))

    return call


incident_point_line2 = _incidence("po_incident_point_line2", 3, 3)
incident_point_line2.__doc__ = "True if |xᵀl|/(‖x‖‖l‖) ≤ tol."
incident_point_plane = _incidence("po_incident_point_plane", 4, 4)
incident_point_plane.__doc__ = "True if |XᵀA|/(‖X‖‖A‖) ≤ tol."
incident_point_line3 = _incidence("po_incident_point_line3", 4, 6)
incident_point_line3.__doc__ = "True if ‖X ∧ L‖/(‖X‖‖L‖) ≤ tol."
lines_intersect = _incidence("po_lines_intersect", 6, 6)
lines_intersect.__doc__ = "True if |LᵀM̄|/(‖L‖‖M‖) ≤ tol (the lines meet, or are parallel)."

_cond2 = fn("po_conditioning2", c_int, c_size, c_double_p, c_double_p)
_cond3 = fn("po_conditioning3", c_int, c_size, c_double_p, c_double_p)


def conditioning2(x):
    """Hartley conditioning 3×3 T of image points (n,2)/(n,3): centroid 0, RMS distance √2."""
    from ._lib import points2
    a = points2(x)
    T = np.empty((3, 3))
    check(_cond2(a.shape[0], ptr(a), ptr(T)), "conditioning2")
    return T


def conditioning3(X):
    """Hartley conditioning 4×4 T of object points (n,3)/(n,4): centroid 0, RMS √3."""
    from ._lib import points3
    a = points3(X)
    T = np.empty((4, 4))
    check(_cond3(a.shape[0], ptr(a), ptr(T)), "conditioning3")
    return T


del rows
