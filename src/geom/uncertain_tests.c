/*
 * Tests of relations between uncertain geometric entities (Förstner 2000b, "Repräsentation
 * und Prüfung von Beziehungen unsicherer geometrischer Elemente im Raum", cited in DE §1;
 * Heuel & Förstner 2001; Förstner & Wrobel, Photogrammetric Computer Vision, §10.4–10.6).
 *
 * Every relation is a set of bilinear constraints d(a, b) = 0 of the two homogeneous
 * entities a, b with the EN §2 primitives (incidence products, joins). To first order
 * Σdd = Ja Σaa Jaᵀ + Jb Σbb Jbᵀ, and T = dᵀ Σdd⁻¹ d is χ²-distributed with as many degrees
 * of freedom as the relation has independent constraints. Where d has more entries than
 * independent constraints (a point on a 3D line: 4 entries, 2 constraints; two identical 2D
 * points: 3, 2) d is reduced to the subspace it lives in before inverting, so that the
 * inverse is regular; the covariances of homogeneous vectors may be singular (a Euclidean
 * point has rank 2 in 2D) as long as the reduced Σdd is not.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "porient/geometry.h"
#include "uncertain.h"
#define LA_N 3
#include "small_tmpl.h"
#define LA_N 4
#include "small_tmpl.h"
#define LA_N 6
#include "small_tmpl.h"

/* a covariance is symmetric when |C_ij − C_ji| ≤ SYM_TOL·max|C| (the rounding of J Σ Jᵀ
 * products), positive semi-definite when its smallest eigenvalue is ≥ −PSD_TOL·λmax */
#define SYM_TOL 1e-10
#define PSD_TOL 1e-10
/* the reduced Σdd counts as singular when its smallest eigenvalue is ≤ SING_TOL times the
 * largest the covariances could give (‖J‖²‖Σ‖ summed): the test would then divide by a
 * variance that the given covariances do not determine */
#define SING_TOL 1e-12
/* a 3D line must satisfy the Plücker condition to this relative accuracy, |LᵀL̄|/2 ≤ tol ‖L‖² */
#define PLUCKER_TOL 1e-8

static double maxabs(size_t n, const double *v)
{
    double m = 0.0;
    size_t i;
    for (i = 0; i < n; i++)
        if (fabs(v[i]) > m)
            m = fabs(v[i]);
    return m;
}

po_status poi_check_cov(int n, const double *C)
{
    double S[36], w[POI_MAXN], V[36], m;
    int i, j;
    if (!C)
        return PO_OK;
    if (n < 1 || n > POI_MAXN)
        return PO_EINVAL;
    if (!poi_finite(C, (size_t)(n * n)))
        return PO_ENONFINITE;
    m = maxabs((size_t)(n * n), C);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            if (fabs(C[n * i + j] - C[n * j + i]) > SYM_TOL * m)
                return PO_EINVAL;
    if (n == 3 || n == 4 || n == 6) {
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++)
                S[n * i + j] = 0.5 * (C[n * i + j] + C[n * j + i]);
        if (n == 3)
            poi_jacobi_3(S, NULL, 1e-32, 30, w, V);
        else if (n == 4)
            poi_jacobi_4(S, NULL, 1e-32, 30, w, V);
        else
            poi_jacobi_6(S, NULL, 1e-32, 30, w, V);
    } else if (poi_eig_sym(n, C, w, NULL) != PO_OK) {
        return PO_EINVAL;
    }
    if (w[0] < -PSD_TOL * fmax(w[n - 1], 0.0) || !(w[n - 1] >= 0.0))
        return PO_EINVAL;
    return PO_OK;
}

/* S (m×m) += J C Jᵀ for J m×n, C n×n (C NULL: nothing); *bound += ‖J‖²_F · max|C| */
static void add_sandwich(int m, int n, const double *J, const double *C, double *S,
                         double *bound)
{
    int a, b, i, j;
    double nj = 0.0;
    if (!C)
        return;
    for (a = 0; a < m; a++)
        for (b = 0; b < m; b++) {
            double s = 0.0;
            for (i = 0; i < n; i++)
                for (j = 0; j < n; j++)
                    s += J[n * a + i] * C[n * i + j] * J[n * b + j];
            S[m * a + b] += s;
        }
    for (i = 0; i < m * n; i++)
        nj += J[i] * J[i];
    *bound += nj * maxabs((size_t)(n * n), C);
}

/* T = d²/σd² (m = 1) or dᵀ Σ⁻¹ d for a 2×2 Σ (m = 2); PO_EINVAL when Σ is singular
 * relative to bound (the covariances leave the constraints without variance) */
static po_status statistic(int m, const double *d, const double *S, double bound, double *T)
{
    double t;
    if (m == 1) {
        if (!(S[0] > SING_TOL * bound))
            return PO_EINVAL;
        t = d[0] * d[0] / S[0];
    } else {
        double s01 = 0.5 * (S[1] + S[2]), det = S[0] * S[3] - s01 * s01;
        double tr = S[0] + S[3], lmin = 0.5 * (tr - sqrt(fmax(tr * tr - 4.0 * det, 0.0)));
        if (!(lmin > SING_TOL * bound) || !(det > 0.0))
            return PO_EINVAL;
        t = (S[3] * d[0] * d[0] - 2.0 * s01 * d[0] * d[1] + S[0] * d[1] * d[1]) / det;
    }
    if (!isfinite(t))
        return PO_ENONFINITE;
    *T = t;
    return PO_OK;
}

