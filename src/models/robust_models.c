/*
 * The built-in models of the robust engine (robust.h): P by the DLT (6 points), F from 7
 * points with DEGENSAC, E from 5 points, the trifocal tensor from 7 point triplets. Each is
 * a po_robust_model over a small struct of the caller's arrays.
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
#include "one_image_internal.h"
#include "resection_internal.h"
#include "robust_internal.h"
#include "two_images_internal.h"
#include "porient/robust.h"
#include "porient/geometry.h"
#include "porient/one_image.h"
#include "porient/relative.h"
#include "porient/resection.h"
#include "porient/three_images.h"
#include "porient/two_images.h"


#define ALIGN 16
#define BUILTIN_DIM 27
#define BUILTIN_MODELS 10

/* engine arrays for the largest built-in model, then 12n doubles and n indices of scratch
 * (F: 4n + n indices + n + n indices + 4n conditioned; E: 10n; P: 2n + 7n; T: 2n + 9n;
 * the resection: 2n + 3n),
 * then the set-aside of many-to-one matches (aside_layout: n doubles, 7n indices, n bytes) */
static size_t builtin_workspace(size_t n)
{
    /* 0 (no size) when the bytes for n observations would not fit in size_t */
    const size_t engine = poi_engine_workspace(BUILTIN_DIM, BUILTIN_MODELS, n);
    const size_t per = sizeof(double) * 14 + sizeof(size_t) * 7 + 1;
    if (engine == 0 || engine > SIZE_MAX - 2 * ALIGN ||
        n > (SIZE_MAX - engine - 2 * ALIGN) / per)
        return 0;
    return engine + per * n + 2 * ALIGN;
}

/* here, not in robust.c, because NULL means the built-in models (the engine calls none) */
size_t po_robust_workspace_size(const po_robust_model *model, size_t n)
{
    return model ? poi_model_workspace(model, n) : builtin_workspace(n);
}

/* ---- shared pieces: the run of a built-in model, 8-point normal equations ---- */

/* resolve options, take the workspace and hand its tail to the model as scratch */
static po_status builtin_begin(const po_robust_options *opt, size_t n, po_robust_options *o,
                               void **ws, void **mem, double **scratch)
{
    po_status st = poi_robust_resolve(opt, o);
    unsigned char *p;
    if (st != PO_OK)
        return st;
    if (o->quality && !poi_finite(o->quality, n))
        return PO_ENONFINITE;
    st = poi_workspace_get(o, builtin_workspace(n), ws, mem);
    if (st != PO_OK)
        return st;
    p = (unsigned char *)poi_ws_after_engine(*ws, BUILTIN_DIM, BUILTIN_MODELS, n);
    *scratch = (double *)(void *)p;
    return PO_OK;
}

/*
 * Many-to-one matches set aside (issue 12): a matcher without a ratio test, or repeated
 * texture, maps many points of one image to ONE keypoint of the other. At most one of those
 * matches is right, yet an F (E) with its epipole on the shared point explains them all —
 * a point there lies on every epipolar line —, a T transferring every pair onto it, a rank-1
 * P projecting every object point onto it. Rejecting the samples that hold two of them
 * (repeated_point) is not enough: an F from a clean sample with its epipole near the point
 * gains part of them, and the refits pull it onto the point (measured: the F of the wrong
 * geometry in 10 of 20 scenes of test_robust's many_to_one scenes with the sample check
 * alone), and at 100 of 200 matches on one point 94% of the samples are rejected and burn
 * the iteration budget. So the matches whose point in some image is shared by three or more
 * matches are set aside (the same coordinates bit for bit: a keypoint's; near-coincident
 * points are left to the sample check, and two matches of one point to it and to the
 * scoring) — for E, T and P before the sampling, for F when a first run shows the signs
 * (f_many_to_one) —: the model is estimated from the rest, and its marks are given over all
 * observations. Open addressing over the points' coordinates: O(n).
 */
typedef struct aside {
    double *qual;       /* n: the kept observations' qualities (PROSAC) */
    size_t *tab, ntab;  /* ntab ≤ 4n slots: observation + 1, 0 empty */
    size_t *rep, *cnt;  /* n each: the first observation of each point, its count */
    size_t *keep;       /* n: the kept observations, in order */
    unsigned char *out; /* n: 1 set aside */
} aside;

static void aside_layout(double *scratch, size_t n, aside *a)
{
    double *base = scratch + 13 * n; /* after the models' 12n and the n-index slot */
    a->qual = base;
    a->tab = (size_t *)(void *)(base + n);
    for (a->ntab = 1; a->ntab < 2 * n; a->ntab *= 2)
        ;
    a->rep = a->tab + 4 * n;
    a->cnt = a->rep + n;
    a->keep = a->cnt + n;
    a->out = (unsigned char *)(void *)(a->keep + n);
    memset(a->out, 0, n);
}

/* out[i] = 1 for the observations whose point (row i of the n × (dim + 1) homogeneous x,
 * after division) is shared by three or more of them */
static void mark_shared(aside *a, const double *x, size_t dim, size_t n)
{
    size_t i, k, mask = a->ntab - 1;
    memset(a->tab, 0, sizeof(size_t) * a->ntab);
    for (i = 0; i < n; i++) {
        const double *p = x + (dim + 1) * i;
        double e[3];
        uint64_t h = UINT64_C(0x9e3779b97f4a7c15);
        size_t slot;
        a->rep[i] = i;
        a->cnt[i] = 0;
        if (p[dim] == 0.0) /* at infinity: no keypoint */
            continue;
        for (k = 0; k < dim; k++) {
            uint64_t b;
            e[k] = p[k] / p[dim] + 0.0; /* + 0.0: −0 and 0 alike */
            memcpy(&b, &e[k], sizeof b);
            h = (h ^ b) * UINT64_C(0xff51afd7ed558ccd);
        }
        h ^= h >> 29;
        for (slot = (size_t)h & mask;; slot = (slot + 1) & mask) {
            size_t j = a->tab[slot];
            const double *q;
            if (j == 0) {
                a->tab[slot] = i + 1;
                a->cnt[i] = 1;
                break;
            }
            q = x + (dim + 1) * (j - 1);
            for (k = 0; k < dim && q[k] / q[dim] + 0.0 == e[k]; k++)
                ;
            if (k == dim) {
                a->rep[i] = j - 1;
                a->cnt[j - 1]++;
                break;
            }
        }
    }
    for (i = 0; i < n; i++)
        if (a->cnt[a->rep[i]] >= 3)
            a->out[i] = 1;
}

/* the kept observations into keep; their count, or n (all kept, keep the identity) if
 * fewer than min_keep would remain */
static size_t aside_keep(aside *a, size_t n, size_t min_keep)
{
    size_t i, k = 0;
    for (i = 0; i < n; i++)
        if (!a->out[i])
            a->keep[k++] = i;
    if (k == n || k < min_keep) {
        for (i = 0; i < n; i++)
            a->keep[i] = i;
        return n;
    }
    return k;
}

/* the options of a run on the kept observations: their qualities */
static void aside_quality(aside *a, size_t k, po_robust_options *o)
{
    size_t j;
    if (!o->quality)
        return;
    for (j = 0; j < k; j++)
        a->qual[j] = o->quality[a->keep[j]];
    o->quality = a->qual;
}

