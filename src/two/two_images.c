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

/* the Hartley conditioning of both images of n correspondences (two_images_internal.h) */
po_status poi_fundamental_condition(size_t n, const double *x1, const double *x2, poi_cond2 *c1,
                                    poi_cond2 *c2)
{
    po_status st = centroids(n, x1, x2, c1, c2);
    return st != PO_OK ? st : spread_and_moments(n, x1, x2, c1, c2, NULL);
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
    return poi_smallest_eig_9(M, f, &lam2, &lmax) == PO_OK && lam2 > POI_TOL_RANK * lmax;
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
