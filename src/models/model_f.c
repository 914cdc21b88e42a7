/*
 * The built-in model of the robust engine: F from 7 points (EN §5.2) with DEGENSAC (Chum, Werner & Matas 2005): the minimal
 * solver, the sample checks, the Sampson residuals in batches, the planar test and the
 * refit by the weighted 8-point algorithm.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "conditioning.h"
#include "internal.h"
#include "la/lm.h"
#include "linalg.h"
#include "models_internal.h"
#include "one_image_internal.h"
#include "robust_internal.h"
#include "two_images_internal.h"
#include "porient/robust.h"
#include "porient/geometry.h"
#include "porient/one_image.h"
#include "porient/relative.h"
#include "porient/three_images.h"
#include "porient/two_images.h"

/* ---- F from 7 points (EN §5.2) with DEGENSAC ---- */


/*
 * The 7-point solver of the sampling loop (EN §5.2): poi_fundamental_7pt_core, the core of
 * po_fundamental_7pt, on points conditioned over ALL observations once (f_setup), not per
 * sample; roots failing the oriented epipolar constraint are dropped; each F in pixels,
 * scaled to a largest entry of magnitude one (the Sampson distance does not depend on the
 * scale). A point at infinity (NaN coordinates) ends the sample without a model.
 */
static int f_minimal(void *user, const size_t *idx, double *models)
{
    const fdata *d = (const fdata *)user;
    const double *p[7];
    double Fc[27];
    int k, i, nr, ns = 0;
    for (k = 0; k < 7; k++)
        p[k] = d->cuv + 4 * idx[k];
    nr = poi_fundamental_7pt_core(p, POI_F7_ORIENTED | POI_F7_THRESHOLD, Fc);
    for (k = 0; k < nr; k++) {
        double *F = models + 9 * ns, big = 0.0;
        poi_uncondition_F(&d->c1, &d->c2, Fc + 9 * k, F);
        for (i = 0; i < 9; i++)
            if (fabs(F[i]) > big)
                big = fabs(F[i]);
        if (!(big > 0.0) || !isfinite(big))
            continue;
        big = 1.0 / big; /* one division: the scale is arbitrary */
        for (i = 0; i < 9; i++)
            F[i] *= big;
        ns++;
    }
    return ns;
}

/*
 * The sample check: a repeated point in either image (repeated_point), on the conditioned
 * points of the 7-point solver. Not on every sample of the first run: the sampling loop is
 * tuned, and the 21 pairs of a sample cost 500 instructions of its 7400 in bench_robust
 * (280 with a branch-free filter in SSE2: still 3.3% of a run). Instead f_improve checks
 * the samples whose model became the best (a few per run) and marks the run tainted
 * (f_many_to_one), which is then done again with this check on every sample.
 */
static int f_degenerate(void *user, const size_t *idx)
{
    const fdata *d = (const fdata *)user;
    return poi_repeated_point(d->cuv, 4, 0, 7, idx, d->dup1) ||
           poi_repeated_point(d->cuv, 4, 2, 7, idx, d->dup2);
}

/* sampson2 written out: the engine calls it for every observation of every scored model,
 * and the extra call level cost a quarter of it */
static double f_residual(void *user, const double *F, size_t i)
{
    const double *p = ((const fdata *)user)->uv + 4 * i;
    double u1 = p[0], v1 = p[1], u2 = p[2], v2 = p[3];
    double l10 = F[0] * u2 + F[1] * v2 + F[2];
    double l11 = F[3] * u2 + F[4] * v2 + F[5];
    double l12 = F[6] * u2 + F[7] * v2 + F[8];
    double l20 = F[0] * u1 + F[3] * v1 + F[6];
    double l21 = F[1] * u1 + F[4] * v1 + F[7];
    double e = u1 * l10 + v1 * l11 + l12;
    return e * e / (l10 * l10 + l11 * l11 + l20 * l20 + l21 * l21);
}

/*
 * Weighted 8-point refit (EN §5.2 with weights): poi_fundamental_8pt_w (two_images.c) on the
 * points conditioned once over all observations (f_setup, as the 7-point samples: the
 * refits see inlier sets spread over the images, whose own conditioning differs little, and
 * it saved two passes over the subset per refit, a tenth of a run at 5000 matches), from the
 * current F (its inverse iteration then takes two to four steps), rank 2 by the nearest
 * singular matrix (poi_enforce_rank2, the step of po_fundamental_8pt). (A Sampson
 * reweighting by 1/g_i² of the current F, tried here, made F from exact points 2.5 times
 * worse on the synthetic scenes of test_robust: Sampson's fixed-point scheme is biased.)
 */
