/*
 * EN §5.1–5.2 (DE §4): the fundamental matrix of an image pair, x1ᵀ F x2 = 0
 * (DE (17), EN (3)) — the transpose of Hartley & Zisserman's and OpenCV's F.
 */
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "conditioning.h"
#include "internal.h"
#include "linalg.h"
#include "two_images_internal.h"
#include "porient/two_images.h"

#define LA_N 3
#include "small_tmpl.h"
#define LA_N 9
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
static po_status null_vectors3(const double F[9], double e1[3], double e2[3])
{
    double A[9], s[3];
    po_status st;
    memcpy(A, F, sizeof A);
    if ((st = poi_nullvec_3(3, A, s, e2, e1)) != PO_OK)
        return st;
    return s[1] > 1e-12 * s[0] ? PO_OK : PO_EDEGENERATE;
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
    st = null_vectors3(F, a, b);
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

po_status po_epipolar_line1(const double F[9], const double x2[3], double l1[3])
{
    double l[3];
    if (!F || !x2 || !l1)
        return PO_EINVAL;
    if (!poi_finite(F, 9) || !poi_finite(x2, 3))
        return PO_ENONFINITE;
    poi_matvec3(F, x2, l); /* l1 = F x2 */
    if (!poi_finite(l, 3))
        return PO_ENONFINITE; /* the product overflows */
    memcpy(l1, l, sizeof l);
    return PO_OK;
}

po_status po_epipolar_line2(const double F[9], const double x1[3], double l2[3])
{
    double l[3];
    if (!F || !x1 || !l2)
        return PO_EINVAL;
    if (!poi_finite(F, 9) || !poi_finite(x1, 3))
        return PO_ENONFINITE;
    poi_matTvec3(F, x1, l); /* l2 = Fᵀ x1 */
    if (!poi_finite(l, 3))
        return PO_ENONFINITE; /* the product overflows */
    memcpy(l2, l, sizeof l);
    return PO_OK;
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
    st = null_vectors3(F, e1, e2);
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
    return !(sqrt(l[0] * l[0] + l[1] * l[1]) > 1e-12 * s);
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

/* ---- EN §5.2: estimation -------------------------------------------------------- */

/* Hartley conditioning of one image, as Hartley (1997) and OpenCV: centroid to the origin,
 * MEAN distance √2. (The RMS scaling of po_conditioning2 saves the square roots; measured on
 * the VGG pairs it gave a Sampson RMS lower than OpenCV's on 9 corridor pairs but 0.2 %
 * higher on one, so we keep the classical scaling, which ties with OpenCV everywhere.)
 * Centroid with sums shifted by the first point: no cancellation for pixel coordinates far
 * from the origin. Points must be finite (last coordinate not ≈ 0). The conditioning is
 * conditioning.h's poi_cond2, x̃ = s (x − c), computed here in the passes of the moments. */

/* u = x / w (a branch instead of a division for the usual w = 1) */
static void dehomogenize(const double *p, double *u, double *v)
{
    if (p[2] == 1.0) {
        *u = p[0];
        *v = p[1];
    } else {
        double w = 1.0 / p[2];
        *u = p[0] * w;
        *v = p[1] * w;
    }
}

/* Pass 1 over both images: finiteness (x·0 is 0 for finite x, NaN for ±Inf and NaN: no
 * branch per value), points at infinity, centroids (sums shifted by the first point). */
static po_status centroids(size_t n, const double *x1, const double *x2, poi_cond2 *c1,
                           poi_cond2 *c2)
{
    double z = 0, u1, v1, u2, v2, su1 = 0, sv1 = 0, su2 = 0, sv2 = 0;
    double u10 = x1[0] / x1[2], v10 = x1[1] / x1[2], u20 = x2[0] / x2[2], v20 = x2[1] / x2[2];
    int atinf = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        const double *p = x1 + 3 * i, *q = x2 + 3 * i;
        z += (p[0] * 0.0 + p[1] * 0.0 + p[2] * 0.0) + (q[0] * 0.0 + q[1] * 0.0 + q[2] * 0.0);
        atinf |= !(fabs(p[2]) > 1e-15 * (fabs(p[0]) + fabs(p[1]))) |
                 !(fabs(q[2]) > 1e-15 * (fabs(q[0]) + fabs(q[1])));
        dehomogenize(p, &u1, &v1);
        dehomogenize(q, &u2, &v2);
        su1 += u1 - u10;
        sv1 += v1 - v10;
        su2 += u2 - u20;
        sv2 += v2 - v20;
    }
    if (!(z == 0.0))
        return PO_ENONFINITE;
    if (atinf)
        return PO_EDEGENERATE; /* a point at infinity */
    c1->c[0] = u10 + su1 / (double)n;
    c1->c[1] = v10 + sv1 / (double)n;
    c2->c[0] = u20 + su2 / (double)n;
    c2->c[1] = v20 + sv2 / (double)n;
    return PO_OK;
}

/* monomials (u², uv, u, v², v, 1) of a point; the product a_i a_k of two coordinates of
 * (u, v, 1) is monomial mono_of[i][k], of degree mono_deg in (u, v) */
static const int mono_of[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
static const int mono_deg[6] = {2, 2, 1, 2, 1, 0};

/*
 * Points are processed in blocks: their monomials go to a small stack array (no heap), then
 * S += Σ m1 m2ᵀ over the block. With SSE2 (every x86-64) the 6-wide rows are summed as
 * pairs of doubles; the portable loop computes the same sums.
 */
#define NBLOCK 64

static inline void outer_sum6(size_t nb, const double (*m1)[6], const double (*m2)[6], double S[36])
{
    size_t i;
    int a;
#if defined(__SSE2__)
    for (a = 0; a < 6; a += 2) {
        __m128d s00 = _mm_setzero_pd(), s01 = _mm_setzero_pd(), s02 = _mm_setzero_pd();
        __m128d s10 = _mm_setzero_pd(), s11 = _mm_setzero_pd(), s12 = _mm_setzero_pd();
        double out[12];
        int b;
        for (i = 0; i < nb; i++) {
            __m128d q0 = _mm_loadu_pd(m2[i]), q1 = _mm_loadu_pd(m2[i] + 2);
            __m128d q2 = _mm_loadu_pd(m2[i] + 4);
            __m128d ua = _mm_set1_pd(m1[i][a]), ub = _mm_set1_pd(m1[i][a + 1]);
            s00 = _mm_add_pd(s00, _mm_mul_pd(ua, q0));
            s01 = _mm_add_pd(s01, _mm_mul_pd(ua, q1));
            s02 = _mm_add_pd(s02, _mm_mul_pd(ua, q2));
            s10 = _mm_add_pd(s10, _mm_mul_pd(ub, q0));
            s11 = _mm_add_pd(s11, _mm_mul_pd(ub, q1));
            s12 = _mm_add_pd(s12, _mm_mul_pd(ub, q2));
        }
        _mm_storeu_pd(out, s00);
        _mm_storeu_pd(out + 2, s01);
        _mm_storeu_pd(out + 4, s02);
        _mm_storeu_pd(out + 6, s10);
        _mm_storeu_pd(out + 8, s11);
        _mm_storeu_pd(out + 10, s12);
        for (b = 0; b < 12; b++)
            S[6 * a + b] += out[b];
    }
#else
    for (i = 0; i < nb; i++)
        for (a = 0; a < 6; a++) {
            int b;
            for (b = 0; b < 6; b++)
                S[6 * a + b] += m1[i][a] * m2[i][b];
        }
#endif
}

/*
 * Pass 2: the mean distances from the centroids (→ the conditioning scales) and, when S is
 * not NULL, the moment sums S = Σ m1 m2ᵀ of the centred points. Centred but not yet scaled:
 * each monomial is homogeneous in the scale, so S is scaled afterwards, exactly, by
 * s1^deg · s2^deg — one pass over the points instead of two.
 */
static po_status spread_and_moments(size_t n, const double *x1, const double *x2,
                                    poi_cond2 *c1, poi_cond2 *c2, double S[36])
{
    double m1[NBLOCK][6], m2[NBLOCK][6], sd1 = 0, sd2 = 0, pw1[3], pw2[3];
    size_t k, i;
    po_status st;
    int a, b;
    if (S)
        memset(S, 0, 36 * sizeof(double));
    for (k = 0; k < n; k += NBLOCK) {
        size_t nb = n - k < NBLOCK ? n - k : NBLOCK;
        for (i = 0; i < nb; i++) {
            double p0, p1, q0, q1;
            dehomogenize(x1 + 3 * (k + i), &p0, &p1);
            dehomogenize(x2 + 3 * (k + i), &q0, &q1);
            p0 -= c1->c[0];
            p1 -= c1->c[1];
            q0 -= c2->c[0];
            q1 -= c2->c[1];
            sd1 += sqrt(p0 * p0 + p1 * p1);
            sd2 += sqrt(q0 * q0 + q1 * q1);
            m1[i][0] = p0 * p0; m1[i][1] = p0 * p1; m1[i][2] = p0;
            m1[i][3] = p1 * p1; m1[i][4] = p1;      m1[i][5] = 1.0;
            m2[i][0] = q0 * q0; m2[i][1] = q0 * q1; m2[i][2] = q0;
            m2[i][3] = q1 * q1; m2[i][4] = q1;      m2[i][5] = 1.0;
        }
        if (S)
            outer_sum6(nb, (const double(*)[6])m1, (const double(*)[6])m2, S);
    }
    /* the scales s = √2 n / Σ d from the summed distances (conditioning.h's rule) */
    if ((st = poi_cond_scale(2, POI_COND_MEAN, n, sd1, c1->c, &c1->s)) != PO_OK ||
        (st = poi_cond_scale(2, POI_COND_MEAN, n, sd2, c2->c, &c2->s)) != PO_OK)
        return st;
    if (S) {
        pw1[0] = 1.0;
        pw1[1] = c1->s;
        pw1[2] = c1->s * c1->s;
        pw2[0] = 1.0;
        pw2[1] = c2->s;
        pw2[2] = c2->s * c2->s;
        for (a = 0; a < 6; a++)
            for (b = 0; b < 6; b++)
                S[6 * a + b] *= pw1[mono_deg[a]] * pw2[mono_deg[b]];
    }
    return PO_OK;
}

/* ---- small dense kernels (no LAPACK: a LAPACK call on a 9×9 or 3×3 problem costs
 * microseconds; measured against LAPACK's dsyev/dgesvd, these agree to rounding) ---- */

/*
 * EN §5.2 steps 1–3 on a 3×3 F̂: F̂ = U diag(λ1, λ2, λmin) V → U diag(λ1, λ2, 0) V. Only
 * the smallest singular triple is needed: F̂ − λmin u3 v3ᵀ = F̂ (I − v3 v3ᵀ), with v3 from a
 * one-sided (Hestenes) Jacobi SVD: rotations V orthogonalise the columns of G = F̂ V, whose
 * norms are the singular values (relative accuracy, quadratic convergence).
 */
void poi_enforce_rank2(double F[9])
{
    double G[9], V[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, n2[3], v[3], Fv[3];
    int sweep, p, q, k, j, jmin;
    memcpy(G, F, sizeof G);
    for (sweep = 0; sweep < 30; sweep++) {
        double off = 0.0;
        for (p = 0; p < 2; p++)
            for (q = p + 1; q < 3; q++) {
                double a = 0, b = 0, g = 0, zeta, t, c, s;
                for (k = 0; k < 3; k++) {
                    a += G[3 * k + p] * G[3 * k + p];
                    b += G[3 * k + q] * G[3 * k + q];
                    g += G[3 * k + p] * G[3 * k + q];
                }
                if (g == 0.0 || fabs(g) <= 1e-17 * sqrt(a * b))
                    continue;
                off = fmax(off, fabs(g) / sqrt(a * b));
                zeta = (b - a) / (2.0 * g);
                t = (zeta >= 0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
                c = 1.0 / sqrt(1.0 + t * t);
                s = c * t;
                for (k = 0; k < 3; k++) {
                    double gp = G[3 * k + p], gq = G[3 * k + q];
                    double vp = V[3 * k + p], vq = V[3 * k + q];
                    G[3 * k + p] = c * gp - s * gq;
                    G[3 * k + q] = s * gp + c * gq;
                    V[3 * k + p] = c * vp - s * vq;
                    V[3 * k + q] = s * vp + c * vq;
                }
            }
        if (off < 1e-15)
            break;
    }
    for (j = 0; j < 3; j++)
        n2[j] = G[j] * G[j] + G[3 + j] * G[3 + j] + G[6 + j] * G[6 + j];
    jmin = n2[0] <= n2[1] ? (n2[0] <= n2[2] ? 0 : 2) : (n2[1] <= n2[2] ? 1 : 2);
    for (k = 0; k < 3; k++)
        v[k] = V[3 * k + jmin];
    poi_matvec3(F, v, Fv);
    for (k = 0; k < 3; k++)
        for (j = 0; j < 3; j++)
            F[3 * k + j] -= Fv[k] * v[j];
}

/* the inverse iteration of smallest_eigvec9: converged when a step moves the unit vector by
 * less than 3e-15 (‖Δf‖² < 1e-29, the 2-norm bound of the max-norm step 1e-15 it had: f̂
 * goes into F unrefined, so to rounding), at most 60 steps (λ9/λ8 ≤ 0.55), beyond which
 * the full eigensolver decides */
#define F8_ITER_MAX 60
#define F8_ITER_TOL2 1e-29

/*
 * The unit eigenvector v of the smallest eigenvalue of the normal matrix M = AᵀA (9×9),
 * by inverse iteration on its pivoted Cholesky factors — the first step from the last
 * pivot's unit vector is the classical "fix the best-determined coordinate" solution — and
 * *lam2 = a Rayleigh quotient ≥ λ8 (the second smallest eigenvalue) from a few steps of
 * inverse iteration deflated by v: tiny exactly when the rank of A is below 8. Falls back
 * to the full eigensolver (poi_smallest_eig_9) if the iteration stalls (λ9 ≈ λ8). *fac:
 * the factor (of M + δI).
 */
static po_status smallest_eigvec9(const double M[81], double v[9], double *lam2,
                                  poi_ldl_9 *fac)
{
    double Ms[81], w[9], tr = 0;
    int i;
    for (i = 0; i < 9; i++)
        tr += M[10 * i];
    /* the factor of M + δI, δ = 1e-15 tr: the same eigenvectors, and positive definite for
     * exact data (pivots raised to δ instead would perturb M by δ along the last pivot's
     * direction, and f̂ by about δ/λ8). δ this small keeps K⁻¹ within δ/λ8 ≤ 1e-7 of
     * (AᵀA)⁻¹ up to tr/λ8 = 1e8, which f8_refine's correction step needs; but it is below
     * the rounding of an unpivoted Cholesky factor (~9 ε tr), which may then break down on
     * exact data: hence the pivoted LDLᵀ with its floor. */
    memcpy(Ms, M, sizeof Ms);
    for (i = 0; i < 9; i++)
        Ms[10 * i] += 1e-15 * tr;
    poi_ldl_factor_9(Ms, 1e-17 * tr, fac);
    memset(v, 0, 9 * sizeof(double));
    v[fac->perm[8]] = 1.0;
    poi_ldl_solve_9(fac, v, v);
    poi_unit_9(v);
    if (poi_inverse_iter_9(poi_ldl_step_9, fac, v, F8_ITER_MAX, F8_ITER_TOL2) != 1)
        /* no clear gap between λ9 and λ8: the full eigensolver */
        return poi_smallest_eig_9(M, v, lam2, NULL);
    /* λ8: inverse iteration in the orthogonal complement of v */
    memset(w, 0, sizeof w);
    w[fac->perm[7]] = 1.0;
    *lam2 = poi_lam2_9(M, poi_ldl_step_9, fac, v, w, 4);
    return PO_OK;
}

/* ---- the 8-point algorithm ---------------------------------------------------------- */

/* up to ε tr/λ8 ≤ F8_REFINE_TOL (tr/λ8 ≤ 1e8) one step of f8_refine makes N's vector as
 * accurate as A's (its second-order term (ε tr/λ8)² stays below 1e-15); beyond, the QR */
#define F8_REFINE_TOL (1e8 * DBL_EPSILON)

/*
 * One step of refinement of f̂ (unit) from AᵀA by the rows of A themselves, in the middle
 * band where AᵀA's vector is off by ε tr/λ8 ≥ POI_NORMAL_TOL but that is still small: the
 * residuals r = A f̂ (streamed again, conditioned points, 9 products a row), g = Aᵀ r, and the
 * Jacobi–Davidson correction δ ⟂ f̂ of (AᵀA − ρ) δ = −(g − ρ f̂), ρ = ‖r‖², solved with the
 * factor K of AᵀA: δ = −K⁻¹(g − ρ f̂) + α K⁻¹ f̂, α such that f̂ᵀδ = 0. The rounding of g is
 * Aᵀ times that of r, so it reaches δ through (AᵀA)⁻¹Aᵀ = A⁺, amplified by 1/σ8, not 1/σ8²
 * (corrected semi-normal equations, Björck): one step brings the error from ε tr/λ8 to the
 * SVD's ε √(tr/λ8) plus (ε tr/λ8)², for ~40 flops a point.
 */
static void f8_refine(size_t n, const double *x1, const double *x2, const poi_cond2 *c1,
                      const poi_cond2 *c2, const poi_ldl_9 *K, double f[9])
{
    double g[9] = {0}, z1[9], z2[9], rho = 0.0, a = 0.0, b = 0.0;
    size_t i;
    int j, k;
    for (i = 0; i < n; i++) {
        double p[3], q[3], row[9], r = 0.0;
        poi_cond2_apply(c1, x1 + 3 * i, p);
        poi_cond2_apply(c2, x2 + 3 * i, q);
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                row[3 * j + k] = p[j] * q[k];
        for (j = 0; j < 9; j++)
            r += row[j] * f[j];
        for (j = 0; j < 9; j++)
            g[j] += r * row[j];
        rho += r * r;
    }
    for (j = 0; j < 9; j++)
        g[j] -= rho * f[j];
    poi_ldl_solve_9(K, g, z1);
    poi_ldl_solve_9(K, f, z2);
    for (j = 0; j < 9; j++) {
        a += f[j] * z1[j];
        b += f[j] * z2[j];
    }
    if (!(b != 0.0) || !isfinite(a / b))
        return;
    for (j = 0; j < 9; j++)
        z1[j] = f[j] - z1[j] + (a / b) * z2[j];
    if (poi_finite(z1, 9) && poi_unit_9(z1) > 0.0)
        memcpy(f, z1, sizeof z1);
}

/*
 * The conditioned f̂ from an SVD of A itself (see linalg.h: normal equations): the rows
 * (x̃1 ⊗ x̃2)ᵀ (EN §5.2) streamed again into a 9×9 QR factor R, its null vector by
 * poi_qr_null. PO_EDEGENERATE when σ8 ≤ POI_RANK_TOL σ1 (a plane, a pure
 * rotation: rounding, ~1e-15; one correspondence 10⁴ times farther out than the rest in both
 * images: σ8 ≈ 1e-8 σ1, and F is determined).
 */
static po_status f8_by_qr(size_t n, const double *x1, const double *x2, const poi_cond2 *c1,
                          const poi_cond2 *c2, double f[9])
{
    double R[81], Vt[81], big = -1.0;
    size_t i, ibig = 0, k;
    int a, b;
    /* the largest row first: a far point then sits in R's first row and the others rotate
     * against it with small angles (Givens QR is then accurate row by row, as Householder QR
     * with rows sorted by norm: Powell & Reid 1969); in data order, its rotation would mix
     * its rounding into every row of R */
    for (i = 0; i < n; i++) {
        double p[3], q[3], r2;
        poi_cond2_apply(c1, x1 + 3 * i, p);
        poi_cond2_apply(c2, x2 + 3 * i, q);
        r2 = poi_dot3(p, p) * poi_dot3(q, q); /* ‖x̃1 ⊗ x̃2‖² */
        if (r2 > big) {
            big = r2;
            ibig = i;
        }
    }
    memset(R, 0, sizeof R);
    for (k = 0; k < n; k++) {
        double p[3], q[3], row[9];
        i = k == 0 ? ibig : k <= ibig ? k - 1 : k;
        poi_cond2_apply(c1, x1 + 3 * i, p);
        poi_cond2_apply(c2, x2 + 3 * i, q);
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                row[3 * a + b] = p[a] * q[b];
        poi_qr_update(9, R, row);
    }
    return poi_qr_null(9, R, Vt, f);
}

/* The refits' inverse iteration (poi_normal9_null_warm) on M + σI, σ = 1e-12 tr: a shift large
 * enough for a plain Cholesky factor also on exact data (its rounding is ~9 ε tr), small
 * enough for a fast iteration; converged when a step moves the unit vector by less than
 * 1e-13 (‖Δf‖² < 1e-26), at most 16 steps (from a warm start it takes 2 to 4); 3 steps for
 * the rank test's λ2. */
#define REFIT_SHIFT 1e-12
#define REFIT_ITER_MAX 16
#define REFIT_ITER_TOL2 1e-26
#define REFIT_LAM2_STEPS 3

/* the null vector of the accumulated normal matrix (symmetric) by the full eigensolver,
 * rank ≥ 8 required (λ2 > 1e-12 λmax) */
int poi_normal9_null(const double M[81], double f[9])
{
    double lam2, lmax;
    return poi_smallest_eig_9(M, f, &lam2, &lmax) == PO_OK && lam2 > 1e-12 * lmax;
}

/*
 * The null vector of the full symmetric normal matrix M by inverse iteration on M + σI
 * (REFIT_SHIFT) from the start f0 (the current model: a refit moves it little). The rank
 * test of poi_normal9_null (here λ2 > 1e-11 tr) on a second vector iterated in the complement;
 * anything doubtful (no factor, no convergence, a small λ2) goes to poi_normal9_null's full
 * eigendecomposition. The 9×9 eigensolver cost ten times as much and was the largest
 * single cost of LO-RANSAC on 30% outliers.
 */
int poi_normal9_null_warm(const double M[81], const double f0[9], double f[9])
{
    double S[81], v[9], u[9], tr = 0.0, q;
    int i;
    for (i = 0; i < 9; i++)
        tr += M[10 * i];
    memcpy(v, f0, sizeof v);
    q = poi_unit_9(v);
    if (!(tr > 0.0) || !isfinite(tr) || !(q > 0.0) || !isfinite(q))
        return poi_normal9_null(M, f);
    memcpy(S, M, sizeof S);
    for (i = 0; i < 9; i++)
        S[10 * i] += REFIT_SHIFT * tr;
    if (!poi_chol_9(S) ||
        poi_inverse_iter_9(poi_chol_step_9, S, v, REFIT_ITER_MAX, REFIT_ITER_TOL2) != 1)
        return poi_normal9_null(M, f);
    for (i = 0; i < 9; i++) /* λ2: from a fixed start */
        u[i] = (i % 2 ? -1.0 : 1.0) + 0.1 * (double)i;
    if (!(poi_lam2_9(M, poi_chol_step_9, S, v, u, REFIT_LAM2_STEPS) > 1e-11 * tr))
        return poi_normal9_null(M, f);
    memcpy(f, v, sizeof v);
    return 1;
}

/* the 9×9 normal matrix from the 36 moment sums S = Σ m1 m2ᵀ: its entry ((i,j),(k,l)) is
 * Σ x1_i x1_k · x2_j x2_l = S[mono_of[i][k]][mono_of[j][l]] */
static void normal_from_moments(const double S[36], double M[81])
{
    int i, j;
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++)
            M[9 * i + j] = S[6 * mono_of[i / 3][j / 3] + mono_of[i % 3][j % 3]];
}

/*
 * The weighted 8-point of the robust refit (EN §5.2 with weights): the rows √w_i (x̃1 ⊗ x̃2)ᵀ
 * of conditioned points, their normal matrix as the 36 moment sums of po_fundamental_8pt
 * (outer_sum6, blocks of NBLOCK points), its null vector by inverse iteration from f0
 * (poi_normal9_null_warm); where that vector would lose accuracy (tr/λ2 > 1000 by
 * poi_normal_lam2, see linalg.h: normal equations) the weighted rows streamed into a QR
 * factor instead, the largest first (see f8_by_qr).
 */
po_status poi_fundamental_8pt_w(size_t k, const double *cuv, const size_t *idx,
                                const double *w, const double f0[9], double f[9])
{
    double m1[NBLOCK][6], m2[NBLOCK][6], S[36], M[81], G9[81], tr = 0.0;
    size_t j0, i;
    int a;
    memset(S, 0, sizeof S);
    for (j0 = 0; j0 < k; j0 += NBLOCK) {
        size_t nb = k - j0 < NBLOCK ? k - j0 : NBLOCK;
        for (i = 0; i < nb; i++) {
            size_t j = j0 + i;
            const double *p = cuv + 4 * (idx ? idx[j] : j);
            double x = p[0], y = p[1], u = p[2], v = p[3], om = w ? w[j] : 1.0;
            m1[i][0] = om * x * x; m1[i][1] = om * x * y; m1[i][2] = om * x;
            m1[i][3] = om * y * y; m1[i][4] = om * y;     m1[i][5] = om;
            m2[i][0] = u * u;      m2[i][1] = u * v;      m2[i][2] = u;
            m2[i][3] = v * v;      m2[i][4] = v;          m2[i][5] = 1.0;
        }
        outer_sum6(nb, (const double(*)[6])m1, (const double(*)[6])m2, S);
    }
    normal_from_moments(S, M);
    for (a = 0; a < 9; a++)
        tr += M[10 * a];
    if (!poi_normal9_null_warm(M, f0, f) ||
        !poi_normal_accurate(poi_normal_lam2(9, M, f, G9), tr, POI_NORMAL_TOL)) {
        double R[81], Vt[81], big = -1.0;
        size_t jbig = 0, t, j;
        for (j = 0; j < k; j++) { /* the largest row first (see f8_by_qr) */
            const double *p = cuv + 4 * (idx ? idx[j] : j);
            double r2 = (w ? fmax(w[j], 0.0) : 1.0) * (1.0 + p[0] * p[0] + p[1] * p[1]) *
                        (1.0 + p[2] * p[2] + p[3] * p[3]);
            if (r2 > big) {
                big = r2;
                jbig = j;
            }
        }
        memset(R, 0, sizeof R);
        for (t = 0; t < k; t++) {
            const double *p;
            double q[3], row[9], sw;
            j = t == 0 ? jbig : t <= jbig ? t - 1 : t;
            p = cuv + 4 * (idx ? idx[j] : j);
            sw = sqrt(w ? fmax(w[j], 0.0) : 1.0);
            q[0] = sw * p[0];
            q[1] = sw * p[1];
            q[2] = sw;
            for (a = 0; a < 3; a++) {
                row[3 * a] = q[a] * p[2];
                row[3 * a + 1] = q[a] * p[3];
                row[3 * a + 2] = q[a];
            }
            poi_qr_update(9, R, row);
        }
        return poi_qr_null(9, R, Vt, f);
    }
    return PO_OK;
}

po_status po_fundamental_8pt(size_t n, const double *x1, const double *x2, double F[9])
{
    double S[36], M[81], f[9], G[9], lam2, tr = 0;
    poi_ldl_9 K;
    poi_cond2 c1, c2;
    int i;
    po_status st;
    if (!x1 || !x2 || !F || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < 8)
        return PO_ETOOFEW;
    if ((st = centroids(n, x1, x2, &c1, &c2)) != PO_OK)
        return st;
    /*
     * The normal matrix AᵀA of the rows (x1 ⊗ x2)ᵀ (EN §5.2) streamed in O(n) without memory:
     * its entry ((i,j),(k,l)) is Σ x1_i x1_k · x2_j x2_l, a sum of products of a degree-2
     * monomial of x1 and one of x2, so 36 sums S = Σ m1 m2ᵀ hold all 45 distinct entries.
     */
    if ((st = spread_and_moments(n, x1, x2, &c1, &c2, S)) != PO_OK)
        return st;
    normal_from_moments(S, M);
    for (i = 0; i < 9; i++)
        tr += M[10 * i];
    /* f̂ = vec F̂: the eigenvector of the smallest eigenvalue, kept when its predicted error
     * ε tr/λ8 is below POI_NORMAL_TOL; else (far points, rank below 8) the SVD of A, which
     * also tests the rank, on σ */
    if ((st = smallest_eigvec9(M, f, &lam2, &K)) != PO_OK)
        return st;
    if (poi_normal_accurate(lam2, tr, POI_NORMAL_TOL))
        ; /* ordinary data: N's vector as accurate as A's */
    else if (poi_normal_accurate(lam2, tr, F8_REFINE_TOL))
        f8_refine(n, x1, x2, &c1, &c2, &K, f); /* tr/λ8 ≤ 1e8: one step from the rows */
    else if ((st = f8_by_qr(n, x1, x2, &c1, &c2, f)) != PO_OK)
        return st;
    poi_enforce_rank2(f);
    poi_uncondition_F(&c1, &c2, f, G);
    if (!poi_normalize_signed(G, 9))
        return PO_EDEGENERATE;
    memcpy(F, G, sizeof G);
    return PO_OK;
}

/* ---- the 7-point algorithm ---------------------------------------------------------- */

/* the row (x1 ⊗ x2)ᵀ of x1ᵀ F x2 = 0 for vec F (row-major F), x1 = (u[0], u[1], 1),
 * x2 = (u[2], u[3], 1), EN §5.2, without its last entry 1·1 */
static void f7_row(const double u[4], double r[8])
{
    r[0] = u[0] * u[2];
    r[1] = u[0] * u[3];
    r[2] = u[0];
    r[3] = u[1] * u[2];
    r[4] = u[1] * u[3];
    r[5] = u[1];
    r[6] = u[2];
    r[7] = u[3];
}

/* complete unrolling of the fixed-length loops of the 7-point elimination (GCC and Clang;
 * -O2 alone keeps them as loops: measured 230 → 180 ns a null space) */
#if defined(__GNUC__) && !defined(__INTEL_COMPILER)
#define F7_UNROLL _Pragma("GCC unroll 8")
#else
#define F7_UNROLL
#endif

/* Column k of D is spent (below 1e-10 in every row from k on): the largest entry of the
 * columns after it is swapped into column k (with r0 and the unknowns' order col). Returns
 * its magnitude, its row in *pi. */
static double f7_column_pivot(double D[6][8], double r0[8], int col[8], int k, int *pi)
{
    double amax = 0.0, a;
    int i, j, pj = k, t;
    for (j = k + 1; j < 8; j++)
        for (i = k; i < 6; i++)
            if (fabs(D[i][j]) > amax) {
                amax = fabs(D[i][j]);
                *pi = i;
                pj = j;
            }
    t = col[k];
    col[k] = col[pj];
    col[pj] = t;
    for (i = 0; i < 6; i++) {
        a = D[i][k];
        D[i][k] = D[i][pj];
        D[i][pj] = a;
    }
    a = r0[k];
    r0[k] = r0[pj];
    r0[pj] = a;
    return amax;
}

/* Step k of the elimination of f7_null2, called with constant k: inlined, its loops have
 * fixed lengths and unroll, and the update touches only the columns after k. 0 when the
 * pivot falls below 1e-10.
 *
 * With `threshold`, threshold pivoting (as sparse LU codes do): row k stays the pivot row
 * unless its entry is below 1e-3 of the column's largest (measured on conditioned samples
 * of bench_robust's scene: 2.6% of the samples swap at all). The multipliers stay below
 * 10³; the null vectors' residuals were ≤ 1e-13 relative in 99.5% of 20000 samples, at
 * most 7e-12 (partial pivoting: at most 3e-12). The swap decided by data, and the pivot
 * row known only after the search, made partial pivoting two fifths of the solver's time:
 * the sampling loop, whose hypotheses are judged at the pixel level, takes this. */
static inline int f7_eliminate(double D[6][8], double r0[8], int col[8], double dinv[6],
                               int k, int threshold)
{
    double amax = 0.0, inv;
    int i, j, pi = k;
    if (threshold) {
        F7_UNROLL
        for (i = k + 1; i < 6; i++) {
            double a = fabs(D[i][k]);
            amax = a > amax ? a : amax;
        }
        if (fabs(D[k][k]) >= 1e-3 * amax && fabs(D[k][k]) > 1e-10)
            amax = 0.0; /* no swap: the pivot is row k */
        else
            threshold = 0; /* rare: partial pivoting for this step */
    }
    if (!threshold) {
        amax = 0.0;
        F7_UNROLL
        for (i = k; i < 6; i++) { /* branch-free: the winner is data-dependent */
            double a = fabs(D[i][k]);
            int better = a > amax;
            pi = better ? i : pi;
            amax = better ? a : amax;
        }
        if (!(amax > 1e-10) && !(f7_column_pivot(D, r0, col, k, &pi) > 1e-10))
            return 0;
    }
    F7_UNROLL
    for (j = k; j < 8; j++) { /* rows k and pi swapped (a no-op when equal: no branch) */
        double a = D[pi][j];
        D[pi][j] = D[k][j];
        D[k][j] = a;
    }
    inv = 1.0 / D[k][k];
    dinv[k] = inv;
    F7_UNROLL
    for (i = k + 1; i < 6; i++) {
        double m = D[i][k] * inv;
        F7_UNROLL
        for (j = k + 1; j < 8; j++)
            D[i][j] -= m * D[k][j];
    }
    return 1;
}

/*
 * An orthonormal basis f1, f2 of the null space of the 7×9 system of the rows (x1 ⊗ x2)ᵀ:
 * Gaussian elimination with partial pivoting. The last column is all ones, so any row is a
 * pivot of it: row 0 is taken and subtracted from the others (no multiplier), leaving a 6×8
 * system D. Its columns 0…5 are pivoted by rows, multiplied by the pivot's reciprocal (one
 * division a step); a column swap only when a whole column is spent. The back substitution
 * runs for both free unknowns (columns 6, 7) at once, then f8 from row 0. 0 when a pivot
 * falls below 1e-10 of the first pivot, the 1 of the ones column (rank < 7: repeated points,
 * a planar scene…; the points are conditioned, so the scale is one).
 */
static int f7_null2(const double *const u[7], int threshold, double f1[9], double f2[9])
{
    double D[6][8], r0[8], dinv[6], y[9], z[9], qy = 1.0, qz, c;
    int col[8], i, j, k;
    f7_row(u[0], r0);
    F7_UNROLL
    for (i = 0; i < 6; i++) {
        double r[8];
        f7_row(u[i + 1], r);
        F7_UNROLL
        for (j = 0; j < 8; j++)
            D[i][j] = r[j] - r0[j];
    }
    F7_UNROLL
    for (j = 0; j < 8; j++)
        col[j] = j;
    if (!f7_eliminate(D, r0, col, dinv, 0, threshold) ||
        !f7_eliminate(D, r0, col, dinv, 1, threshold) ||
        !f7_eliminate(D, r0, col, dinv, 2, threshold) ||
        !f7_eliminate(D, r0, col, dinv, 3, threshold) ||
        !f7_eliminate(D, r0, col, dinv, 4, threshold) ||
        !f7_eliminate(D, r0, col, dinv, 5, threshold))
        return 0;
    /* both null vectors at once: y6 = 1, y7 = 0 and y6 = 0, y7 = 1 */
    y[6] = z[7] = 1.0;
    y[7] = z[6] = 0.0;
    F7_UNROLL
    for (k = 5; k >= 0; k--) {
        const double *a = D[k];
        double sy = a[6], sz = a[7];
        F7_UNROLL
        for (j = k + 1; j < 6; j++) {
            sy += a[j] * y[j];
            sz += a[j] * z[j];
        }
        y[k] = -sy * dinv[k];
        z[k] = -sz * dinv[k];
        qy += y[k] * y[k];
    }
    y[8] = z[8] = 0.0; /* row 0: r0 · f[0…7] + f8 = 0 */
    F7_UNROLL
    for (j = 0; j < 8; j++) {
        y[8] -= r0[j] * y[j];
        z[8] -= r0[j] * z[j];
    }
    /* orthonormal: Gram–Schmidt of z against y. The free unknowns' basis can be far from
     * orthogonal, and det(F1 + s F2) of two nearly parallel F1, F2 cancels (measured: det F
     * up to 1e-12 instead of 1e-16) */
    qy = 1.0 / sqrt(qy + y[8] * y[8]);
    c = 0.0;
    F7_UNROLL
    for (j = 0; j < 9; j++) {
        y[j] *= qy;
        c += y[j] * z[j];
    }
    qz = 0.0;
    F7_UNROLL
    for (j = 0; j < 9; j++) {
        z[j] -= c * y[j];
        qz += z[j] * z[j];
    }
    qz = 1.0 / sqrt(qz);
    F7_UNROLL
    for (j = 0; j < 8; j++) {
        f1[col[j]] = y[j];
        f2[col[j]] = z[j] * qz;
    }
    f1[8] = y[8];
    f2[8] = z[8] * qz;
    return 1;
}

/* one Newton step on c0 s³ + c1 s² + c2 s + c3 (kept only if it lowers the residual) */
static double f7_newton(const double c[4], double x)
{
    double p = ((c[0] * x + c[1]) * x + c[2]) * x + c[3];
    double dp = (3.0 * c[0] * x + 2.0 * c[1]) * x + c[2], xn, pn;
    if (!(dp != 0.0))
        return x;
    xn = x - p / dp;
    pn = ((c[0] * xn + c[1]) * xn + c[2]) * xn + c[3];
    return fabs(pn) < fabs(p) ? xn : x;
}

/*
 * Real roots of c0 s³ + c1 s² + c2 s + c3 in ascending order: the closed form (Cardano or
 * the trigonometric form) with one Newton step instead of a polishing loop (the 7-point
 * roots need no more: measured residuals at rounding level).
 * Returns 0…3 roots; a vanishing c0 (relative 1e-14) leaves the quadratic.
 */
static int f7_cubic_roots(const double c[4], double r[3])
{
    double cmax = fmax(fmax(fabs(c[0]), fabs(c[1])), fmax(fabs(c[2]), fabs(c[3])));
    double B, C, D, sh, p, q, disc, t;
    int i, k, n;
    if (!(cmax > 0.0) || !isfinite(cmax))
        return 0;
    if (fabs(c[0]) < 1e-14 * cmax) { /* b s² + c s + d */
        double a2 = c[1], b2 = c[2], c2 = c[3], dq, qq;
        if (fabs(a2) < 1e-14 * cmax) {
            if (b2 == 0.0)
                return 0;
            r[0] = -c2 / b2;
            return 1;
        }
        dq = b2 * b2 - 4.0 * a2 * c2;
        if (dq < 0.0)
            return 0;
        qq = -0.5 * (b2 + copysign(sqrt(dq), b2));
        if (qq == 0.0) {
            r[0] = 0.0;
            return 1;
        }
        r[0] = qq / a2;
        r[1] = c2 / qq;
        n = 2;
    } else {
        B = c[1] / c[0];
        C = c[2] / c[0];
        D = c[3] / c[0];
        sh = B / 3.0;
        p = C - B * sh;
        q = 2.0 * sh * sh * sh - sh * C + D;
        disc = 0.25 * q * q + p * p * p / 27.0;
        if (disc >= 0.0) {
            double sq = sqrt(disc), w = cbrt(-0.5 * q + (q <= 0.0 ? sq : -sq));
            r[0] = (w != 0.0 ? w - p / (3.0 * w) : 0.0) - sh;
            n = 1;
        } else { /* three real roots: t = 2ρ cos((φ − 2πk)/3) by one cosine and a sine */
            double rho = sqrt(-p / 3.0), phi, cs, sn;
            phi = acos(fmax(-1.0, fmin(1.0, -q / (2.0 * rho * rho * rho))));
            cs = cos(phi / 3.0);
            sn = sqrt(fmax(0.0, 1.0 - cs * cs));
            r[0] = 2.0 * rho * cs - sh;
            r[1] = rho * (-cs + 1.7320508075688772 * sn) - sh;
            r[2] = rho * (-cs - 1.7320508075688772 * sn) - sh;
            n = 3;
        }
        for (k = 0; k < n; k++)
            r[k] = f7_newton(c, r[k]);
    }
    for (k = n - 1; k > 0; k--) /* ascending: a bubble sort of at most three */
        for (i = 0; i < k; i++)
            if (r[i] > r[i + 1]) {
                t = r[i];
                r[i] = r[i + 1];
                r[i + 1] = t;
            }
    return n;
}

/*
 * The oriented epipolar constraint (Chum, Werner & Matas 2004) of the sample, x1ᵀ F x2 = 0:
 * with the epipole e1 of image 1 (Fᵀ e1 = 0), e1 × x1 and the epipolar line F x2 of a
 * correspondence seen in front of both cameras are equal up to a scale of one sign for all
 * of them. The seven points satisfy x1ᵀ F x2 = 0 exactly, so the two lines are parallel and
 * the sign is well defined (also in conditioned coordinates).
 */
static int f7_oriented(const double F[9], const double *const u[7])
{
    double c0[3], c1[3], c2[3], e[3], a[3], M[9], q0, q1, q2, dmin = 0.0, dmax = 0.0;
    int k;
    for (k = 0; k < 3; k++) {
        c0[k] = F[3 * k];
        c1[k] = F[3 * k + 1];
        c2[k] = F[3 * k + 2];
    }
    /* e1: the largest of the three cross products of the columns of F */
    poi_cross3(c0, c1, e);
    poi_cross3(c0, c2, a);
    q0 = poi_dot3(e, e);
    q1 = poi_dot3(a, a);
    if (q1 > q0) {
        memcpy(e, a, sizeof a);
        q0 = q1;
    }
    poi_cross3(c1, c2, a);
    q2 = poi_dot3(a, a);
    if (q2 > q0)
        memcpy(e, a, sizeof a);
    /* (e × x1) · (F x2) = x1ᵀ M x2 with M = −[e]× F, x1 = (p0, p1, 1), x2 = (p2, p3, 1); the
     * seven signs without a branch (an early exit on the first disagreeing sign mispredicts
     * for nearly every root of a contaminated sample: 50 ns a sample more, 8% of a run at
     * 60% outliers, measured) */
    for (k = 0; k < 3; k++) {
        M[k] = e[2] * F[3 + k] - e[1] * F[6 + k];
        M[3 + k] = e[0] * F[6 + k] - e[2] * F[k];
        M[6 + k] = e[1] * F[k] - e[0] * F[3 + k];
    }
    F7_UNROLL
    for (k = 0; k < 7; k++) {
        const double *p = u[k];
        double d = (M[0] * p[2] + M[1] * p[3] + M[2]) * p[0] +
                   (M[3] * p[2] + M[4] * p[3] + M[5]) * p[1] + (M[6] * p[2] + M[7] * p[3] + M[8]);
        dmin = d < dmin ? d : dmin;
        dmax = d > dmax ? d : dmax;
    }
    return !(dmin < 0.0 && dmax > 0.0); /* zeros (a point at the epipole) decide nothing */
}

int poi_fundamental_7pt_core(const double *const u[7], int flags, double Fc[27])
{
    double f1[9], f2[9], adj1[9], adj2[9], c[4], s[3], t1 = 0.0, t2 = 0.0, cmax;
    int i, j, k, nr, ns = 0;
    if (!f7_null2(u, (flags & POI_F7_THRESHOLD) != 0, f1, f2))
        return 0;
    /* det(F1 + s F2) = det F1 + s tr(adj(F1) F2) + s² tr(adj(F2) F1) + s³ det F2 */
    poi_adj3(f1, adj1);
    poi_adj3(f2, adj2);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            t1 += adj1[3 * i + j] * f2[3 * j + i];
            t2 += adj2[3 * i + j] * f1[3 * j + i];
        }
    c[0] = poi_det3(f2);
    c[1] = t2;
    c[2] = t1;
    c[3] = poi_det3(f1);
    if (!isfinite(c[0] + c[1] + c[2] + c[3])) /* NaN input passes the pivot tests */
        return 0;
    nr = f7_cubic_roots(c, s);
    /* the degree drops when det F2 ≈ 0: s = ∞, F = F2 is a solution */
    cmax = fmax(fmax(fabs(c[0]), fabs(c[1])), fmax(fabs(c[2]), fabs(c[3])));
    if (nr < 3 && fabs(c[0]) < 1e-14 * cmax)
        s[nr++] = HUGE_VAL;
    for (k = 0; k < nr; k++) {
        double *F = Fc + 9 * ns, a = 1.0, b = s[k];
        if (fabs(b) > 1.0) { /* F1 + s F2, scaled by 1/s */
            a = isfinite(b) ? 1.0 / b : 0.0;
            b = 1.0;
        }
        for (i = 0; i < 9; i++)
            F[i] = a * f1[i] + b * f2[i];
        if ((flags & POI_F7_ORIENTED) && !f7_oriented(F, u))
            continue;
        ns++;
    }
    return ns;
}

po_status po_fundamental_7pt(const double x1[21], const double x2[21], double F[27], int *nsol)
{
    double uc[7][4], Fc[27], out[27];
    const double *u[7];
    poi_cond2 c1, c2;
    int k, nr, ns = 0;
    po_status st;
    if (!x1 || !x2 || !F || !nsol)
        return PO_EINVAL;
    if ((st = centroids(7, x1, x2, &c1, &c2)) != PO_OK ||
        (st = spread_and_moments(7, x1, x2, &c1, &c2, NULL)) != PO_OK)
        return st;
    for (k = 0; k < 7; k++) { /* conditioned over these seven points (Hartley) */
        double a[3], b[3];
        poi_cond2_apply(&c1, x1 + 3 * k, a);
        poi_cond2_apply(&c2, x2 + 3 * k, b);
        uc[k][0] = a[0];
        uc[k][1] = a[1];
        uc[k][2] = b[0];
        uc[k][3] = b[1];
        u[k] = uc[k];
    }
    nr = poi_fundamental_7pt_core(u, 0, Fc);
    for (k = 0; k < nr; k++) {
        poi_uncondition_F(&c1, &c2, Fc + 9 * k, out + 9 * ns);
        if (poi_normalize_signed(out + 9 * ns, 9))
            ns++;
    }
    if (ns == 0)
        return PO_EDEGENERATE;
    memcpy(F, out, sizeof(double) * 9 * (size_t)ns);
    *nsol = ns;
    return PO_OK;
}

/* ---- focal lengths (Bougnoux) -------------------------------------------------------- */

/*
 * Bougnoux's f² of the camera whose principal point is p (here e3) in the Hartley–Zisserman
 * form x'ᵀ Fh x = 0 with e' the epipole of the other image (Fhᵀ e' = 0), Ĩ = diag(1, 1, 0):
 *   f² = −(p'ᵀ [e']× Ĩ Fh p)(pᵀ Fhᵀ p') / (p'ᵀ [e']× Ĩ Fh Ĩ Fhᵀ p').
 * With p = p' = e3 the factor pᵀ Fhᵀ p' = Fh33 vanishes exactly when the optical axes meet
 * (are coplanar with the base); the denominator then vanishes too.
 */
static int bougnoux_f2(const double Fh[9], const double ep[3], double *f2)
{
    static const double p[3] = {0.0, 0.0, 1.0};
    double S[9], SI[9], SIF[9], IFt[9], A[9], Fht[9], num1, num2, den, fn = poi_norm(Fh, 9);
    int i;
    poi_skew3(ep, S);
    memcpy(SI, S, sizeof S);
    for (i = 0; i < 3; i++)
        SI[3 * i + 2] = 0.0; /* [e']× Ĩ */
    poi_matmul(3, 3, 3, SI, Fh, SIF);
    poi_transpose3(Fh, Fht);
    memcpy(IFt, Fht, sizeof Fht);
    IFt[6] = IFt[7] = IFt[8] = 0.0; /* Ĩ Fhᵀ */
    poi_matmul(3, 3, 3, SIF, IFt, A);
    num1 = poi_bilinear3(p, SIF, p);
    num2 = poi_bilinear3(p, Fht, p);
    den = poi_bilinear3(p, A, p);
    /* critical: the axes' coplanarity with the base makes both vanish (0/0) */
    if (!(fabs(num2) > 1e-10 * fn) || !(fabs(den) > 1e-10 * fn * fn * fn))
        return 0;
    *f2 = -num1 * num2 / den;
    return isfinite(*f2) && *f2 > 0.0;
}

po_status po_focal_lengths_from_fundamental(const double F[9], const double pp1[2],
                                            const double pp2[2], double *f1, double *f2)
{
    double H1[9] = {0}, H2[9] = {0}, A[9], Ft[9], Fh[9], Fht[9], e1[3], e2[3], L, g1, g2;
    po_status st;
    if (!F || !pp1 || !pp2 || !f1 || !f2)
        return PO_EINVAL;
    if (!poi_finite(F, 9) || !poi_finite(pp1, 2) || !poi_finite(pp2, 2))
        return PO_ENONFINITE;
    /* centre each image on its principal point and scale by a nominal length L (pixels) so
     * that f is of order one in the new units and the thresholds are meaningful:
     * x = Hi x̃ with Hi = [[L, 0, px], [0, L, py], [0, 0, 1]], F̃ = H1ᵀ F H2 */
    L = fmax(1.0, fmax(fmax(fabs(pp1[0]), fabs(pp1[1])), fmax(fabs(pp2[0]), fabs(pp2[1]))));
    H1[0] = H1[4] = L;
    H1[2] = pp1[0];
    H1[5] = pp1[1];
    H1[8] = 1.0;
    H2[0] = H2[4] = L;
    H2[2] = pp2[0];
    H2[5] = pp2[1];
    H2[8] = 1.0;
    poi_transpose3(H1, A);
    poi_matmul(3, 3, 3, A, F, Ft);
    poi_matmul(3, 3, 3, Ft, H2, Fht); /* F̃ (our convention) */
    if (!poi_normalize_signed(Fht, 9))
        return PO_EDEGENERATE;
    st = null_vectors3(Fht, e1, e2);
    if (st != PO_OK)
        return st;
    /* camera 1: Fh = F̃ᵀ (x2ᵀ Fh x1 = 0), e' = e2; camera 2: the roles swap, Fh = F̃, e' = e1 */
    poi_transpose3(Fht, Fh);
    if (!bougnoux_f2(Fh, e2, &g1) || !bougnoux_f2(Fht, e1, &g2))
        return PO_EDEGENERATE;
    *f1 = L * sqrt(g1);
    *f2 = L * sqrt(g2);
    return PO_OK;
}
