/*
 * The skeleton of the built-in models of the robust engine (robust.h): the workspace, the
 * set-aside of many-to-one matches, the marks over all observations, and the eight
 * po_ransac_* / po_refine_* entry points over one table entry per model. The models: P by the
 * DLT from 6 points (model_p.c), F from 7 points with DEGENSAC (model_f.c), E from 5 points
 * (model_e.c), the trifocal tensor from 7 point triplets (model_t.c).
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "internal.h"
#include "models_internal.h"
#include "robust_internal.h"
#include "porient/robust.h"
#include "porient/resection.h"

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
void poi_aside_compact(const aside *a, size_t k, size_t w, double *v)
{
    size_t j;
    for (j = 0; j < k; j++)
        if (a->keep[j] != j)
            memmove(v + w * j, v + w * a->keep[j], sizeof(double) * w);
}

/* the marks, count and statistics (n_inliers, rms, score of po_robust_info) of the final
 * model over all n observations, after a run on the kept ones: residual ≤ t², as the
 * engine's */
void poi_marks_all(const po_robust_model *m, void *d, size_t n, double t2,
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





/* the many-to-one observations of the run set aside (aside): the kept ones moved to the
 * front of the model's data and qualities; their count (r->n: none set aside) */
size_t poi_set_aside(builtin_run *r, aside *a)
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
    size_t n = r->n, nk = r->o.degeneracy ? poi_set_aside(r, &a) : n;
    po_status st = poi_ransac_run(r->b->model, r->d, nk, &r->o, r->ws, model,
                                  nk < n ? NULL : inliers, nk < n ? NULL : n_inliers);
    if (st == PO_OK && nk < n) { /* the marks over all observations */
        r->b->setup(r->d, r->in, n, r->scratch, &r->o);
        poi_marks_all(r->b->model, r->d, n, r->o.threshold * r->o.threshold, model, inliers,
                  n_inliers, r->o.info);
    }
    return st;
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
    st = b->degensac ? poi_f_run(&r, model, inliers, n_inliers)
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
    return builtin_ransac(&poi_builtin_f, n, &in, opt, F, inliers, n_inliers);
}

po_status po_ransac_essential(size_t n, const double *x1, const double *x2, const double K1[9],
                              const double K2[9], const po_robust_options *opt, double E[9],
                              unsigned char *inliers, size_t *n_inliers)
{
    const builtin_in in = {{x1, x2, NULL}, {K1, K2}};
    return builtin_ransac(&poi_builtin_e, n, &in, opt, E, inliers, n_inliers);
}

po_status po_ransac_dlt(size_t n, const double *x, const double *X,
                        const po_robust_options *opt, double P[12], unsigned char *inliers,
                        size_t *n_inliers)
{
    const builtin_in in = {{x, X, NULL}, {NULL, NULL}};
    return builtin_ransac(&poi_builtin_p, n, &in, opt, P, inliers, n_inliers);
}

po_status po_ransac_trifocal(size_t n, const double *x1, const double *x2, const double *x3,
                             const po_robust_options *opt, double T[27],
                             unsigned char *inliers, size_t *n_inliers)
{
    const builtin_in in = {{x1, x2, x3}, {NULL, NULL}};
    return builtin_ransac(&poi_builtin_t, n, &in, opt, T, inliers, n_inliers);
}

po_status po_refine_fundamental(size_t n, const double *x1, const double *x2, int mestimator,
                                double c, int iterations, double F[9])
{
    const builtin_in in = {{x1, x2, NULL}, {NULL, NULL}};
    return builtin_refine(&poi_builtin_f, n, &in, mestimator, c, iterations, F);
}

po_status po_refine_essential(size_t n, const double *x1, const double *x2, const double K1[9],
                              const double K2[9], int mestimator, double c, int iterations,
                              double E[9])
{
    const builtin_in in = {{x1, x2, NULL}, {K1, K2}};
    return builtin_refine(&poi_builtin_e, n, &in, mestimator, c, iterations, E);
}

po_status po_refine_dlt(size_t n, const double *x, const double *X, int mestimator, double c,
                        int iterations, double P[12])
{
    const builtin_in in = {{x, X, NULL}, {NULL, NULL}};
    return builtin_refine(&poi_builtin_p, n, &in, mestimator, c, iterations, P);
}

po_status po_refine_trifocal(size_t n, const double *x1, const double *x2, const double *x3,
                             int mestimator, double c, int iterations, double T[27])
{
    const builtin_in in = {{x1, x2, x3}, {NULL, NULL}};
    return builtin_refine(&poi_builtin_t, n, &in, mestimator, c, iterations, T);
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
    st = builtin_ransac(&poi_builtin_r, n, &in, opt, M, inliers, n_inliers);
    if (st == PO_OK) {
        memcpy(R, M, sizeof(double) * 9);
        memcpy(X0, M + 9, sizeof(double) * 3);
    }
    return st;
}
