/*
 * Two images, EN §5.1 / DE §4.1: F from two projections or orientations, the epipoles, the
 * epipolar lines, canonical cameras from F, and the Sampson and symmetric epipolar
 * distances; x1ᵀ F x2 = 0 (DE (17), EN (3)) — the transpose of Hartley & Zisserman's and
 * OpenCV's F.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "two_images_internal.h"
#include "porient/two_images.h"

#define LA_N 3
#include "small_tmpl.h"

/* ---- small helpers -------------------------------------------------------------- */

int poi_normalize_signed(double *M, size_t n)
{
    double nrm = poi_norm(M, n);
    size_t i;
    if (!(nrm > 0.0) || !isfinite(nrm))
        return 0;
    nrm *= poi_sign_of_largest(M, n);
    for (i = 0; i < n; i++)
        M[i] /= nrm;
    return 1;
}

/* ---- EN §5.1: F from P ------------------------------------------------------------ */

/* row pairs (2,3), (3,1), (1,2) of a camera, 0-based: the line of image coordinate i */
static const int pair_a[3] = {1, 2, 0}, pair_b[3] = {2, 0, 1};

po_status po_fundamental_from_projections(const double P1[12], const double P2[12], double F[9])
{
    double G[9];
    int i, j;
    if (!P1 || !P2 || !F)
        return PO_EINVAL;
    if (!poi_finite(P1, 12) || !poi_finite(P2, 12))
        return PO_ENONFINITE;
    /* EN §5.1, DE (19) expanded: F_ij = |rows a_i, b_i of P1; rows a_j, b_j of P2| */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            G[3 * i + j] = poi_det4(P1 + 4 * pair_a[i], P1 + 4 * pair_b[i], P2 + 4 * pair_a[j],
                                    P2 + 4 * pair_b[j]);
    {
        /* F = 0 (up to rounding) when the centres coincide or a camera is rank-deficient */
        double scale = poi_norm(P1, 12) * poi_norm(P1, 12) * poi_norm(P2, 12) * poi_norm(P2, 12);
        double nrm = poi_norm(G, 9);
        if (!(nrm > 1e-13 * scale))
            return PO_EDEGENERATE;
        for (i = 0; i < 9; i++)
            F[i] = G[i] / nrm;
    }
    return PO_OK;
}

/* v / max |v_i| into u (no overflow, unlike a norm of entries near DBL_MAX); 0 if v = 0 */
static int unit_copy(const double *v, size_t n, double *u)
{
    double s = 0.0;
    size_t i;
    for (i = 0; i < n; i++)
        s = fmax(s, fabs(v[i]));
    if (!(s > 0.0))
        return 0;
    for (i = 0; i < n; i++)
        u[i] = v[i] / s;
    return 1;
}

po_status po_fundamental_from_orientation(const double K1[9], const double R1[9],
                                          const double K2[9], const double R2[9],
                                          const double T[3], double F[9])
{
    double K1i[9], K2i[9], S[9], A[9], B[9], C[9], G[9], k1[9], k2[9], r1[9], r2[9], t[3];
    double d1, d2, nrm;
    int i;
    if (!K1 || !R1 || !K2 || !R2 || !T || !F)
        return PO_EINVAL;
    if (!poi_finite(K1, 9) || !poi_finite(R1, 9) || !poi_finite(K2, 9) || !poi_finite(R2, 9) ||
        !poi_finite(T, 3))
        return PO_ENONFINITE;
    /* F is wanted up to a positive scale: each factor scaled to a largest entry of 1 first,
     * so that no product below overflows (an entry 1e300 in R gave Inf − Inf = NaN in F) */
    if (!unit_copy(K1, 9, k1) || !unit_copy(K2, 9, k2) || !unit_copy(R1, 9, r1) ||
        !unit_copy(R2, 9, r2) || !unit_copy(T, 3, t))
        return PO_EDEGENERATE;
    d1 = poi_det3(k1);
    d2 = poi_det3(k2);
    if (!(fabs(d1) > 1e-14 * pow(poi_norm(k1, 9), 3)) ||
        !(fabs(d2) > 1e-14 * pow(poi_norm(k2, 9), 3)))
        return PO_EDEGENERATE;
    /* K⁻¹ ∝ adj(K): the scale is irrelevant for F */
    poi_adj3(k1, K1i);
    poi_adj3(k2, K2i);
    poi_skew3(t, S);
    /* EN (3): F = K1⁻ᵀ R1 S_T R2ᵀ K2⁻¹ */
    poi_transpose3(K1i, A);
    poi_matmul(3, 3, 3, A, r1, B);   /* K1⁻ᵀ R1 */
    poi_matmul(3, 3, 3, B, S, C);    /* · S_T */
    poi_transpose3(r2, A);
    poi_matmul(3, 3, 3, C, A, B);    /* · R2ᵀ */
    poi_matmul(3, 3, 3, B, K2i, G);  /* · K2⁻¹ */
    if (d1 * d2 < 0.0) /* keep the sign of the formula with the true inverses */
        for (i = 0; i < 9; i++)
            G[i] = -G[i];
    nrm = poi_norm(G, 9);
    if (!(nrm > 0.0))
        return PO_EDEGENERATE;
    for (i = 0; i < 9; i++)
        F[i] = G[i] / nrm;
    return PO_OK;
}