static int f_refit(void *user, size_t k, const size_t *idx, const double *w, double *F)
{
    const fdata *d = (const fdata *)user;
    double Fc[9], G[9], F0[9];
    poi_cond2 c1, c2;
    if (k < 8)
        return PO_EDEGENERATE;
    c1 = d->c1;
    c2 = d->c2;
    /* the current F, conditioned, starts the inverse iteration of the weighted 8-point */
    poi_condition_F(&c1, &c2, F, F0);
    if (poi_fundamental_8pt_w(k, d->cuv, idx, w, F0, Fc) != PO_OK)
        return PO_EDEGENERATE;
    poi_enforce_rank2(Fc); /* EN §5.2: the rank-2 step of po_fundamental_8pt */
    poi_uncondition_F(&c1, &c2, Fc, G);
    if (!poi_normalize_signed(G, 9) || !poi_finite(G, 9))
        return PO_EDEGENERATE;
    memcpy(F, G, sizeof G);
    return PO_OK;
}

/* H x2 → Euclidean point of image 1, squared distance to x1 (NaN-safe: +∞) */
static double h_err2(const double H[9], const double *p)
{
    double x = H[0] * p[2] + H[1] * p[3] + H[2], y = H[3] * p[2] + H[4] * p[3] + H[5];
    double z = H[6] * p[2] + H[7] * p[3] + H[8], dx, dy, r;
    if (z == 0.0)
        return HUGE_VAL;
    dx = x / z - p[0];
    dy = y / z - p[1];
    r = dx * dx + dy * dy;
    return isfinite(r) ? r : HUGE_VAL;
}

/*
 * The homography x1 ≅ H x2 of the plane through three correspondences compatible with F
 * (Hartley & Zisserman 2004, result 13.6 written for x1ᵀ F x2 = 0): A = [e1]× F with the epipole
 * e1 of image 1 (Fᵀ e1 = 0), b_i = (x1 × A x2)·(x1 × e1) / ‖x1 × e1‖², H = A − e1 (M⁻¹ b)ᵀ
 * with M the rows x2_iᵀ.
 */
static int h_from_f(const double F[9], const double e1[3], const double *uv, const size_t *t3,
                    double H[9])
{
    double A[9], M[9], b[3], S[9];
    int i, j;
    po_skew(e1, S);
    poi_matmul(3, 3, 3, S, F, A);
    for (i = 0; i < 3; i++) {
        const double *p = uv + 4 * t3[i];
        double x1[3] = {p[0], p[1], 1.0}, x2[3] = {p[2], p[3], 1.0}, Ax[3], c1[3], c2[3], q;
        poi_matmul(3, 3, 1, A, x2, Ax);
        poi_cross3(x1, Ax, c1);
        poi_cross3(x1, e1, c2);
        q = poi_dot3(c2, c2);
        if (!(q > 0.0))
            return 0;
        b[i] = poi_dot3(c1, c2) / q;
        memcpy(M + 3 * i, x2, sizeof x2);
    }
    if (poi_solve(3, M, b) != PO_OK) /* b := M⁻¹ b */
        return 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            H[3 * i + j] = A[3 * i + j] - e1[i] * b[j];
    return poi_finite(H, 9);
}

/* squared distance of two Euclidean points (NaN for a point at infinity: never small) */
static double fdist2(const double *a, const double *b)
{
    return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]);
}

/*
 * The MSAC cost marginalised over the threshold: Σ ρ(r_i) with ρ the truncated quadratic
 * min(r², s²)/s² averaged over s uniform in (0, t]: ρ = 2u − u² for u = r/t < 1, else 1.
 * Between two finished models it judges the fit of the tight core as well as the
 * consensus at t (in the spirit of MAGSAC's σ-consensus: no single threshold), where the
 * cost at t alone differs by a few tenths of a percent on real matches (see poi_f_run).
 */
