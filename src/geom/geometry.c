/*
 * EN §2 / DE §2: homogeneous points, lines and planes; join ∧ and meet ∩; Plücker lines;
 * the Jacobians A(X) (6×4) and B(L) (4×4); incidence tests; Hartley conditioning.
 */
#include <math.h>

#include "conditioning.h"
#include "internal.h"
#include "porient/geometry.h"

void po_join_points2(const double x[3], const double y[3], double l[3])
{
    poi_cross3(x, y, l); /* l = x ∧ y = x × y */
}

void po_meet_lines2(const double l[3], const double m[3], double x[3])
{
    poi_cross3(l, m, x); /* x = l ∩ m = l × m */
}

void po_join_points3(const double X[4], const double Y[4], double L[6])
{
    /* DE (1): L = (X4·Y − Y4·X ; X × Y); computed into locals so L may alias nothing */
    double L0 = X[3] * Y[0] - Y[3] * X[0];
    double L1 = X[3] * Y[1] - Y[3] * X[1];
    double L2 = X[3] * Y[2] - Y[3] * X[2];
    double L3 = X[1] * Y[2] - X[2] * Y[1];
    double L4 = X[2] * Y[0] - X[0] * Y[2];
    double L5 = X[0] * Y[1] - X[1] * Y[0];
    L[0] = L0; L[1] = L1; L[2] = L2; L[3] = L3; L[4] = L4; L[5] = L5;
}

void po_line_dual(const double L[6], double Lbar[6])
{
    Lbar[0] = L[3]; Lbar[1] = L[4]; Lbar[2] = L[5];
    Lbar[3] = L[0]; Lbar[4] = L[1]; Lbar[5] = L[2];
}

void po_meet_planes(const double A[4], const double B[4], double L[6])
{
    /* EN §2: the dual of A ∩ B is A ∧ B, the join formula applied to the plane vectors */
    double Lbar[6];
    po_join_points3(A, B, Lbar);
    po_line_dual(Lbar, L);
}

void po_join_point_line(const double X[4], const double L[6], double A[4])
{
    /* A = X ∧ L = Aᵀ(X) L̄ = −B(L) X, with X = (U, V, W, T) */
    const double U = X[0], V = X[1], W = X[2], T = X[3];
    double a0 = T * L[3] + W * L[1] - V * L[2];
    double a1 = T * L[4] - W * L[0] + U * L[2];
    double a2 = T * L[5] + V * L[0] - U * L[1];
    double a3 = -(U * L[3] + V * L[4] + W * L[5]);
    A[0] = a0; A[1] = a1; A[2] = a2; A[3] = a3;
}

void po_meet_line_plane(const double L[6], const double A[4], double X[4])
{
    /* X = A ∩ L = Aᵀ(A) L = −B(L̄) A, with A = (a, b, c, d) */
    const double a = A[0], b = A[1], c = A[2], d = A[3];
    double x0 = d * L[0] + c * L[4] - b * L[5];
    double x1 = d * L[1] - c * L[3] + a * L[5];
    double x2 = d * L[2] + b * L[3] - a * L[4];
    double x3 = -(a * L[0] + b * L[1] + c * L[2]);
    X[0] = x0; X[1] = x1; X[2] = x2; X[3] = x3;
}

double po_line_plucker(const double L[6])
{
    return L[0] * L[3] + L[1] * L[4] + L[2] * L[5];
}

void po_join_matrix_point(const double X[4], double A[24])
{
    /* A(X) of EN §2, rows as printed, X = (U, V, W, T) */
    const double U = X[0], V = X[1], W = X[2], T = X[3];
    const double M[24] = {
        T, 0, 0, -U,
        0, T, 0, -V,
        0, 0, T, -W,
        0, -W, V, 0,
        W, 0, -U, 0,
        -V, U, 0, 0,
    };
    int i;
    for (i = 0; i < 24; i++)
        A[i] = M[i];
}

void po_join_matrix_line(const double L[6], double B[16])
{
    /* B(L) of EN §2 as printed */
    const double M[16] = {
        0, L[2], -L[1], -L[3],
        -L[2], 0, L[0], -L[4],
        L[1], -L[0], 0, -L[5],
        L[3], L[4], L[5], 0,
    };
    int i;
    for (i = 0; i < 16; i++)
        B[i] = M[i];
}

void po_skew(const double x[3], double S[9])
{
    /* S(x) y = x × y (EN §5.1 S_T, DE §4.1 S_X) */
    poi_skew3(x, S);
}