/* ---- epipoles, lines, cameras ------------------------------------------------------- */

/* Unit null vectors of a 3×3 F: e1ᵀ F = 0, F e2 = 0; PO_EDEGENERATE if rank F < 2. */
po_status poi_null_vectors_F(const double F[9], double e1[3], double e2[3])
{
    double A[9], s[3];
    po_status st;
    memcpy(A, F, sizeof A);
    if ((st = poi_nullvec_3(3, A, s, e2, e1)) != PO_OK)
        return st;
    return s[1] > POI_TOL_RANK * s[0] ? PO_OK : PO_EDEGENERATE;
}

static void sign_last_nonneg(double e[3])
{
    if (e[2] < 0.0 || (e[2] == 0.0 && (e[1] < 0.0 || (e[1] == 0.0 && e[0] < 0.0)))) {
        e[0] = -e[0];
        e[1] = -e[1];
        e[2] = -e[2];
    }
}

po_status po_epipoles_from_fundamental(const double F[9], double e1[3], double e2[3])
{
    double a[3], b[3];
    po_status st;
    if (!F)
        return PO_EINVAL;
    if (!poi_finite(F, 9))
        return PO_ENONFINITE;
    st = poi_null_vectors_F(F, a, b);
    if (st != PO_OK)
        return st;
    sign_last_nonneg(a);
    sign_last_nonneg(b);
    if (e1)
        memcpy(e1, a, sizeof a);
    if (e2)
        memcpy(e2, b, sizeof b);
    return PO_OK;
}

/* the image of the centre of camera Q in camera P: P X0 with X0 = null vector of Q, whose
 * i-th coordinate is P_i · X0 = |P_i; Q_1; Q_2; Q_3| (4×4 cofactor expansion) */
static void image_of_centre(const double P[12], const double Q[12], double e[3])
{
    int i;
    for (i = 0; i < 3; i++)
        e[i] = poi_det4(P + 4 * i, Q, Q + 4, Q + 8);
}

po_status po_epipoles_from_projections(const double P1[12], const double P2[12], double e1[3],
                                       double e2[3])
{
    double a[3], b[3], n1, n2, scale;
    int i;
    if (!P1 || !P2)
        return PO_EINVAL;
    if (!poi_finite(P1, 12) || !poi_finite(P2, 12))
        return PO_ENONFINITE;
    image_of_centre(P1, P2, a); /* e1 = P1 X02 */
    image_of_centre(P2, P1, b); /* e2 = P2 X01 */
    n1 = poi_norm(a, 3);
    n2 = poi_norm(b, 3);
    /* e1 is of degree 1 in P1 and 3 in P2, e2 the other way round: scale-free tests */
    scale = poi_norm(P1, 12) * poi_norm(P2, 12);
    if (!(n1 > 1e-13 * scale * poi_norm(P2, 12) * poi_norm(P2, 12)) ||
        !(n2 > 1e-13 * scale * poi_norm(P1, 12) * poi_norm(P1, 12)))
        return PO_EDEGENERATE;
    for (i = 0; i < 3; i++) {
        a[i] /= n1;
        b[i] /= n2;
    }
    if (e1)
        memcpy(e1, a, sizeof a);
    if (e2)
        memcpy(e2, b, sizeof b);
    return PO_OK;
}