static double f_marg(const fdata *d, const double F[9])
{
    double s = 0.0, t = sqrt(d->t2);
    size_t i;
    for (i = 0; i < d->n; i++) {
        double r2 = poi_sampson2(F, d->uv + 4 * i), u = sqrt(r2) / t;
        s += r2 < d->t2 ? u * (2.0 - u) : 1.0; /* NaN: 1 */
    }
    return s;
}

static double f_msac(const fdata *d, const double F[9], double bail)
{
    double s = 0.0;
    size_t i;
    for (i = 0; i < d->n && s <= bail; i++) {
        double r2 = poi_sampson2(F, d->uv + 4 * i);
        s += r2 <= d->t2 ? r2 : d->t2;
    }
    return s;
}

/* least-squares homography x1 ≅ H x2 of the correspondences idx (conditioned DLT, two rows
 * per point into a 9×9 normal matrix) */
static int h_fit(const fdata *d, size_t k, const size_t *idx, int warm, double H[9])
{
    double M[81], Sw[24], h[9], h0[9];
    poi_cond2 c1, c2;
    size_t j;
    int i, l;
    if (k < 4 || !poi_subset_cond(d->uv, 4, 0, k, idx, &c1) || !poi_subset_cond(d->uv, 4, 2, k, idx, &c2))
        return 0;
    /* the rows r1 = (0ᵀ, −Xᵀ, v Xᵀ), r2 = (Xᵀ, 0ᵀ, −u Xᵀ) with X = (x, y, 1) give the normal
     * matrix in 3×3 blocks of the sums Σ ω X Xᵀ, ω ∈ {1, u, v, u² + v²}:
     * M = [A1 0 −Au; 0 A1 −Av; −Au −Av Auv] (the 6 distinct entries of X Xᵀ, 4 weights:
     * 24 products per point instead of 90) */
    memset(Sw, 0, sizeof Sw);
    for (j = 0; j < k; j++) {
        const double *p = d->uv + 4 * idx[j];
        double u = c1.s * (p[0] - c1.c[0]), v = c1.s * (p[1] - c1.c[1]);
        double x = c2.s * (p[2] - c2.c[0]), y = c2.s * (p[3] - c2.c[1]);
        double e[6], om[4];
        e[0] = x * x;
        e[1] = x * y;
        e[2] = x;
        e[3] = y * y;
        e[4] = y;
        e[5] = 1.0;
        om[0] = 1.0;
        om[1] = u;
        om[2] = v;
        om[3] = u * u + v * v;
        for (i = 0; i < 4; i++)
            for (l = 0; l < 6; l++)
                Sw[6 * i + l] += om[i] * e[l];
    }
    {
        static const int sym[9] = {0, 1, 2, 1, 3, 4, 2, 4, 5}; /* X Xᵀ entry → e index */
        static const int wb[9] = {0, -1, 1, -1, 0, 2, 1, 2, 3}; /* block → ω (−1: zero) */
        static const double sb[9] = {1, 0, -1, 0, 1, -1, -1, -1, 1}; /* block → sign */
        int bi, bj, r, c;
        for (bi = 0; bi < 3; bi++)
            for (bj = 0; bj < 3; bj++) {
                int w = wb[3 * bi + bj];
                for (r = 0; r < 3; r++)
                    for (c = 0; c < 3; c++)
                        M[9 * (3 * bi + r) + 3 * bj + c] =
                            w < 0 ? 0.0 : sb[3 * bi + bj] * Sw[6 * w + sym[3 * r + c]];
            }
    }
    if (warm) /* the previous H (in H) starts the inverse iteration: H̃0 = T1 H T2⁻¹ */
        poi_condition_H(&c1, &c2, H, h0);
    if (!(warm ? poi_normal9_null_warm(M, h0, h) : poi_normal9_null(M, h)))
        return 0;
    poi_uncondition_H(&c1, &c2, h, H);
    return poi_finite(H, 9);
}

/*
 * The share of the inliers of F that a homography fitted to them carries; F explains nothing
 * beyond a plane (f_planar) when it is 90% or more (the rest may be outliers that fall into
 * the epipolar bands of the arbitrary F). All points on one plane leave a 3-parameter family of F undetermined (EN §5.2: the
 * critical configurations), and any F of the family has all of them as inliers. The fit is
 * trimmed: least squares on all inliers, again on the half closer to it (a few gross
 * outliers in the F bands would spoil a plain fit), then twice on its points within 2t.
 */