/* rows keep[0..k−1] of the n × w array v moved to the front (keep is increasing) */
static void aside_compact(const aside *a, size_t k, size_t w, double *v)
{
    size_t j;
    for (j = 0; j < k; j++)
        if (a->keep[j] != j)
            memmove(v + w * j, v + w * a->keep[j], sizeof(double) * w);
}

/* the marks, count and statistics (n_inliers, rms, score of po_robust_info) of the final
 * model over all n observations, after a run on the kept ones: residual ≤ t², as the
 * engine's */
static void marks_all(const po_robust_model *m, void *d, size_t n, double t2,
                      const double *model, unsigned char *inliers, size_t *n_inliers,
                      po_robust_info *info)
{
    size_t i, k = 0;
    double ss = 0.0, msac = 0.0;
    for (i = 0; i < n; i++) {
        double r2 = m->residual(d, model, i);
        int in = r2 <= t2;
        if (in) {
            k++;
            ss += r2;
        }
        msac += in ? r2 : t2;
        if (inliers)
            inliers[i] = (unsigned char)in;
    }
    if (n_inliers)
        *n_inliers = k;
    if (info && info->size >= offsetof(po_robust_info, n_inliers) + sizeof info->n_inliers)
        info->n_inliers = k;
    if (info && info->size >= offsetof(po_robust_info, rms) + sizeof info->rms)
        info->rms = k ? sqrt(ss / (double)k) : 0.0;
    if (info && info->size >= offsetof(po_robust_info, score) + sizeof info->score)
        info->score = msac;
}

/* ---- the built-in models as table entries (builtin_ransac, builtin_refine) ---- */

/* the caller's arrays of a built-in model: the observations (F, E: x1, x2; P: x, X; T: x1,
 * x2, x3; rows of homogeneous coordinates) and E's calibrations K1, K2 */
typedef struct builtin_in {
    const double *a[3];
    const double *K[2];
} builtin_in;

struct builtin;

/* a robust run of a built-in model: the model's data d over the n observations in, with the
 * resolved options o, the workspace ws and its scratch tail (builtin_begin) */
typedef struct builtin_run {
    const struct builtin *b;
    void *d;
    const builtin_in *in;
    size_t n;
    po_robust_options o;
    void *ws;
    double *scratch;
} builtin_run;

/*
 * A built-in model, described once for its po_ransac_* and po_refine_* entry points (one
 * skeleton for the eight: builtin_ransac, builtin_refine). The fewest observations come
 * from the model: its sample_size for a robust run, its min_refit for a refinement (and for
 * the observations kept after a set-aside).
 */
typedef struct builtin {
    const po_robust_model *model;
    size_t arrays;  /* observation arrays in builtin_in.a */
    size_t cols[3]; /* doubles per observation of each (homogeneous: a point of cols − 1) */
    size_t calib;   /* 3×3 calibrations in builtin_in.K */
    size_t out;     /* doubles of the public model: the first out of the model's */
    /* optional: what the arrays must also satisfy (E: invertible K, into d), checked before
     * any memory is taken; its status ends the call */
    po_status (*prepare)(void *d, const builtin_in *in);
    /* the model's data d over the n observations; scratch the 12n doubles of the model */
    void (*setup)(void *d, const builtin_in *in, size_t n, double *scratch,
                  const po_robust_options *o);
    /* the k kept observations of a set-aside (aside) in front of the data */
    void (*keep)(void *d, const aside *a, size_t k, double *scratch);
    /* the robust estimate: nonzero for F's own run (f_run: the set-aside only after a
     * degenerate run, DEGENSAC's planar check), 0 for aside_run. A flag, not a function
     * pointer: builtin_ransac calls either directly, so that tools/stack-usage.sh sees
     * their depth (it does not follow indirect calls) */
    int degensac;
    /* optional: a refinement's start model from the caller's (E: its F); NULL: the copy */
    void (*start)(const void *d, const double *out, double *model);
} builtin;

/* the many-to-one observations of the run set aside (aside): the kept ones moved to the
 * front of the model's data and qualities; their count (r->n: none set aside) */
static size_t set_aside(builtin_run *r, aside *a)
{
    const builtin *b = r->b;
    size_t j, k;
    aside_layout(r->scratch, r->n, a);
    for (j = 0; j < b->arrays; j++)
        mark_shared(a, r->in->a[j], b->cols[j] - 1, r->n);
    k = aside_keep(a, r->n, b->model->min_refit);
    if (k < r->n) {
        b->keep(r->d, a, k, r->scratch);
        aside_quality(a, k, &r->o);
    }
    return k;
}

/* the run of E, P and T: the many-to-one observations set aside before the sampling
 * (opt->degeneracy), the engine on the rest, then the marks over all */
static po_status aside_run(builtin_run *r, double *model, unsigned char *inliers,
                           size_t *n_inliers)
{
    aside a;
    size_t n = r->n, nk = r->o.degeneracy ? set_aside(r, &a) : n;
    po_status st = poi_ransac_run(r->b->model, r->d, nk, &r->o, r->ws, model,
                                  nk < n ? NULL : inliers, nk < n ? NULL : n_inliers);
    if (st == PO_OK && nk < n) { /* the marks over all observations */
        r->b->setup(r->d, r->in, n, r->scratch, &r->o);
        marks_all(r->b->model, r->d, n, r->o.threshold * r->o.threshold, model, inliers,
                  n_inliers, r->o.info);
    }
    return st;
}

/* x Euclidean from a homogeneous row; NaN for a point at infinity (an outlier then) */
static void euclid2(const double *x, double *u)
{
    if (x[2] != 0.0) {
        u[0] = x[0] / x[2];
        u[1] = x[1] / x[2];
    } else {
        u[0] = u[1] = (double)NAN;
    }
}

/*
 * Sampson distance², EN §5.1 / Hartley & Zisserman 2004, (11.9) in the convention x1ᵀ F x2 = 0:
 * e = x1ᵀ F x2, l1 = F x2, l2 = Fᵀ x1, d² = e² / (l1₁² + l1₂² + l2₁² + l2₂²), x Euclidean.
 */
static double sampson2(const double F[9], const double *p)
{
    double u1 = p[0], v1 = p[1], u2 = p[2], v2 = p[3];
    double l10 = F[0] * u2 + F[1] * v2 + F[2];
    double l11 = F[3] * u2 + F[4] * v2 + F[5];
    double l12 = F[6] * u2 + F[7] * v2 + F[8];
    double l20 = F[0] * u1 + F[3] * v1 + F[6];
    double l21 = F[1] * u1 + F[4] * v1 + F[7];
    double e = u1 * l10 + v1 * l11 + l12;
    double g = l10 * l10 + l11 * l11 + l20 * l20 + l21 * l21;
    return e * e / g;
}

/* Hartley conditioning of the k points idx of the subset (Euclidean u, v at
 * uv[stride·i + off]): conditioning.h, RMS distance √2; 0 if it has none */
static int subset_cond(const double *uv, size_t stride, size_t off, size_t k,
                       const size_t *idx, poi_cond2 *c)
{
    return poi_cond2_euclid(k, uv + off, stride, idx, 0, c) == PO_OK;
}