/* The one kernel of the epipolar lines of n points, rows of dim = 3 homogeneous or dim = 2
 * Euclidean coordinates (u, v standing for (u, v, 1): the binding's (n,2) arrays without a
 * homogenised copy; F (u, v, 1) is the same sum of products, bit for bit): l_i = F x_i
 * (image 1's lines of image 2's points, EN §5.1) or Fᵀ x_i (transposed: image 2's, DE (18)).
 * All inputs are checked before anything is written; a row goes through a local copy, so
 * x and l may be the same array (dim = 3), and an overflowing product stops the loop with
 * the rows before it written and the rest untouched. No normalisation: a point on the
 * epipole gets its (near-)zero line like any other, PO_OK — F x is well defined, only the
 * line it stands for is not, and a batch must not fail for one such row (the caller tests
 * |l| if it cares). */
static po_status epipolar_lines(const double F[9], size_t n, size_t dim, const double *x,
                                double *l, int transposed)
{
    double r[3], h[3] = {0.0, 0.0, 1.0};
    size_t i;
    if (!F || !x || !l || (dim != 2 && dim != 3) || n > ((size_t)-1) / 3)
        return PO_EINVAL;
    if (!poi_finite(F, 9) || !poi_finite(x, dim * n))
        return PO_ENONFINITE;
    for (i = 0; i < n; i++) {
        const double *xi = x + dim * i;
        if (dim == 2) {
            h[0] = xi[0];
            h[1] = xi[1];
            xi = h;
        }
        if (transposed)
            poi_matTvec3(F, xi, r);
        else
            poi_matvec3(F, xi, r);
        if (!poi_finite(r, 3))
            return PO_ENONFINITE; /* the product overflows */
        memcpy(l + 3 * i, r, sizeof r);
    }
    return PO_OK;
}

po_status po_epipolar_lines1(const double F[9], size_t n, const double *x2, double *l1)
{
    return epipolar_lines(F, n, 3, x2, l1, 0);
}

po_status po_epipolar_lines2(const double F[9], size_t n, const double *x1, double *l2)
{
    return epipolar_lines(F, n, 3, x1, l2, 1);
}

po_status po_epipolar_lines1_dim(const double F[9], size_t n, size_t dim, const double *x2,
                                 double *l1)
{
    return epipolar_lines(F, n, dim, x2, l1, 0);
}

po_status po_epipolar_lines2_dim(const double F[9], size_t n, size_t dim, const double *x1,
                                 double *l2)
{
    return epipolar_lines(F, n, dim, x1, l2, 1);
}

po_status po_epipolar_line1(const double F[9], const double x2[3], double l1[3])
{
    return epipolar_lines(F, 1, 3, x2, l1, 0);
}

po_status po_epipolar_line2(const double F[9], const double x1[3], double l2[3])
{
    return epipolar_lines(F, 1, 3, x1, l2, 1);
}

po_status po_cameras_from_fundamental(const double F[9], double P1[12], double P2[12])
{
    double e1[3], e2[3], S[9], Ft[9], M[9], Q1[12], Q2[12];
    po_status st;
    int i, j;
    if (!F)
        return PO_EINVAL;
    if (!poi_finite(F, 9))
        return PO_ENONFINITE;
    st = poi_null_vectors_F(F, e1, e2);
    if (st != PO_OK)
        return st;
    /* H&Z 2004, (9.14): P' = [[e']× F_hz | e'] with F_hz = Fᵀ and e' = e2 (F e2 = 0) */
    poi_skew3(e2, S);
    poi_transpose3(F, Ft);
    poi_matmul(3, 3, 3, S, Ft, M);
    memset(Q1, 0, sizeof Q1);
    for (i = 0; i < 3; i++) {
        Q1[5 * i] = 1.0;
        for (j = 0; j < 3; j++)
            Q2[4 * i + j] = M[3 * i + j];
        Q2[4 * i + 3] = e2[i];
    }
    if (P1)
        memcpy(P1, Q1, sizeof Q1);
    if (P2)
        memcpy(P2, Q2, sizeof Q2);
    return PO_OK;
}