po_status po_normalize(size_t dim, double *v)
{
    if (!v || dim == 0 || dim > 64)
        return PO_EINVAL;
    if (!poi_finite(v, dim))
        return PO_ENONFINITE;
    if (poi_scale_unit(v, dim) == 0.0)
        return PO_EDEGENERATE;
    return PO_OK;
}

po_status po_normalize_euclidean(size_t dim, double *v)
{
    double w;
    size_t i;
    if (!v || dim == 0 || dim > 64)
        return PO_EINVAL;
    if (!poi_finite(v, dim))
        return PO_ENONFINITE;
    w = v[dim - 1];
    if (!(fabs(w) > 1e-15 * poi_norm(v, dim)))
        return PO_EDEGENERATE;
    for (i = 0; i + 1 < dim; i++)
        v[i] /= w;
    v[dim - 1] = 1.0;
    return PO_OK;
}

/* Scale-free residual r / (‖a‖ ‖b‖), or a value > any tolerance for zero/non-finite input. */
static int small_residual(double r, double na, double nb, double tol)
{
    double d = na * nb;
    if (!(d > 0.0) || !isfinite(d) || !isfinite(r))
        return 0;
    return fabs(r) / d <= tol;
}

int po_incident_point_line2(const double x[3], const double l[3], double tol)
{
    return small_residual(poi_dot3(x, l), poi_norm(x, 3), poi_norm(l, 3), tol);
}

int po_incident_point_plane(const double X[4], const double A[4], double tol)
{
    return small_residual(poi_dot4(X, A), poi_norm(X, 4), poi_norm(A, 4), tol);
}

int po_incident_point_line3(const double X[4], const double L[6], double tol)
{
    double A[4];
    po_join_point_line(X, L, A); /* X ∧ L vanishes iff X lies on L */
    return small_residual(poi_norm(A, 4), poi_norm(X, 4), poi_norm(L, 6), tol);
}

int po_lines_intersect(const double L[6], const double M[6], double tol)
{
    double Mbar[6], r = 0.0;
    int i;
    po_line_dual(M, Mbar);
    for (i = 0; i < 6; i++)
        r += L[i] * Mbar[i]; /* ⟨L, M⟩ = Lᵀ M̄ (EN §2) */
    return small_residual(r, poi_norm(L, 6), poi_norm(M, 6), tol);
}

double poi_det4(const double a[4], const double b[4], const double c[4], const double d[4])
{
    /* Laplace expansion by the 2×2 minors of the first two and the last two rows */
    double s01 = a[0] * b[1] - a[1] * b[0], c23 = c[2] * d[3] - c[3] * d[2];
    double s02 = a[0] * b[2] - a[2] * b[0], c13 = c[1] * d[3] - c[3] * d[1];
    double s03 = a[0] * b[3] - a[3] * b[0], c12 = c[1] * d[2] - c[2] * d[1];
    double s12 = a[1] * b[2] - a[2] * b[1], c03 = c[0] * d[3] - c[3] * d[0];
    double s13 = a[1] * b[3] - a[3] * b[1], c02 = c[0] * d[2] - c[2] * d[0];
    double s23 = a[2] * b[3] - a[3] * b[2], c01 = c[0] * d[1] - c[1] * d[0];
    return s01 * c23 - s02 * c13 + s03 * c12 + s12 * c03 - s13 * c02 + s23 * c01;
}

/* Hartley conditioning of the finite points (conditioning.h: two passes, RMS distance √e) */
po_status po_conditioning2(size_t n, const double *x, double T[9])
{
    poi_cond2 c;
    po_status st;
    if (!T || !x || !poi_count_ok(n))
        return PO_EINVAL;
    if (n == 0)
        return PO_ETOOFEW;
    if (!poi_finite(x, 3 * n))
        return PO_ENONFINITE;
    if ((st = poi_cond2_points(n, x, POI_COND_SKIP_INF, &c)) != PO_OK)
        return st;
    poi_cond2_matrix(&c, T);
    return PO_OK;
}

po_status po_conditioning3(size_t n, const double *X, double T[16])
{
    poi_cond3 c;
    po_status st;
    int i;
    if (!T || !X || !poi_count_ok(n))
        return PO_EINVAL;
    if (n == 0)
        return PO_ETOOFEW;
    if (!poi_finite(X, 4 * n))
        return PO_ENONFINITE;
    if ((st = poi_cond3_points(n, X, NULL, POI_COND_SKIP_INF, &c)) != PO_OK)
        return st;
    for (i = 0; i < 16; i++)
        T[i] = 0.0;
    for (i = 0; i < 3; i++) {
        T[5 * i] = c.s;
        T[4 * i + 3] = -c.s * c.c[i];
    }
    T[15] = 1.0;
    return PO_OK;
}