/*
 * A repeated point in a sample (many-to-one matches: repeated texture, a matcher without a
 * ratio test): nonzero if two of the k points idx (Euclidean u, v at uv[stride·i + off]) lie
 * within √tol2 of each other, or one is not finite (a point at infinity: no model either).
 * Two matches that share a point constrain the model only through their other points: the
 * 7-point F through a shared x2 has a root with its epipole there (F x2 = 0 when x1a, x1b
 * and the sample fix F x2 ∝ x1a × x1b), which then explains every match of that point,
 * whatever its partner (a point within t of the epipole lies within t of every epipolar
 * line: t, in pixels, is the tolerance); E, T and P alike. Such a sample is degenerate.
 */
static int repeated_point(const double *uv, size_t stride, size_t off, size_t k,
                          const size_t *idx, double tol2)
{
    size_t a, b;
    for (a = 0; a < k; a++) {
        const double *p = uv + stride * idx[a] + off;
        if (!isfinite(p[0]) || !isfinite(p[1]))
            return 1;
        for (b = 0; b < a; b++) {
            const double *q = uv + stride * idx[b] + off;
            double dx = p[0] - q[0], dy = p[1] - q[1];
            if (dx * dx + dy * dy <= tol2)
                return 1;
        }
    }
    return 0;
}

/* ---- F from 7 points (EN §5.2) with DEGENSAC ---- */

typedef struct fdata {
    size_t n;
    const double *x1, *x2; /* n×3 homogeneous */
    double *uv;            /* scratch n×4: u1 v1 u2 v2 (Euclidean) */
    double *cuv;           /* scratch n×4: the same conditioned over all points (7-point) */
    poi_cond2 c1, c2;      /* that conditioning of image 1 and image 2 */
    size_t *idx;           /* scratch n: off-plane candidates of DEGENSAC */
    double *err;           /* scratch n: homography errors of the planarity test */
    size_t *idx2;          /* scratch n: the planarity test's trimmed subset */
    poi_rng rng;           /* DEGENSAC's own stream (seeded from the options) */
    double t2;             /* inlier threshold² (for DEGENSAC's scoring) */
    double dup1, dup2;     /* t² in the conditioned coordinates of image 1, 2 (cuv) */
    int tainted;           /* a best model came from a sample with a repeated point */
} fdata;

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
    return repeated_point(d->cuv, 4, 0, 7, idx, d->dup1) ||
           repeated_point(d->cuv, 4, 2, 7, idx, d->dup2);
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