/* x scaled to last coordinate 1; 0 if at infinity */
static int euclidean(const double x[3], double u[3])
{
    if (!(fabs(x[2]) > 1e-15 * poi_norm(x, 3)))
        return 0;
    u[0] = x[0] / x[2];
    u[1] = x[1] / x[2];
    u[2] = 1.0;
    return 1;
}

/* F itself, or F / max |F_ij| in Fn when its entries are so small or large that squared
 * line coefficients would under- or overflow (the distances do not depend on the scale of
 * F); NULL for F = 0 */
static const double *moderate(const double F[9], double Fn[9])
{
    double s = 0.0;
    int i;
    for (i = 0; i < 9; i++)
        s = fmax(s, fabs(F[i]));
    if (s >= 1e-100 && s <= 1e100)
        return F;
    if (!(s > 0.0))
        return NULL;
    for (i = 0; i < 9; i++)
        Fn[i] = F[i] / s;
    return Fn;
}

/* 1 if the epipolar line l = F u (Fᵀ u when transposed) has (l_1, l_2) = 0 to rounding,
 * compared with the size of the products F_ij u_j: u on the epipole (l undefined) or l at
 * infinity. An exact-zero test misses the epipole, where l is rounding noise. */
static int line_vanishes(const double F[9], const double u[3], int transposed,
                         const double l[3])
{
    double s = 0.0;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            s += fabs(transposed ? F[3 * j + i] : F[3 * i + j]) * fabs(u[j]);
    return !(sqrt(l[0] * l[0] + l[1] * l[1]) > POI_TOL_VANISH * s);
}

po_status po_sampson_distance(const double F[9], const double x1[3], const double x2[3],
                              double *d)
{
    double u1[3], u2[3], l1[3], l2[3], r, g, Fn[9], v;
    if (!F || !x1 || !x2 || !d)
        return PO_EINVAL;
    if (!poi_finite(F, 9) || !poi_finite(x1, 3) || !poi_finite(x2, 3))
        return PO_ENONFINITE;
    if (!euclidean(x1, u1) || !euclidean(x2, u2) || !(F = moderate(F, Fn)))
        return PO_EDEGENERATE;
    poi_matvec3(F, u2, l1);
    poi_matTvec3(F, u1, l2);
    r = poi_dot3(u1, l1); /* x1ᵀ F x2 */
    g = l1[0] * l1[0] + l1[1] * l1[1] + l2[0] * l2[0] + l2[1] * l2[1];
    if (!(g > 0.0) || (line_vanishes(F, u2, 0, l1) && line_vanishes(F, u1, 1, l2)))
        return PO_EDEGENERATE;
    v = fabs(r) / sqrt(g);
    if (!isfinite(v))
        return PO_ENONFINITE; /* coordinates so large that the products overflow */
    *d = v;
    return PO_OK;
}

po_status po_symmetric_epipolar_distance(const double F[9], const double x1[3],
                                         const double x2[3], double *d)
{
    double u1[3], u2[3], l1[3], l2[3], r, g1, g2, Fn[9], v;
    if (!F || !x1 || !x2 || !d)
        return PO_EINVAL;
    if (!poi_finite(F, 9) || !poi_finite(x1, 3) || !poi_finite(x2, 3))
        return PO_ENONFINITE;
    if (!euclidean(x1, u1) || !euclidean(x2, u2) || !(F = moderate(F, Fn)))
        return PO_EDEGENERATE;
    poi_matvec3(F, u2, l1);
    poi_matTvec3(F, u1, l2);
    r = poi_dot3(u1, l1);
    g1 = l1[0] * l1[0] + l1[1] * l1[1];
    g2 = l2[0] * l2[0] + l2[1] * l2[1];
    if (!(g1 > 0.0) || !(g2 > 0.0) || line_vanishes(F, u2, 0, l1) ||
        line_vanishes(F, u1, 1, l2))
        return PO_EDEGENERATE;
    v = fabs(r) * sqrt(1.0 / g1 + 1.0 / g2);
    if (!isfinite(v))
        return PO_ENONFINITE; /* coordinates so large that the products overflow */
    *d = v;
    return PO_OK;
}
