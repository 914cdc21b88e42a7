/*
 * The built-in model of the robust engine: the trifocal tensor from 7 point triplets (EN §6.2): the linear minimal solver, the
 * sample checks, the transfer residuals and the refit.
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

/* ---- the trifocal tensor from 7 point triplets (EN §6.2) ---- */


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
            poi_euclid2(x[v] + 3 * t_obs(d, idx[k]), u + 2 * k);
        if (poi_repeated_point(u, 2, 0, 7, id, d->t2))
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
        poi_euclid2(d->x3 + 3 * i, d->uv3 + 2 * i);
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

/* the entry of the model in the table of robust_models.c */
const builtin poi_builtin_t = {
    .model = &t_model, .arrays = 3, .cols = {3, 3, 3}, .calib = 0, .out = 27,
    .prepare = NULL, .setup = t_setup, .keep = t_keep, .degensac = 0, .start = NULL,
};