static double f_msac(const fdata *d, const double F[9], double bail)
{
    double s = 0.0;
    size_t i;
    for (i = 0; i < d->n && s <= bail; i++) {
        double r2 = sampson2(F, d->uv + 4 * i);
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
    if (k < 4 || !subset_cond(d->uv, 4, 0, k, idx, &c1) || !subset_cond(d->uv, 4, 2, k, idx, &c2))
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
                nin += sampson2(G, d->uv + 4 * d->idx[i]) <= d->t2;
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
        euclid2(x1 + 3 * i, d->uv + 4 * i);
        euclid2(x2 + 3 * i, d->uv + 4 * i + 2);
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
    aside_compact(a, k, 4, d->uv);
    d->n = k;
    f_condition(d);
}

/* the run of F: a degenerate run (f_many_to_one) is done again with many-to-one matches set
 * aside (aside: its pass over the points cost 10% of a run at 30% outliers, so only then)
 * and the sample check on every sample; a planar result is refused (DEGENSAC) */
static po_status f_run(builtin_run *r, double *G, unsigned char *inliers, size_t *n_inliers)
{
    fdata *d = (fdata *)r->d;
    po_robust_model m = f_model;
    aside a;
    size_t i, n = r->n, nk = n, k = 0;
    po_status st = poi_ransac_run(&m, d, n, &r->o, r->ws, G, NULL, NULL);
    if ((st == PO_OK || st == PO_EDEGENERATE) && r->o.degeneracy &&
        f_many_to_one(d, st == PO_OK ? G : NULL)) {
        nk = set_aside(r, &a);
        m.degenerate = f_degenerate;
        st = poi_ransac_run(&m, d, nk, &r->o, r->ws, G, NULL, NULL);
    }
    if (st == PO_OK && r->o.degeneracy && f_planar(d, G, r->o.threshold))
        st = PO_EDEGENERATE;
    if (st == PO_OK && !poi_normalize_signed(G, 9)) /* a minimal-sample F is scaled otherwise */
        st = PO_EDEGENERATE;
    if (st != PO_OK)
        return st;
    if (nk < n) { /* the marks over all matches */
        f_setup(d, r->in, n, r->scratch, &r->o);
        marks_all(&m, d, n, d->t2, G, inliers, n_inliers, r->o.info);
        return PO_OK;
    }
    for (i = 0; i < n; i++) {
        int in = sampson2(G, d->uv + 4 * i) <= d->t2;
        k += (size_t)in;
        if (inliers)
            inliers[i] = (unsigned char)in;
    }
    if (n_inliers)
        *n_inliers = k;
    return PO_OK;
}

/* ---- E from 5 points (EN §5.2, DE §4) ---- */

typedef struct edata {
    size_t n;
    double *uv;      /* n×4 pixels: u1 v1 u2 v2 */
    double *nn;      /* n×6 reduced: n1 = K1⁻¹ x1, n2 = K2⁻¹ x2 (homogeneous, w = 1 before) */
    double K1i[9], K2i[9];
    double t2;       /* threshold²: the sample check's tolerance (pixels) */
} edata;

/* the model is (E, F) with F = K1⁻ᵀ E K2⁻¹, the pixel F of the Sampson residual */
static void e_to_f(const edata *d, const double E[9], double F[9])
{
    double A[9], K1iT[9];
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            K1iT[3 * i + j] = d->K1i[3 * j + i];
    poi_matmul(3, 3, 3, E, d->K2i, A);
    poi_matmul(3, 3, 3, K1iT, A, F);
}

static int e_minimal(void *user, const size_t *idx, double *models)
{
    const edata *d = (const edata *)user;
    double a[15], b[15], E[90];
    int k, nsol = 0;
    for (k = 0; k < 5; k++) {
        memcpy(a + 3 * k, d->nn + 6 * idx[k], sizeof(double) * 3);
        memcpy(b + 3 * k, d->nn + 6 * idx[k] + 3, sizeof(double) * 3);
    }
    if (po_essential_5pt(a, b, E, &nsol) != PO_OK)
        return 0;
    for (k = 0; k < nsol; k++) {
        memcpy(models + 18 * k, E + 9 * k, sizeof(double) * 9);
        e_to_f(d, E + 9 * k, models + 18 * k + 9);
    }
    return nsol;
}

/* the sample check: a repeated point in either image (repeated_point), in pixels; a point
 * at infinity (NaN) ends the sample as well */
static int e_degenerate(void *user, const size_t *idx)
{
    const edata *d = (const edata *)user;
    return repeated_point(d->uv, 4, 0, 5, idx, d->t2) ||
           repeated_point(d->uv, 4, 2, 5, idx, d->t2);
}

static double e_residual(void *user, const double *EF, size_t i)
{
    return sampson2(EF + 9, ((const edata *)user)->uv + 4 * i);
}

/* weighted Σ w d² of the Sampson distances in pixels of E over the subset */
static double e_cost(const edata *d, size_t k, const size_t *idx, const double *w,
                     const double E[9])
{
    double F[9], c = 0.0;
    size_t j;
    e_to_f(d, E, F);
    for (j = 0; j < k; j++)
        c += (w ? w[j] : 1.0) * sampson2(F, d->uv + 4 * idx[j]);
    return c;
}

/* E(p) = S(t(p)) R(p): R = exp(S(ω)) R0, t = normalised t0 + a b1 + b b2 (5 parameters) */
static void e_param(const double R0[9], const double t0[3], const double b1[3],
                    const double b2[3], const double p[5], double E[9])
{
    double dR[9], R[9], t[3], S[9], q;
    int i;
    poi_rotation_exp(p, dR);
    poi_matmul(3, 3, 3, dR, R0, R);
    for (i = 0; i < 3; i++)
        t[i] = t0[i] + p[3] * b1[i] + p[4] * b2[i];
    q = sqrt(poi_dot3(t, t));
    for (i = 0; i < 3; i++)
        t[i] /= q;
    po_skew(t, S);
    poi_matmul(3, 3, 3, S, R, E);
}

/*
 * Refit of E: Levenberg–Marquardt on the essential manifold (E = S(t) R, 5 parameters)
 * minimising Σ w d² of the Sampson distances in PIXELS, from the current E (a linear
 * estimate projected to singular values (1, 1, 0) distorts the epipolar geometry in pixels;
 * measured on test_robust's scenes 2–5 times the error of this refit). Jacobian by forward
 * differences of the k signed residuals.
 * The damping: λ from 1e-3, ×10 per rejected step, at most 6 of them per iteration (no
 * cap on λ: the count bounds the work of a refit run inside the sampler), ÷10 while above
 * 1e-9; 8 linearisations and a relative decrease ≤ 1e-10 end this polish (a subset's
 * Sampson cost; LO-RANSAC calls it again); 1e-12 on the diagonal damps a flat direction
 * too. A singular damped system ends it with E as it is.
 */
static const poi_lm_policy E_REFIT_LM = {
    .lambda0 = 1e-3, .up = 10.0, .down = 10.0, .cap = HUGE_VAL, .floor = 1e-9,
    .max_tries = 6, .max_iter = 8, .rel_tol = 1e-10, .damp_add = 1e-12, .damp_zero = 1e-12,
    .singular = PO_EDEGENERATE};

static int e_refit(void *user, size_t k, const size_t *idx, const double *w, double *EF)
{
    const edata *d = (const edata *)user;
    double U[9], Vt[9], sv[3], W[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1}, R0[9], t0[3], b1[3],
           b2[3], A[9], E[9], En[9], p[5], p0[5] = {0, 0, 0, 0, 0}, work[POI_LM_WORK(5)];
    poi_lm lm;
    int i, j, l, rq;
    if (k < 6 || po_essential_project(EF, E) != PO_OK ||
        poi_svd(3, 3, E, sv, U, Vt) != PO_OK)
        return PO_EDEGENERATE;
    /* E = U diag(1,1,0) Vᵀ = S(t) R with t = u3, R = U W Vᵀ (det +1), up to sign */
    for (i = 0; i < 3; i++)
        t0[i] = U[3 * i + 2];
    poi_matmul(3, 3, 3, U, W, A);
    poi_matmul(3, 3, 3, A, Vt, R0);
    if (poi_det3(R0) < 0)
        for (i = 0; i < 9; i++)
            R0[i] = -R0[i];
    /* a basis of the tangent plane of t0 */
    b1[0] = fabs(t0[0]) < 0.9 ? 1.0 : 0.0;
    b1[1] = 1.0 - b1[0];
    b1[2] = 0.0;
    poi_cross3(t0, b1, b2);
    poi_cross3(b2, t0, b1);
    {
        double q1 = sqrt(poi_dot3(b1, b1)), q2 = sqrt(poi_dot3(b2, b2));
        for (i = 0; i < 3; i++) {
            b1[i] /= q1;
            b2[i] /= q2;
        }
    }
    e_param(R0, t0, b1, b2, p0, E);
    /* a non-finite start, or a singular damped system: E as it is (the driver's status) */
    poi_lm_start(&lm, &E_REFIT_LM, 5, work, e_cost(d, k, idx, w, E));
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE) {
        if (rq == POI_LM_LINEARIZE) {
            /* summed in locals, not through lm's pointers (they may alias: 5 % slower) */
            double JtJ[25] = {0}, Jtr[5] = {0}, F[9], Fp[5][9], h = 1e-7;
            size_t jj;
            e_to_f(d, E, F);
            for (l = 0; l < 5; l++) {
                double Ep[9];
                memcpy(p, p0, sizeof p);
                p[l] += h;
                e_param(R0, t0, b1, b2, p, Ep);
                e_to_f(d, Ep, Fp[l]);
            }
            for (jj = 0; jj < k; jj++) {
                const double *q = d->uv + 4 * idx[jj];
                double sw = sqrt(w ? w[jj] : 1.0), r, J[5];
                /* signed Sampson residual e / √g */
                double g, e2 = sampson2(F, q);
                double x1[3] = {q[0], q[1], 1}, x2[3] = {q[2], q[3], 1}, Fx[3];
                poi_matmul(3, 3, 1, F, x2, Fx);
                g = poi_dot3(x1, Fx);
                r = (g >= 0 ? 1.0 : -1.0) * sqrt(e2);
                for (l = 0; l < 5; l++) {
                    double e2p = sampson2(Fp[l], q), gp;
                    poi_matmul(3, 3, 1, Fp[l], x2, Fx);
                    gp = poi_dot3(x1, Fx);
                    J[l] = sw * (((gp >= 0 ? 1.0 : -1.0) * sqrt(e2p)) - r) / h;
                }
                r *= sw;
                for (i = 0; i < 5; i++) {
                    Jtr[i] += J[i] * r;
                    for (j = 0; j < 5; j++)
                        JtJ[5 * i + j] += J[i] * J[j];
                }
            }
            memcpy(lm.N, JtJ, sizeof JtJ);
            for (i = 0; i < 5; i++)
                lm.g[i] = -Jtr[i];
        } else if (rq == POI_LM_TRIAL) {
            for (i = 0; i < 5; i++)
                p[i] = p0[i] + lm.delta[i];
            e_param(R0, t0, b1, b2, p, En);
            lm.trial = e_cost(d, k, idx, w, En);
        } else {
            memcpy(p0, p, sizeof p0);
            memcpy(E, En, sizeof E);
        }
    }
    if (!poi_normalize_signed(E, 9) || !poi_finite(E, 9))
        return PO_EDEGENERATE;
    for (i = 0; i < 9; i++)
        E[i] *= sqrt(2.0);
    memcpy(EF, E, sizeof E);
    e_to_f(d, E, EF + 9);
    return PO_OK;
}

/* K1⁻¹, K2⁻¹ (PO_EDEGENERATE for a singular K) */
static po_status e_prepare(void *user, const builtin_in *in)
{
    edata *d = (edata *)user;
    if (!poi_inv3(in->K[0], d->K1i, 0.0) || !poi_inv3(in->K[1], d->K2i, 0.0))
        return PO_EDEGENERATE;
    return PO_OK;
}

