/*
 * The built-in model of the robust engine for the spatial resection with known K
 * (resection.h): P3P (Lambda Twist) on 3-point samples, the reprojection error in pixels as
 * residual, the refit of R, X0 by the resection's Levenberg–Marquardt on the inliers.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "internal.h"
#include "la/lm.h"
#include "linalg.h"
#include "models_internal.h"
#include "one_image_internal.h"
#include "resection_internal.h"
#include "robust_internal.h"
#include "porient/robust.h"
#include "porient/geometry.h"
#include "porient/one_image.h"
#include "porient/resection.h"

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
    return poi_repeated_point(d->uv, 2, 0, 3, idx, d->t2);
}

/* reprojection error² in pixels of the point X (Euclidean) at the pixel u; a point behind
 * the camera is an outlier (HUGE_VAL). One division, not two, and selects instead of
 * branches (NaN compares false), so that r_residuals' loop has none */
static inline double reprojection2(const double *M, const double K[9], const double *X,
                                   const double *u)
{
    const double a = X[0] - M[9], b = X[1] - M[10], c = X[2] - M[11];
    const double z = M[6] * a + M[7] * b + M[8] * c, iz = 1.0 / z;
    const double xn = (M[0] * a + M[1] * b + M[2] * c) * iz;
    const double yn = (M[3] * a + M[4] * b + M[5] * c) * iz;
    const double du = K[0] * xn + K[1] * yn + K[2] - u[0];
    const double dv = K[4] * yn + K[5] - u[1];
    const double r = du * du + dv * dv;
    return z > 0.0 && r < HUGE_VAL ? r : HUGE_VAL;
}

static double r_residual(void *user, const double *M, size_t i)
{
    const rdata *d = (const rdata *)user;
    return reprojection2(M, d->K, d->Xe + 3 * i, d->uv + 2 * i);
}

/* the scoring passes' batch: one call per chunk, not one per point (the engine's scoring
 * of every P3P solution on all points is most of RANSAC's time) */
static void r_residuals(void *user, const double *M, size_t i0, size_t cnt, double *r2)
{
    const rdata *d = (const rdata *)user;
    const double *X = d->Xe + 3 * i0, *u = d->uv + 2 * i0;
    size_t j;
    for (j = 0; j < cnt; j++)
        r2[j] = reprojection2(M, d->K, X + 3 * j, u + 2 * j);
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
        poi_euclid2(in->a[0] + 3 * i, d->uv + 2 * i);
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
    .residuals = r_residuals,
    .refit = r_refit,
    .degenerate = r_degenerate,
};

static void r_keep(void *user, const aside *a, size_t k, double *scratch)
{
    rdata *d = (rdata *)user;
    (void)scratch;
    poi_aside_compact(a, k, 2, d->uv);
    poi_aside_compact(a, k, 3, d->Xe);
    d->n = k;
}

/* the entry of the model in the table of robust_models.c */
const builtin poi_builtin_r = {
    .model = &r_model, .arrays = 2, .cols = {3, 4, 0}, .calib = 1, .out = 12,
    .prepare = r_prepare, .setup = r_setup, .keep = r_keep, .degensac = 0, .start = NULL,
};