static void f_residuals(void *user, const double *F, size_t i0, size_t cnt, double *r2);

static double planar_share(fdata *d, const double F[9], double threshold, double H[9])
{
    double th2 = 4.0 * threshold * threshold, med;
    size_t i, k = 0, in, on = 0, pass, *S = d->idx, *sub;
    double r2[64];
    for (i = 0; i < d->n; i += 64) { /* the inliers of F, by the scoring passes' kernel */
        size_t cnt = d->n - i < 64 ? d->n - i : 64, j;
        f_residuals(d, F, i, cnt, r2);
        for (j = 0; j < cnt; j++)
            if (r2[j] <= d->t2)
                S[k++] = i + j;
    }
    /* at most 256 of them, evenly spread: the share is a ratio, the sample estimates it */
    if (k > 256) {
        for (i = 0; i < 256; i++)
            S[i] = S[i * k / 256];
        k = 256;
    }
    in = k;
    sub = d->idx2;
    if (in < 8 || !h_fit(d, k, S, 0, H))
        return 0.0;
    for (i = 0; i < k; i++)
        d->err[i] = h_err2(H, d->uv + 4 * S[i]);
    med = poi_kth_smallest(d->err, k, k / 2);
    for (i = 0, on = 0; i < in; i++)
        if (h_err2(H, d->uv + 4 * S[i]) <= med)
            sub[on++] = S[i];
    k = on;
    for (pass = 0; pass < 3; pass++) {
        if (!h_fit(d, k, sub, 1, H))
            return 0.0;
        for (i = 0, k = 0; i < in; i++)
            if (h_err2(H, d->uv + 4 * S[i]) <= th2)
                sub[k++] = S[i];
    }
    return (double)k / (double)in;
}

static int f_planar(fdata *d, const double F[9], double threshold)
{
    double H[9];
    return planar_share(d, F, threshold, H) >= 0.9;
}

/*
 * DEGENSAC (Chum, Werner & Matas 2005): if five or more of the seven sample points lie on
 * one plane (a homography H through three of them, compatible with F, carries five within
 * the threshold) — or a plane carries 70% of the inliers of F —, the 7-point F is one of a
 * family [e1]× H and unreliable. Then the
 * plane-and-parallax algorithm: e1 = (x1a × H x2a) × (x1b × H x2b) from two correspondences
 * off the plane, F = [e1]× H (x1ᵀ F x2 = det(x1, e1, H x2) = 0 for the parallax), drawn at
 * random and scored by MSAC; the best replaces F if it scores better.
 */