/* the reduced points; K1i, K2i already set (e_prepare) */
static void e_setup(void *user, const builtin_in *in, size_t n, double *scratch,
                    const po_robust_options *o)
{
    edata *d = (edata *)user;
    const double *x1 = in->a[0], *x2 = in->a[1];
    size_t i;
    int v;
    d->n = n;
    d->uv = scratch;
    d->nn = scratch + 4 * n;
    d->t2 = o->threshold * o->threshold;
    for (i = 0; i < n; i++) {
        double *u = d->uv + 4 * i, *q = d->nn + 6 * i;
        double h1[3] = {0, 0, 1}, h2[3] = {0, 0, 1};
        euclid2(x1 + 3 * i, u);
        euclid2(x2 + 3 * i, u + 2);
        h1[0] = u[0];
        h1[1] = u[1];
        h2[0] = u[2];
        h2[1] = u[3];
        poi_matmul(3, 3, 1, d->K1i, h1, q);
        poi_matmul(3, 3, 1, d->K2i, h2, q + 3);
        for (v = 0; v < 2; v++) /* reduced points with third coordinate 1 (any K) */
            if (q[3 * v + 2] != 0.0) {
                q[3 * v] /= q[3 * v + 2];
                q[3 * v + 1] /= q[3 * v + 2];
                q[3 * v + 2] = 1.0;
            }
        for (v = 0; v < 6; v++) /* a point at infinity: NaN, an outlier (not sampled well) */
            if (!isfinite(q[v]))
                q[v] = 0.0;
    }
}

static const po_robust_model e_model = {
    .size = sizeof(po_robust_model),
    .sample_size = 5,
    .model_dim = 18,
    .max_models = 10,
    .min_refit = 6,
    .minimal = e_minimal,
    .residual = e_residual,
    .refit = e_refit,
    .degenerate = e_degenerate,
};

static void e_keep(void *user, const aside *a, size_t k, double *scratch)
{
    edata *d = (edata *)user;
    (void)scratch;
    aside_compact(a, k, 4, d->uv);
    aside_compact(a, k, 6, d->nn);
    d->n = k;
}

/* the model (E, F) of a refinement's start E */
static void e_start(const void *user, const double *E, double *EF)
{
    e_to_f((const edata *)user, E, EF + 9);
}

/* ---- P by the DLT from 6 points (EN §4.2, DE §3.2) ---- */

typedef struct pdata {
    size_t n;
    const double *x, *X; /* n×3, n×4 */
    double *uv;          /* n×2 pixels */
    double t2;           /* threshold²: the sample check's tolerance (pixels) */
} pdata;

/*
 * The sample check: a repeated image point (repeated_point, pixels) or object point (the
 * homogeneous 4-vectors parallel to 1e-10: the object frame has no pixel scale; in UTM
 * coordinates of 5·10⁶ m that is half a millimetre). 100 object points on one image point
 * are projected there by a rank-1 P = x aᵀ, one object point on two image points cannot
 * be fitted: such a sample is degenerate either way.
 */
static int p_degenerate(void *user, const size_t *idx)
{
    const pdata *d = (const pdata *)user;
    int a, b;
    if (repeated_point(d->uv, 2, 0, 6, idx, d->t2))
        return 1;
    for (a = 0; a < 6; a++)
        for (b = 0; b < a; b++) {
            const double *X = d->X + 4 * idx[a], *Y = d->X + 4 * idx[b];
            double xx = 0.0, yy = 0.0, xy = 0.0;
            int k;
            for (k = 0; k < 4; k++) {
                xx += X[k] * X[k];
                yy += Y[k] * Y[k];
                xy += X[k] * Y[k];
            }
            if (xx * yy - xy * xy <= 1e-20 * xx * yy)
                return 1;
        }
    return 0;
}

static int p_minimal(void *user, const size_t *idx, double *P)
{
    const pdata *d = (const pdata *)user;
    double a[18], b[24];
    int k;
    for (k = 0; k < 6; k++) {
        memcpy(a + 3 * k, d->x + 3 * idx[k], sizeof(double) * 3);
        memcpy(b + 4 * k, d->X + 4 * idx[k], sizeof(double) * 4);
    }
    return po_dlt(6, a, b, P) == PO_OK ? 1 : 0;
}

/* reprojection error²: ‖(P X)₁₂ / (P X)₃ − x‖² (collinearity, EN §4.1) */
static double p_residual(void *user, const double *P, size_t i)
{
    const pdata *d = (const pdata *)user;
    const double *X = d->X + 4 * i, *u = d->uv + 2 * i;
    double z = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11] * X[3], dx, dy, r;
    if (z == 0.0)
        return HUGE_VAL;
    dx = (P[0] * X[0] + P[1] * X[1] + P[2] * X[2] + P[3] * X[3]) / z - u[0];
    dy = (P[4] * X[0] + P[5] * X[1] + P[6] * X[2] + P[7] * X[3]) / z - u[1];
    r = dx * dx + dy * dy;
    return isfinite(r) ? r : HUGE_VAL;
}

/*
 * Weighted DLT (EN §4.2 with weights): image points conditioned over the subset (x̃ = s(x
 * − m)), object points likewise in 3D (X̃ = (s₃(X − m₃), 1), X Euclidean; points at infinity
 * keep their direction, scaled), the rows √w (X̃ᵀ, 0, −ũ X̃ᵀ), √w (0, X̃ᵀ, −ṽ X̃ᵀ) solved by
 * poi_dlt_w (one_image.c: po_dlt's normal equations and Schur solver, or, where their vector
 * would lose accuracy, a QR factor of the rows: linalg.h), P = T₂⁻¹ P̃ T₃, ‖P‖ = 1 with the
 * sign of the start.
 */
/* the conditioned observation idx[i] of a refit, for poi_dlt_w: x̃ by the subset's c2, X̃ by
 * its c3 (points at infinity: X̃ = (s₃ X, 0)) */
typedef struct p_subset {
    const pdata *d;
    const size_t *idx;
    poi_cond2 c2;
    poi_cond3 c3;
} p_subset;

static void p_row(const void *ctx, size_t i, double *uu, double *vv, double Xt[4])
{
    const p_subset *ps = (const p_subset *)ctx;
    const double *X = ps->d->X + 4 * ps->idx[i], *u = ps->d->uv + 2 * ps->idx[i];
    int a;
    *uu = ps->c2.s * (u[0] - ps->c2.c[0]);
    *vv = ps->c2.s * (u[1] - ps->c2.c[1]);
    if (!poi_cond_at_infinity(X, 4)) {
        poi_cond3_apply(&ps->c3, X, Xt);
    } else {
        for (a = 0; a < 3; a++)
            Xt[a] = ps->c3.s * X[a];
        Xt[3] = 0.0;
    }
}

static int p_refit(void *user, size_t k, const size_t *idx, const double *w, double *P)
{
    const pdata *d = (const pdata *)user;
    double Z[12], Pt[12], q, dot = 0;
    p_subset ps;
    int a;
    if (k < 6 || !subset_cond(d->uv, 2, 0, k, idx, &ps.c2) ||
        poi_cond3_points(k, d->X, idx, POI_COND_SKIP_INF, &ps.c3) != PO_OK)
        return PO_EDEGENERATE;
    /* the weighted DLT of po_dlt on the subset so conditioned */
    ps.d = d;
    ps.idx = idx;
    if (poi_dlt_w(k, p_row, &ps, w, Z) != PO_OK)
        return PO_EDEGENERATE;
    poi_uncondition_P(&ps.c2, &ps.c3, Z, Pt); /* P = T₂⁻¹ P̃ T₃ */
    q = poi_norm(Pt, 12);
    if (!(q > 0.0) || !poi_finite(Pt, 12))
        return PO_EDEGENERATE;
    for (a = 0; a < 12; a++)
        dot += Pt[a] * P[a];
    if (dot < 0.0)
        q = -q;
    for (a = 0; a < 12; a++)
        P[a] = Pt[a] / q;
    return PO_OK;
}

