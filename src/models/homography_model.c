/*
 * The homography as a built-in model of the robust engine (robust.h, po_ransac_homography):
 * the four-point form of po_homography on samples, the transfer error into image
 * 2 as residual, the weighted normalised DLT as refit. In a file of its own beside the
 * table of robust_models.c: it needs none of that table's set-aside machinery (a homography
 * of full rank maps no two points onto one, so many-to-one matches cannot all fit it).
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "conditioning.h"
#include "homography_internal.h"
#include "internal.h"
#include "robust_internal.h"
#include "porient/robust.h"

typedef struct hdata {
    size_t n;
    const double *uv; /* n×4: (u1, v1, u2, v2) pixels; NaN for a point at infinity */
    const double *cuv; /* n×4: the same, conditioned over all finite points */
    poi_cond2 c1, c2;
} hdata;

/* the sample's H: the closed four-point form on the conditioned points, samples whose
 * triples are collinear or do not keep their orientation refused (no homography of a
 * plane in front of both cameras maps them: USAC's orientation test) */
static int h_minimal(void *user, const size_t *idx, double *H)
{
    const hdata *d = (const hdata *)user;
    const double *u[4];
    double h[9];
    int k;
    for (k = 0; k < 4; k++) {
        u[k] = d->cuv + 4 * idx[k];
        if (!isfinite(u[k][0]) || !isfinite(u[k][2]))
            return 0;
    }
    if (!poi_homography_4pt(u, 1, h) || !poi_homography_finish(&d->c1, &d->c2, h, H))
        return 0;
    return 1;
}

/* the transfer error² into image 2, ‖x2 − H x1‖² (H&Z 2004, (4.6); OpenCV's reprojection
 * error of findHomography), pixels; NaN (an outlier) for a point at infinity */
static inline double transfer2(const double H[9], const double *p)
{
    double iw = 1.0 / (H[6] * p[0] + H[7] * p[1] + H[8]); /* one division, not two */
    double dx = (H[0] * p[0] + H[1] * p[1] + H[2]) * iw - p[2];
    double dy = (H[3] * p[0] + H[4] * p[1] + H[5]) * iw - p[3];
    double r = dx * dx + dy * dy;
    /* NaN and ∞ to HUGE_VAL by one comparison (NaN compares false): a select, not a
     * branch, so that h_residuals' loop vectorises */
    return r < HUGE_VAL ? r : HUGE_VAL;
}

static double h_residual(void *user, const double *H, size_t i)
{
    const hdata *d = (const hdata *)user;
    return transfer2(H, d->uv + 4 * i);
}

static void h_residuals(void *user, const double *H, size_t i0, size_t cnt, double *r2)
{
    const hdata *d = (const hdata *)user;
    const double *p = d->uv + 4 * i0;
    size_t j;
    for (j = 0; j < cnt; j++)
        r2[j] = transfer2(H, p + 4 * j);
}

/* the weighted normalised DLT (poi_homography_cuv) over the subset, in the conditioning of
 * all points (the subsets are the inliers: spread alike); points at infinity left out by
 * weight 0 would still be rows, so a subset holding one is refused */
static int h_refit(void *user, size_t k, const size_t *idx, const double *w, double *H)
{
    const hdata *d = (const hdata *)user;
    double h[9];
    size_t i;
    for (i = 0; i < k; i++)
        if (!isfinite(d->cuv[4 * idx[i]]) || !isfinite(d->cuv[4 * idx[i] + 2]))
            return PO_EDEGENERATE;
    if (k < 4 || poi_homography_cuv(k, d->cuv, idx, w, h) != PO_OK ||
        !poi_homography_finish(&d->c1, &d->c2, h, H))
        return PO_EDEGENERATE;
    return PO_OK;
}

static const po_robust_model h_model = {
    .size = sizeof(po_robust_model),
    .sample_size = 4,
    .model_dim = 9,
    .max_models = 1,
    .min_refit = 4,
    .minimal = h_minimal,
    .residual = h_residual,
    .refit = h_refit,
    .degenerate = NULL,
    .improve = NULL,
    .residuals = h_residuals,
};

/* the engine's arrays, then 8n doubles (uv, cuv); ≤ po_robust_workspace_size(NULL, n),
 * the bytes robust.h promises for every built-in model (checked by test_robust) */
static size_t h_workspace(size_t n)
{
    size_t engine = poi_engine_workspace(9, 1, n);
    if (engine == 0 || n > (SIZE_MAX - engine - 16) / (8 * sizeof(double)))
        return 0;
    return engine + 8 * sizeof(double) * n + 16;
}

/* uv and cuv from the homogeneous points; PO_EDEGENERATE when an image's finite points
 * have no spread */
static po_status h_setup(hdata *d, size_t n, const double *x1, const double *x2, double *uv,
                         double *cuv)
{
    size_t i;
    po_status st;
    for (i = 0; i < n; i++) {
        const double *p = x1 + 3 * i, *q = x2 + 3 * i;
        double *u = uv + 4 * i;
        if (poi_cond_at_infinity(p, 3) || poi_cond_at_infinity(q, 3)) {
            u[0] = u[1] = u[2] = u[3] = (double)NAN;
            continue;
        }
        u[0] = p[0] / p[2];
        u[1] = p[1] / p[2];
        u[2] = q[0] / q[2];
        u[3] = q[1] / q[2];
    }
    if ((st = poi_cond2_euclid(n, uv, 4, NULL, POI_COND_SKIP_INF, &d->c1)) != PO_OK ||
        (st = poi_cond2_euclid(n, uv + 2, 4, NULL, POI_COND_SKIP_INF, &d->c2)) != PO_OK)
        return PO_EDEGENERATE;
    for (i = 0; i < n; i++) {
        poi_cond2_apply_euclid(&d->c1, uv + 4 * i, cuv + 4 * i);
        poi_cond2_apply_euclid(&d->c2, uv + 4 * i + 2, cuv + 4 * i + 2);
    }
    d->n = n;
    d->uv = uv;
    d->cuv = cuv;
    return PO_OK;
}

po_status po_ransac_homography(size_t n, const double *x1, const double *x2,
                               const po_robust_options *opt, double H[9],
                               unsigned char *inliers, size_t *n_inliers)
{
    po_robust_options o;
    hdata d;
    void *ws, *mem;
    double *uv, model[9];
    po_status st;
    if (!x1 || !x2 || !H || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < 4)
        return PO_ETOOFEW;
    if (!poi_finite(x1, 3 * n) || !poi_finite(x2, 3 * n))
        return PO_ENONFINITE;
    if ((st = poi_robust_resolve(opt, &o)) != PO_OK)
        return st;
    if (o.quality && !poi_finite(o.quality, n))
        return PO_ENONFINITE;
    if ((st = poi_workspace_get(&o, h_workspace(n), &ws, &mem)) != PO_OK)
        return st;
    uv = (double *)poi_ws_after_engine(ws, 9, 1, n);
    st = h_setup(&d, n, x1, x2, uv, uv + 4 * n);
    if (st == PO_OK)
        st = poi_ransac_run(&h_model, &d, n, &o, ws, model, inliers, n_inliers);
    if (st == PO_OK)
        memcpy(H, model, sizeof model);
    poi_free(mem);
    return st;
}