/* the common checks of two entities of sizes na, nb and their covariances */
static po_status check_pair(int na, const double *a, const double *ca, int nb, const double *b,
                            const double *cb, const double *T)
{
    po_status st;
    if (!a || !b || !T)
        return PO_EINVAL;
    if (!poi_finite(a, (size_t)na) || !poi_finite(b, (size_t)nb))
        return PO_ENONFINITE;
    if ((st = poi_check_cov(na, ca)) != PO_OK || (st = poi_check_cov(nb, cb)) != PO_OK)
        return st;
    if (!(poi_norm(a, (size_t)na) > 0.0) || !(poi_norm(b, (size_t)nb) > 0.0))
        return PO_EDEGENERATE;
    return PO_OK;
}

/* one incidence product d = aᵀb of two n-vectors (point–line in 2D, point–plane in 3D):
 * ∂d/∂a = bᵀ, ∂d/∂b = aᵀ, χ²(1) */
static po_status test_incidence(int n, const double *a, const double *ca, const double *b,
                                const double *cb, double *T)
{
    double S = 0.0, bound = 0.0, d = 0.0;
    int i;
    po_status st = check_pair(n, a, ca, n, b, cb, T);
    if (st != PO_OK)
        return st;
    for (i = 0; i < n; i++)
        d += a[i] * b[i];
    add_sandwich(1, n, b, ca, &S, &bound);
    add_sandwich(1, n, a, cb, &S, &bound);
    return statistic(1, &d, &S, bound, T);
}

po_status po_test_point_line2(const double x[3], const double cov_x[9], const double l[3],
                              const double cov_l[9], double *statistic_out)
{
    /* x ∈ l ⟺ xᵀl = 0 (EN §2), σd² = lᵀΣxx l + xᵀΣll x */
    return test_incidence(3, x, cov_x, l, cov_l, statistic_out);
}

po_status po_test_point_plane(const double X[4], const double cov_X[16], const double A[4],
                              const double cov_A[16], double *statistic_out)
{
    /* X ∈ A ⟺ XᵀA = 0 */
    return test_incidence(4, X, cov_X, A, cov_A, statistic_out);
}

/*
 * The Jacobian of d with respect to a Plücker line, projected onto the tangent space of
 * the Plücker quadric at L: G := G (I − L̄L̄ᵀ/‖L‖²) for G m×6. A valid line moves only in
 * directions δL with L̄ᵀδL = 0 (the gradient of L1L4 + L2L5 + L3L6 is L̄); the component of a
 * caller's ΣLL along L̄ describes no line and must not enter the test. So ΣLL may have
 * rank 4 (a unit line: Plücker and scale), 5 or 6: the test is the same.
 */
static void plucker_project(int m, const double L[6], double *G)
{
    double Lb[6], nn = 0.0;
    int a, i;
    po_line_dual(L, Lb);
    for (i = 0; i < 6; i++)
        nn += Lb[i] * Lb[i];
    for (a = 0; a < m; a++) {
        double s = 0.0;
        for (i = 0; i < 6; i++)
            s += G[6 * a + i] * Lb[i];
        for (i = 0; i < 6; i++)
            G[6 * a + i] -= s * Lb[i] / nn;
    }
}

static int plucker_valid(const double L[6])
{
    double n = poi_norm(L, 6);
    return fabs(po_line_plucker(L)) <= PLUCKER_TOL * n * n;
}

po_status po_test_lines_intersect(const double L[6], const double cov_L[36], const double M[6],
                                  const double cov_M[36], double *statistic_out)
{
    /* L, M coplanar ⟺ Lᵀ M̄ = 0 (EN §2): ∂d/∂L = M̄ᵀ, ∂d/∂M = L̄ᵀ, one constraint */
    double Lb[6], Mb[6], S = 0.0, bound = 0.0, d = 0.0;
    int i;
    po_status st = check_pair(6, L, cov_L, 6, M, cov_M, statistic_out);
    if (st != PO_OK)
        return st;
    if (!plucker_valid(L) || !plucker_valid(M))
        return PO_EINVAL;
    po_line_dual(L, Lb);
    po_line_dual(M, Mb);
    for (i = 0; i < 6; i++)
        d += L[i] * Mb[i];
    plucker_project(1, L, Mb);
    plucker_project(1, M, Lb);
    /* the same line twice (M ≅ L): both gradients vanish on the tangent spaces, the
     * relation has no first-order test */
    if (!(poi_norm(Mb, 6) > POI_TOL_VANISH * poi_norm(M, 6)) ||
        !(poi_norm(Lb, 6) > POI_TOL_VANISH * poi_norm(L, 6)))
        return PO_EDEGENERATE;
    add_sandwich(1, 6, Mb, cov_L, &S, &bound);
    add_sandwich(1, 6, Lb, cov_M, &S, &bound);
    return statistic(1, &d, &S, bound, statistic_out);
}