static void p_setup(void *user, const builtin_in *in, size_t n, double *scratch,
                    const po_robust_options *o)
{
    pdata *d = (pdata *)user;
    size_t i;
    d->n = n;
    d->x = in->a[0];
    d->X = in->a[1];
    d->uv = scratch;
    d->t2 = o->threshold * o->threshold;
    for (i = 0; i < n; i++)
        euclid2(d->x + 3 * i, d->uv + 2 * i);
}

static const po_robust_model p_model = {
    .size = sizeof(po_robust_model),
    .sample_size = 6,
    .model_dim = 12,
    .max_models = 1,
    .min_refit = 6,
    .minimal = p_minimal,
    .residual = p_residual,
    .refit = p_refit,
    .degenerate = p_degenerate,
};

/* the kept correspondences copied behind uv (2n + 3n + 4n of the 12n) */
static void p_keep(void *user, const aside *a, size_t k, double *scratch)
{
    pdata *d = (pdata *)user;
    double *xk = scratch + 2 * d->n, *Xk = scratch + 5 * d->n;
    size_t j;
    for (j = 0; j < k; j++) {
        memcpy(xk + 3 * j, d->x + 3 * a->keep[j], sizeof(double) * 3);
        memcpy(Xk + 4 * j, d->X + 4 * a->keep[j], sizeof(double) * 4);
    }
    aside_compact(a, k, 2, d->uv);
    d->n = k;
    d->x = xk;
    d->X = Xk;
}

/* ---- the trifocal tensor from 7 point triplets (EN §6.2) ---- */

typedef struct tdata {
    size_t n;
    const double *x1, *x2, *x3; /* n×3 each */
    double *uv3;                /* n×2 pixels of image 3 */
    double *g;                  /* gather buffer 9n: the refit's subset of x1, x2, x3 */
    const size_t *map;          /* observation → triplet (the kept ones, aside); NULL: same */
    double t2;                  /* threshold²: the sample check's tolerance (pixels) */
} tdata;

/* the triplet of observation i */
static size_t t_obs(const tdata *d, size_t i)
{
    return d->map ? d->map[i] : i;
}

static int t_minimal(void *user, const size_t *idx, double *T)
{
    const tdata *d = (const tdata *)user;
    double a[21], b[21], c[21];
    int k;
    for (k = 0; k < 7; k++) {
        size_t i = t_obs(d, idx[k]);
        memcpy(a + 3 * k, d->x1 + 3 * i, sizeof(double) * 3);
        memcpy(b + 3 * k, d->x2 + 3 * i, sizeof(double) * 3);
        memcpy(c + 3 * k, d->x3 + 3 * i, sizeof(double) * 3);
    }
    return po_trifocal_linear(7, a, b, c, 0, NULL, NULL, NULL, T) == PO_OK ? 1 : 0;
}

/* the sample check: a repeated point in any of the three images (repeated_point), pixels */
static int t_degenerate(void *user, const size_t *idx)
{
    static const size_t id[7] = {0, 1, 2, 3, 4, 5, 6};
    const tdata *d = (const tdata *)user;
    const double *x[3];
    double u[14];
    int v, k;
    x[0] = d->x1;
    x[1] = d->x2;
    x[2] = d->x3;
    for (v = 0; v < 3; v++) {
        for (k = 0; k < 7; k++)
            euclid2(x[v] + 3 * t_obs(d, idx[k]), u + 2 * k);
        if (repeated_point(u, 2, 0, 7, id, d->t2))
            return 1;
    }
    return 0;
}

/* transfer error²: x1, x2 transferred into image 3 (EN (7), po_trifocal_transfer) vs x3 */
static double t_residual(void *user, const double *T, size_t i)
{
    const tdata *d = (const tdata *)user;
    double x3[3], dx, dy, r;
    i = t_obs(d, i);
    if (po_trifocal_transfer(T, d->x1 + 3 * i, d->x2 + 3 * i, x3) != PO_OK || x3[2] == 0.0)
        return HUGE_VAL;
    dx = x3[0] / x3[2] - d->uv3[2 * i];
    dy = x3[1] / x3[2] - d->uv3[2 * i + 1];
    r = dx * dx + dy * dy;
    return isfinite(r) ? r : HUGE_VAL;
}

/* po_trifocal_linear on the subset. It takes no weights: with weights, the triplets of
 * weight ≥ 0.5 are used (IRLS becomes iterated least squares on the well-fitting points) */
static int t_refit(void *user, size_t k, const size_t *idx, const double *w, double *T)
{
    const tdata *d = (const tdata *)user;
    double *a = d->g, *b = d->g + 3 * k, *c = d->g + 6 * k, Tn[27];
    size_t j, m = 0;
    for (j = 0; j < k; j++) {
        size_t i = t_obs(d, idx[j]);
        if (w && w[j] < 0.5)
            continue;
        memcpy(a + 3 * m, d->x1 + 3 * i, sizeof(double) * 3);
        memcpy(b + 3 * m, d->x2 + 3 * i, sizeof(double) * 3);
        memcpy(c + 3 * m, d->x3 + 3 * i, sizeof(double) * 3);
        m++;
    }
    if (m < 7 || po_trifocal_linear(m, a, b, c, 0, NULL, NULL, NULL, Tn) != PO_OK)
        return PO_EDEGENERATE;
    memcpy(T, Tn, sizeof Tn);
    return PO_OK;
}

static void t_setup(void *user, const builtin_in *in, size_t n, double *scratch,
                    const po_robust_options *o)
{
    tdata *d = (tdata *)user;
    size_t i;
    d->n = n;
    d->x1 = in->a[0];
    d->x2 = in->a[1];
    d->x3 = in->a[2];
    d->uv3 = scratch;
    d->g = scratch + 2 * n;
    d->map = NULL;
    d->t2 = o->threshold * o->threshold;
    for (i = 0; i < n; i++)
        euclid2(d->x3 + 3 * i, d->uv3 + 2 * i);
}

static const po_robust_model t_model = {
    .size = sizeof(po_robust_model),
    .sample_size = 7,
    .model_dim = 27,
    .max_models = 1,
    .min_refit = 7,
    .minimal = t_minimal,
    .residual = t_residual,
    .refit = t_refit,
    .degenerate = t_degenerate,
};

/* the kept triplets by the map (the caller's arrays stay) */
static void t_keep(void *user, const aside *a, size_t k, double *scratch)
{
    (void)k;
    (void)scratch;
    ((tdata *)user)->map = a->keep;
}

/* ---- R, X0 by P3P with known K (issue 15, resection.h) ---- */

typedef struct rdata {
    size_t n;
    double *uv;      /* n×2 pixels */
    double *Xe;      /* n×3 Euclidean object points (NaN at infinity: an outlier) */
    double K[9], Ki[9]; /* K / K33 and its inverse */
    double t2;       /* threshold²: the sample check's tolerance (pixels) */
} rdata;