static int f_improve(void *user, const size_t *smp, double threshold, double *F)
{
    static const size_t trip[5][3] = {{0, 1, 2}, {3, 4, 5}, {0, 1, 6}, {3, 4, 6}, {2, 5, 6}};
    fdata *d = (fdata *)user;
    double e1[3], H[9], Hbest[9], th2 = 4.0 * threshold * threshold, best, cur;
    size_t k, i, nh, ncand, it, iters = 200, best_on = 0;
    int found = 0;
    d->t2 = threshold * threshold;
    if (!d->tainted && f_degenerate(d, smp)) /* the sample check of a new best (f_degenerate) */
        d->tainted = 1;
    if (po_epipoles_from_fundamental(F, e1, NULL) != PO_OK)
        return 0;
    for (k = 0; k < 5; k++) {
        size_t t3[3], on = 0;
        for (i = 0; i < 3; i++)
            t3[i] = smp[trip[k][i]];
        if (!h_from_f(F, e1, d->uv, t3, H))
            continue;
        for (i = 0; i < 7; i++)
            on += h_err2(H, d->uv + 4 * smp[i]) <= th2;
        if (on >= 5 && on > best_on) {
            best_on = on;
            memcpy(Hbest, H, sizeof H);
            found = 1;
        }
    }
    /* the sample test misses planes when the 7-point F is poor: then ask whether a plane
     * carries 70% or more of the inliers of F */
    if (!found && planar_share(d, F, threshold, Hbest) >= 0.7)
        found = 1;
    if (!found)
        return 0;
    /* the correspondences off the plane: candidates for the parallax */
    ncand = 0;
    nh = 0;
    for (i = 0; i < d->n; i++) {
        if (h_err2(Hbest, d->uv + 4 * i) > th2)
            d->idx[ncand++] = i;
        else
            nh++;
    }
    if (ncand < 2)
        return 0;
    best = cur = f_msac(d, F, HUGE_VAL);
    found = 0;
    for (it = 0; it < iters; it++) {
        size_t a = poi_rng_below(&d->rng, ncand), b = poi_rng_below(&d->rng, ncand - 1);
        const double *pa, *pb;
        double xa[3], xb[3], ha[3], hb[3], la[3], lb[3], e[3], S[9], G[9];
        if (b >= a)
            b++;
        pa = d->uv + 4 * d->idx[a];
        pb = d->uv + 4 * d->idx[b];
        /* a pair that shares a point: with x2a = x2b the parallax lines meet in e1 = H x2a
         * and F = [e1]× H has F x2a = 0, its epipole in image 2 on the shared point (with
         * x1a = x1b, e1 = x1a): it explains every match of that point (repeated_point) */
        if (fdist2(pa, pb) <= d->t2 || fdist2(pa + 2, pb + 2) <= d->t2)
            continue;
        xa[0] = pa[2];
        xa[1] = pa[3];
        xb[0] = pb[2];
        xb[1] = pb[3];
        xa[2] = xb[2] = 1.0;
        poi_matmul(3, 3, 1, Hbest, xa, ha);
        poi_matmul(3, 3, 1, Hbest, xb, hb);
        xa[0] = pa[0];
        xa[1] = pa[1];
        xb[0] = pb[0];
        xb[1] = pb[1];
        poi_cross3(xa, ha, la);
        poi_cross3(xb, hb, lb);
        poi_cross3(la, lb, e);
        po_skew(e, S);
        poi_matmul(3, 3, 3, S, Hbest, G);
        if (!poi_normalize_signed(G, 9))
            continue;
        cur = f_msac(d, G, best);
        if (cur < best) {
            size_t nin = 0;
            best = cur;
            memcpy(F, G, sizeof G);
            found = 1;
            /* adaptive: two-point samples from the off-plane set */
            for (i = 0; i < ncand; i++)
                nin += poi_sampson2(G, d->uv + 4 * d->idx[i]) <= d->t2;
            if (nin >= 2) {
                double eps = (double)nin / (double)ncand, need;
                need = log(1e-3) / log1p(-eps * eps);
                if (need < (double)iters)
                    iters = need < (double)it + 1 ? it + 1 : (size_t)need + 1;
            }
        }
    }
    (void)nh;
    return found;
}

/* f_residual over observations i0..i0+cnt−1 (the engine's scoring passes, 40% of a run at
 * 5000 matches before SSE2): two observations at a time where SSE2 is there, the same
 * operations in the same order as f_residual, so the same values bit for bit */
static void f_residuals(void *user, const double *F, size_t i0, size_t cnt, double *r2)
{
    const double *p = ((const fdata *)user)->uv + 4 * i0;
    size_t j = 0;
#if defined(__SSE2__)
    const __m128d F0 = _mm_set1_pd(F[0]), F1 = _mm_set1_pd(F[1]), F2 = _mm_set1_pd(F[2]);
    const __m128d F3 = _mm_set1_pd(F[3]), F4 = _mm_set1_pd(F[4]), F5 = _mm_set1_pd(F[5]);
    const __m128d F6 = _mm_set1_pd(F[6]), F7 = _mm_set1_pd(F[7]), F8 = _mm_set1_pd(F[8]);
    for (; j + 2 <= cnt; j += 2, p += 8) {
        __m128d a = _mm_loadu_pd(p), b = _mm_loadu_pd(p + 2);
        __m128d c = _mm_loadu_pd(p + 4), d = _mm_loadu_pd(p + 6);
        __m128d u1 = _mm_unpacklo_pd(a, c), v1 = _mm_unpackhi_pd(a, c);
        __m128d u2 = _mm_unpacklo_pd(b, d), v2 = _mm_unpackhi_pd(b, d);
        __m128d l10 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(F0, u2), _mm_mul_pd(F1, v2)), F2);
        __m128d l11 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(F3, u2), _mm_mul_pd(F4, v2)), F5);
        __m128d l12 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(F6, u2), _mm_mul_pd(F7, v2)), F8);
        __m128d l20 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(F0, u1), _mm_mul_pd(F3, v1)), F6);
        __m128d l21 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(F1, u1), _mm_mul_pd(F4, v1)), F7);
        __m128d e = _mm_add_pd(_mm_add_pd(_mm_mul_pd(u1, l10), _mm_mul_pd(v1, l11)), l12);
        __m128d g = _mm_add_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(l10, l10), _mm_mul_pd(l11, l11)),
                                          _mm_mul_pd(l20, l20)),
                               _mm_mul_pd(l21, l21));
        _mm_storeu_pd(r2 + j, _mm_div_pd(_mm_mul_pd(e, e), g));
    }