/*
 * The reduction of a constraint vector that lives in a known 2D subspace: d_r = Uᵀ d,
 * Σrr = Uᵀ Σdd U for the n×2 orthonormal U (columns u0, u1), n ≤ 4.
 */
static void reduce2(int n, const double *u0, const double *u1, const double *d,
                    const double *Sdd, double dr[2], double Srr[4])
{
    const double *u[2];
    int a, b, i, j;
    u[0] = u0;
    u[1] = u1;
    for (a = 0; a < 2; a++) {
        dr[a] = 0.0;
        for (i = 0; i < n; i++)
            dr[a] += u[a][i] * d[i];
        for (b = 0; b < 2; b++) {
            double s = 0.0;
            for (i = 0; i < n; i++)
                for (j = 0; j < n; j++)
                    s += u[a][i] * Sdd[n * i + j] * u[b][j];
            Srr[2 * a + b] = s;
        }
    }
}

po_status po_test_point_line3(const double X[4], const double cov_X[16], const double L[6],
                              const double cov_L[36], double *statistic_out)
{
    /*
     * X ∈ L ⟺ the plane X ∧ L = −B(L) X = Aᵀ(X) L̄ vanishes (EN §2). For a valid L this
     * plane always belongs to the pencil of planes through L, the 2D column space of B(L):
     * its two coordinates in that pencil are the two independent constraints (χ², 2 dof),
     * Uᵀ d with U the orthonormal basis of the pencil (eigenvectors of B Bᵀ).
     */
    double B[16], A[24], JX[16], JL[24], d[4], Sdd[16], BBt[16], w[4], V[16], dr[2], Srr[4];
    double bound = 0.0;
    int i, j;
    po_status st = check_pair(4, X, cov_X, 6, L, cov_L, statistic_out);
    if (st != PO_OK)
        return st;
    if (!plucker_valid(L))
        return PO_EINVAL;
    po_join_matrix_line(L, B);
    po_join_matrix_point(X, A);
    for (i = 0; i < 4; i++) {
        d[i] = 0.0;
        for (j = 0; j < 4; j++) {
            JX[4 * i + j] = -B[4 * i + j];
            d[i] -= B[4 * i + j] * X[j];
        }
        /* ∂(Aᵀ(X) L̄)/∂L: column j of it is column of L̄'s entry, (j + 3) mod 6 of Aᵀ */
        for (j = 0; j < 6; j++)
            JL[6 * i + j] = A[4 * ((j + 3) % 6) + i];
    }
    plucker_project(4, L, JL);
    memset(Sdd, 0, sizeof Sdd);
    add_sandwich(4, 4, JX, cov_X, Sdd, &bound);
    add_sandwich(4, 6, JL, cov_L, Sdd, &bound);
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            BBt[4 * i + j] = poi_dot4(B + 4 * i, B + 4 * j);
    poi_jacobi_4(BBt, NULL, 1e-32, 30, w, V);
    if (!(w[3] > 0.0))
        return PO_EDEGENERATE;
    reduce2(4, V + 8, V + 12, d, Sdd, dr, Srr);
    return statistic(2, dr, Srr, bound, statistic_out);
}

po_status po_test_points_equal2(const double x[3], const double cov_x[9], const double y[3],
                                const double cov_y[9], double *statistic_out)
{
    /*
     * x ≅ y ⟺ x × y = 0 = S(x) y = −S(y) x: three entries, all orthogonal to x and y, so
     * two independent constraints (χ², 2 dof): the coordinates of d in the plane
     * orthogonal to m = x̂ ± ŷ (the sign making them agree), the mean direction.
     */
    double Sx[9], Sy[9], d[3], Sdd[9], m[3], u0[3], u1[3], dr[2], Srr[4], nx, ny, s;
    double bound = 0.0;
    int i;
    po_status st = check_pair(3, x, cov_x, 3, y, cov_y, statistic_out);
    if (st != PO_OK)
        return st;
    poi_cross3(x, y, d);
    poi_skew3(x, Sx);
    poi_skew3(y, Sy);
    for (i = 0; i < 9; i++)
        Sy[i] = -Sy[i];
    memset(Sdd, 0, sizeof Sdd);
    add_sandwich(3, 3, Sy, cov_x, Sdd, &bound);
    add_sandwich(3, 3, Sx, cov_y, Sdd, &bound);
    nx = poi_norm(x, 3);
    ny = poi_norm(y, 3);
    s = poi_dot3(x, y) < 0.0 ? -1.0 : 1.0;
    for (i = 0; i < 3; i++)
        m[i] = x[i] / nx + s * y[i] / ny;
    nx = poi_norm(m, 3);
    for (i = 0; i < 3; i++)
        m[i] /= nx;
    poi_complement3(m, u0, u1);
    reduce2(3, u0, u1, d, Sdd, dr, Srr);
    return statistic(2, dr, Srr, bound, statistic_out);
}