/* P3P on the sample: up to 4 models (R row-major, X0) */
static int r_minimal(void *user, const size_t *idx, double *models)
{
    const rdata *d = (const rdata *)user;
    double y[9], Xe[9], R[36], X0[12];
    int k, n;
    for (k = 0; k < 3; k++) {
        const double h[3] = {d->uv[2 * idx[k]], d->uv[2 * idx[k] + 1], 1.0};
        double r[3];
        poi_matvec3(d->Ki, h, r);
        if (!poi_unit_ray(r, y + 3 * k))
            return 0;
        memcpy(Xe + 3 * k, d->Xe + 3 * idx[k], sizeof(double) * 3);
    }
    n = poi_p3p(y, Xe, R, X0);
    for (k = 0; k < n; k++) {
        memcpy(models + 12 * k, R + 9 * k, sizeof(double) * 9);
        memcpy(models + 12 * k + 9, X0 + 3 * k, sizeof(double) * 3);
    }
    return n > 0 ? n : 0;
}

/* the sample check: a repeated image point (repeated_point, pixels) */
static int r_degenerate(void *user, const size_t *idx)
{
    const rdata *d = (const rdata *)user;
    return repeated_point(d->uv, 2, 0, 3, idx, d->t2);
}

/* reprojection error² in pixels; a point behind the camera is an outlier (HUGE_VAL) */
static double r_residual(void *user, const double *M, size_t i)
{
    const rdata *d = (const rdata *)user;
    const double *X = d->Xe + 3 * i, *K = d->K;
    const double a = X[0] - M[9], b = X[1] - M[10], c = X[2] - M[11];
    const double z = M[6] * a + M[7] * b + M[8] * c;
    double xn, yn, du, dv, r;
    if (!(z > 0.0))
        return HUGE_VAL;
    xn = (M[0] * a + M[1] * b + M[2] * c) / z;
    yn = (M[3] * a + M[4] * b + M[5] * c) / z;
    du = K[0] * xn + K[1] * yn + K[2] - d->uv[2 * i];
    dv = K[4] * yn + K[5] - d->uv[2 * i + 1];
    r = du * du + dv * dv;
    return isfinite(r) ? r : HUGE_VAL;
}

/* the weighted maximum-likelihood pose on the subset from the current one (the LM of
 * po_refine_resection, K fixed) */
static int r_refit(void *user, size_t k, const size_t *idx, const double *w, double *M)
{
    const rdata *d = (const rdata *)user;
    double K[9], RX[12]; /* R then X0, one copy of the model (GCC's -Warray-bounds under
                          * -fsanitize misread two copies from M and M + 9) */
    poi_resect_obs o;
    if (k < 4)
        return PO_EDEGENERATE;
    o.x = d->uv;
    o.X = d->Xe;
    o.idx = idx;
    o.w = w;
    o.k = k;
    o.euclid = 1;
    memcpy(K, d->K, sizeof K);
    memcpy(RX, M, sizeof RX);
    if (poi_resection_lm(&o, 0, K, RX, RX + 9, NULL) != PO_OK)
        return PO_EDEGENERATE;
    memcpy(M, RX, sizeof RX);
    return PO_OK;
}

/* K / K33 and its inverse (PO_EDEGENERATE: K33 = 0 or K singular) */
static po_status r_prepare(void *user, const builtin_in *in)
{
    rdata *d = (rdata *)user;
    int i;
    if (in->K[0][8] == 0.0)
        return PO_EDEGENERATE;
    for (i = 0; i < 9; i++)
        d->K[i] = in->K[0][i] / in->K[0][8];
    d->K[3] = d->K[6] = d->K[7] = 0.0;
    d->K[8] = 1.0;
    return poi_inv3(d->K, d->Ki, 0.0) ? PO_OK : PO_EDEGENERATE;
}

static void r_setup(void *user, const builtin_in *in, size_t n, double *scratch,
                    const po_robust_options *o)
{
    rdata *d = (rdata *)user;
    const double *X = in->a[1];
    size_t i;
    d->n = n;
    d->uv = scratch;
    d->Xe = scratch + 2 * n;
    d->t2 = o->threshold * o->threshold;
    for (i = 0; i < n; i++) {
        euclid2(in->a[0] + 3 * i, d->uv + 2 * i);
        d->Xe[3 * i] = X[4 * i] / X[4 * i + 3];
        d->Xe[3 * i + 1] = X[4 * i + 1] / X[4 * i + 3];
        d->Xe[3 * i + 2] = X[4 * i + 2] / X[4 * i + 3];
    }
}

static const po_robust_model r_model = {
    .size = sizeof(po_robust_model),
    .sample_size = 3,
    .model_dim = 12,
    .max_models = 4,
    .min_refit = 4,
    .minimal = r_minimal,
    .residual = r_residual,
    .refit = r_refit,
    .degenerate = r_degenerate,
};

static void r_keep(void *user, const aside *a, size_t k, double *scratch)
{
    rdata *d = (rdata *)user;
    (void)scratch;
    aside_compact(a, k, 2, d->uv);
    aside_compact(a, k, 3, d->Xe);
    d->n = k;
}

/* ---- M-estimation of the built-in models over all observations ---- */

/* IRLS of a set-up built-in model: the weights and indices in the engine part of ws */
static po_status builtin_irls(const po_robust_model *m, void *d, size_t n, int est, double c,
                              int iterations, void *ws, double *model)
{
    unsigned char *p = (unsigned char *)ws;
    double *w;
    if ((uintptr_t)p % ALIGN)
        p += ALIGN - (uintptr_t)p % ALIGN;
    w = (double *)(void *)p;
    return poi_irls(m, d, n, est, c, iterations, (size_t *)(void *)(w + n), w, model);
}

static po_status refine_args(int est, double c, int iterations)
{
    if (est < PO_MEST_NONE || est > PO_MEST_TUKEY || !(c > 0.0) || !isfinite(c) ||
        iterations < 1)
        return PO_EINVAL;
    return PO_OK;
}

/* workspace of a refinement (allocated: these functions take none) */
static po_status refine_begin(size_t n, void **ws, double **scratch)
{
    po_robust_options o;
    void *mem;
    po_status st;
    po_robust_options_init(&o);
    st = poi_workspace_get(&o, builtin_workspace(n), ws, &mem);
    if (st != PO_OK)
        return st;
    *scratch = (double *)poi_ws_after_engine(*ws, BUILTIN_DIM, BUILTIN_MODELS, n);
    return PO_OK;
}

/* ---- the eight entry points: one table entry per model, one skeleton for all ---- */

static const builtin builtin_f = {
    .model = &f_model, .arrays = 2, .cols = {3, 3, 0}, .calib = 0, .out = 9,
    .prepare = NULL, .setup = f_setup, .keep = f_keep, .degensac = 1, .start = NULL,
};
static const builtin builtin_e = {
    .model = &e_model, .arrays = 2, .cols = {3, 3, 0}, .calib = 2, .out = 9,
    .prepare = e_prepare, .setup = e_setup, .keep = e_keep, .degensac = 0, .start = e_start,
};
static const builtin builtin_p = {
    .model = &p_model, .arrays = 2, .cols = {3, 4, 0}, .calib = 0, .out = 12,
    .prepare = NULL, .setup = p_setup, .keep = p_keep, .degensac = 0, .start = NULL,
};
static const builtin builtin_t = {
    .model = &t_model, .arrays = 3, .cols = {3, 3, 3}, .calib = 0, .out = 27,
    .prepare = NULL, .setup = t_setup, .keep = t_keep, .degensac = 0, .start = NULL,
};
static const builtin builtin_r = {
    .model = &r_model, .arrays = 2, .cols = {3, 4, 0}, .calib = 1, .out = 12,
    .prepare = r_prepare, .setup = r_setup, .keep = r_keep, .degensac = 0, .start = NULL,
};