#endif
    for (; j < cnt; j++, p += 4) {
        double u1 = p[0], v1 = p[1], u2 = p[2], v2 = p[3];
        double l10 = F[0] * u2 + F[1] * v2 + F[2];
        double l11 = F[3] * u2 + F[4] * v2 + F[5];
        double l12 = F[6] * u2 + F[7] * v2 + F[8];
        double l20 = F[0] * u1 + F[3] * v1 + F[6];
        double l21 = F[1] * u1 + F[4] * v1 + F[7];
        double e = u1 * l10 + v1 * l11 + l12;
        r2[j] = e * e / (l10 * l10 + l11 * l11 + l20 * l20 + l21 * l21);
    }
}

/* Hartley conditioning of image off/2 over its finite points (conditioning.h; the identity
 * if there are none, or no spread) */
static void global_cond(const double *uv, size_t n, size_t off, poi_cond2 *c)
{
    if (poi_cond2_euclid(n, uv + off, 4, NULL, POI_COND_SKIP_INF, c) != PO_OK) {
        c->c[0] = c->c[1] = 0.0;
        c->s = 1.0;
    }
}

static void f_condition(fdata *d);

static void f_setup(void *user, const builtin_in *in, size_t n, double *scratch,
                    const po_robust_options *o)
{
    fdata *d = (fdata *)user;
    const double *x1 = in->a[0], *x2 = in->a[1];
    size_t i;
    d->n = n;
    d->x1 = x1;
    d->x2 = x2;
    d->uv = scratch;
    d->idx = (size_t *)(void *)(scratch + 4 * n);
    d->err = scratch + 4 * n + n * (sizeof(size_t) + sizeof(double) - 1) / sizeof(double);
    d->idx2 = (size_t *)(void *)(scratch + 7 * n); /* 8n of the 12n doubles (size_t ≤ 8 B) */
    d->t2 = o->threshold * o->threshold;
    poi_rng_seed(&d->rng, o->seed ^ 0xde6e5acUL);
    for (i = 0; i < n; i++) {
        poi_euclid2(x1 + 3 * i, d->uv + 4 * i);
        poi_euclid2(x2 + 3 * i, d->uv + 4 * i + 2);
    }
    d->cuv = scratch + 8 * n;
    f_condition(d);
}

/* Hartley conditioning over all finite points of uv[0..d->n−1], once: the 7-point samples
 * use it */
static void f_condition(fdata *d)
{
    size_t i, n = d->n;
    global_cond(d->uv, n, 0, &d->c1);
    global_cond(d->uv, n, 2, &d->c2);
    for (i = 0; i < n; i++) {
        const double *u = d->uv + 4 * i;
        double *c = d->cuv + 4 * i;
        poi_cond2_apply_euclid(&d->c1, u, c);
        poi_cond2_apply_euclid(&d->c2, u + 2, c + 2);
    }
    d->dup1 = d->t2 * d->c1.s * d->c1.s;
    d->dup2 = d->t2 * d->c2.s * d->c2.s;
    d->tainted = 0;
}

/*
 * Signs of a degenerate run: a best model came from a sample with a repeated point
 * (f_degenerate), or three or more matches lie within t of an epipole of the final F (F
 * NULL: none), where they are inliers whatever their partners (many-to-one matches).
 */
static int f_many_to_one(const fdata *d, const double *F)
{
    double e[2][3];
    size_t i, c[2] = {0, 0};
    int k;
    if (d->tainted)
        return 1;
    if (!F || po_epipoles_from_fundamental(F, e[0], e[1]) != PO_OK)
        return 0;
    for (k = 0; k < 2; k++) {
        if (!(fabs(e[k][2]) > 0.0))
            continue;
        e[k][0] /= e[k][2];
        e[k][1] /= e[k][2];
    }
    for (i = 0; i < d->n; i++) {
        const double *u = d->uv + 4 * i;
        c[0] += e[0][2] != 0.0 && fdist2(u, e[0]) <= d->t2;
        c[1] += e[1][2] != 0.0 && fdist2(u + 2, e[1]) <= d->t2;
    }
    return c[0] >= 3 || c[1] >= 3;
}