/* the data of any built-in model */
typedef union builtin_data {
    fdata f;
    edata e;
    pdata p;
    tdata t;
    rdata r;
} builtin_data;

/* the arguments every entry point checks first: no NULL array or output, a valid count */
static int builtin_args(const builtin *b, size_t n, const builtin_in *in, const double *out)
{
    size_t j;
    for (j = 0; j < b->arrays; j++)
        if (!in->a[j])
            return 0;
    for (j = 0; j < b->calib; j++)
        if (!in->K[j])
            return 0;
    return out && poi_count_ok(n);
}

/* no NaN or Inf in the arrays and calibrations */
static int builtin_finite(const builtin *b, size_t n, const builtin_in *in)
{
    size_t j;
    for (j = 0; j < b->arrays; j++)
        if (!poi_finite(in->a[j], b->cols[j] * n))
            return 0;
    for (j = 0; j < b->calib; j++)
        if (!poi_finite(in->K[j], 9))
            return 0;
    return 1;
}

/* po_ransac_*: check, set up, run the model's robust estimate, copy out (robust.h) */
static po_status builtin_ransac(const builtin *b, size_t n, const builtin_in *in,
                                const po_robust_options *opt, double *out,
                                unsigned char *inliers, size_t *n_inliers)
{
    builtin_data d;
    builtin_run r;
    void *mem;
    double model[BUILTIN_DIM];
    po_status st;
    if (!builtin_args(b, n, in, out))
        return PO_EINVAL;
    if (n < b->model->sample_size)
        return PO_ETOOFEW;
    if (!builtin_finite(b, n, in))
        return PO_ENONFINITE;
    if (b->prepare && (st = b->prepare(&d, in)) != PO_OK)
        return st;
    st = builtin_begin(opt, n, &r.o, &r.ws, &mem, &r.scratch);
    if (st != PO_OK)
        return st;
    r.b = b;
    r.d = &d;
    r.in = in;
    r.n = n;
    b->setup(&d, in, n, r.scratch, &r.o);
    st = b->degensac ? f_run(&r, model, inliers, n_inliers)
                  : aside_run(&r, model, inliers, n_inliers);
    if (st == PO_OK)
        memcpy(out, model, sizeof(double) * b->out);
    poi_free(mem);
    return st;
}

/* po_refine_*: check, set up with the default options, IRLS from the caller's model */
static po_status builtin_refine(const builtin *b, size_t n, const builtin_in *in, int est,
                                double c, int iterations, double *inout)
{
    builtin_data d;
    po_robust_options o;
    void *ws;
    double *scratch, model[BUILTIN_DIM];
    po_status st;
    if (!builtin_args(b, n, in, inout))
        return PO_EINVAL;
    if ((st = refine_args(est, c, iterations)) != PO_OK)
        return st;
    if (n < b->model->min_refit)
        return PO_ETOOFEW;
    if (!builtin_finite(b, n, in) || !poi_finite(inout, b->out))
        return PO_ENONFINITE;
    if (b->prepare && (st = b->prepare(&d, in)) != PO_OK)
        return st;
    if ((st = refine_begin(n, &ws, &scratch)) != PO_OK)
        return st;
    po_robust_options_init(&o);
    b->setup(&d, in, n, scratch, &o);
    memcpy(model, inout, sizeof(double) * b->out);
    if (b->start)
        b->start(&d, inout, model);
    st = builtin_irls(b->model, &d, n, est, c, iterations, ws, model);
    if (st == PO_OK)
        memcpy(inout, model, sizeof(double) * b->out);
    poi_free(ws);
    return st;
}

po_status po_ransac_fundamental(size_t n, const double *x1, const double *x2,
                                const po_robust_options *opt, double F[9],
                                unsigned char *inliers, size_t *n_inliers)
{
    const builtin_in in = {{x1, x2, NULL}, {NULL, NULL}};
    return builtin_ransac(&builtin_f, n, &in, opt, F, inliers, n_inliers);
}

po_status po_ransac_essential(size_t n, const double *x1, const double *x2, const double K1[9],
                              const double K2[9], const po_robust_options *opt, double E[9],
                              unsigned char *inliers, size_t *n_inliers)
{
    const builtin_in in = {{x1, x2, NULL}, {K1, K2}};
    return builtin_ransac(&builtin_e, n, &in, opt, E, inliers, n_inliers);
}

po_status po_ransac_dlt(size_t n, const double *x, const double *X,
                        const po_robust_options *opt, double P[12], unsigned char *inliers,
                        size_t *n_inliers)
{
    const builtin_in in = {{x, X, NULL}, {NULL, NULL}};
    return builtin_ransac(&builtin_p, n, &in, opt, P, inliers, n_inliers);
}

po_status po_ransac_trifocal(size_t n, const double *x1, const double *x2, const double *x3,
                             const po_robust_options *opt, double T[27],
                             unsigned char *inliers, size_t *n_inliers)
{
    const builtin_in in = {{x1, x2, x3}, {NULL, NULL}};
    return builtin_ransac(&builtin_t, n, &in, opt, T, inliers, n_inliers);
}

po_status po_refine_fundamental(size_t n, const double *x1, const double *x2, int mestimator,
                                double c, int iterations, double F[9])
{
    const builtin_in in = {{x1, x2, NULL}, {NULL, NULL}};
    return builtin_refine(&builtin_f, n, &in, mestimator, c, iterations, F);
}

po_status po_refine_essential(size_t n, const double *x1, const double *x2, const double K1[9],
                              const double K2[9], int mestimator, double c, int iterations,
                              double E[9])
{
    const builtin_in in = {{x1, x2, NULL}, {K1, K2}};
    return builtin_refine(&builtin_e, n, &in, mestimator, c, iterations, E);
}

po_status po_refine_dlt(size_t n, const double *x, const double *X, int mestimator, double c,
                        int iterations, double P[12])
{
    const builtin_in in = {{x, X, NULL}, {NULL, NULL}};
    return builtin_refine(&builtin_p, n, &in, mestimator, c, iterations, P);
}

po_status po_refine_trifocal(size_t n, const double *x1, const double *x2, const double *x3,
                             int mestimator, double c, int iterations, double T[27])
{
    const builtin_in in = {{x1, x2, x3}, {NULL, NULL}};
    return builtin_refine(&builtin_t, n, &in, mestimator, c, iterations, T);
}

po_status po_ransac_resection(size_t n, const double *x, const double *X, const double K[9],
                              const po_robust_options *opt, double R[9], double X0[3],
                              unsigned char *inliers, size_t *n_inliers)
{
    const builtin_in in = {{x, X, NULL}, {K, NULL}};
    double M[12];
    po_status st;
    if (!R || !X0)
        return PO_EINVAL;
    if (x && X && K && n < 4 && poi_count_ok(n))
        return PO_ETOOFEW; /* the sample of 3 and one observation to check it */
    st = builtin_ransac(&builtin_r, n, &in, opt, M, inliers, n_inliers);
    if (st == PO_OK) {
        memcpy(R, M, sizeof(double) * 9);
        memcpy(X0, M + 9, sizeof(double) * 3);
    }
    return st;
}