static const po_robust_model f_model = {
    .size = sizeof(po_robust_model),
    .sample_size = 7,
    .model_dim = 9,
    .max_models = 3,
    .min_refit = 8,
    .minimal = f_minimal,
    .residual = f_residual,
    .refit = f_refit,
    .improve = f_improve, /* the sample check f_degenerate: see there */
    .residuals = f_residuals,
};

/* the kept matches of a set-aside in front, conditioned anew */
static void f_keep(void *user, const aside *a, size_t k, double *scratch)
{
    fdata *d = (fdata *)user;
    (void)scratch;
    poi_aside_compact(a, k, 4, d->uv);
    d->n = k;
    f_condition(d);
}

/*
 * The run of F: a degenerate run (f_many_to_one) is done again with many-to-one matches set
 * aside (aside: its pass over the points cost 10% of a run at 30% outliers, so only then)
 * and the sample check on every sample; a planar result is refused (DEGENSAC). The first
 * run's F is kept if it explains the kept matches better than the second's (f_marg over
 * them): a run is marked degenerate when one of its bests came from a sample with a
 * repeated point, also when its final F is not one (raw SIFT matches of the motorcycle
 * pair thinned to 90% outliers, seed 5 of test_robust_outliers: the first run's F has 0.98
 * times USAC_MAGSAC's true-match error, the second's 1.17 times; over the 980 kept matches
 * f_marg 855.6 against 859.2, while the MSAC cost, 805.5 against 803.0, is blind to the
 * difference); a degenerate F draws its consensus from the matches set aside, and loses.
 */
po_status poi_f_run(builtin_run *r, double *G, unsigned char *inliers, size_t *n_inliers)
{
    fdata *d = (fdata *)r->d;
    po_robust_model m = f_model;
    aside a;
    size_t i, n = r->n, nk = n, k = 0;
    double G1[9];
    int first = 0; /* the first run's F is kept: the statistics are the second's */
    po_status st = poi_ransac_run(&m, d, n, &r->o, r->ws, G, NULL, NULL);
    if ((st == PO_OK || st == PO_EDEGENERATE) && r->o.degeneracy &&
        f_many_to_one(d, st == PO_OK ? G : NULL)) {
        po_status st1 = st;
        memcpy(G1, G, sizeof G1);
        nk = poi_set_aside(r, &a);
        m.degenerate = f_degenerate;
        st = poi_ransac_run(&m, d, nk, &r->o, r->ws, G, NULL, NULL);
        if (st1 == PO_OK && st == PO_OK && f_marg(d, G1) < f_marg(d, G)) {
            memcpy(G, G1, sizeof G1);
            first = 1;
        }
    }
    if (st == PO_OK && r->o.degeneracy && f_planar(d, G, r->o.threshold))
        st = PO_EDEGENERATE;
    if (st == PO_OK && !poi_normalize_signed(G, 9)) /* a minimal-sample F is scaled otherwise */
        st = PO_EDEGENERATE;
    if (st != PO_OK)
        return st;
    if (nk < n || first) { /* the marks over all matches (and the first run's statistics) */
        f_setup(d, r->in, n, r->scratch, &r->o);
        poi_marks_all(&m, d, n, d->t2, G, inliers, n_inliers, r->o.info);
        return PO_OK;
    }
    for (i = 0; i < n; i++) {
        int in = poi_sampson2(G, d->uv + 4 * i) <= d->t2;
        k += (size_t)in;
        if (inliers)
            inliers[i] = (unsigned char)in;
    }
    if (n_inliers)
        *n_inliers = k;
    return PO_OK;
}

/* the entry of the model in the table of robust_models.c */
const builtin poi_builtin_f = {
    .model = &f_model, .arrays = 2, .cols = {3, 3, 0}, .calib = 0, .out = 9,
    .prepare = NULL, .setup = f_setup, .keep = f_keep, .degensac = 1, .start = NULL,
};
