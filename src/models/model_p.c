/*
 * The built-in model of the robust engine: P by the DLT from 6 points (EN §4.2, DE §3.2): the minimal solver, the sample checks,
 * the reprojection residuals and the refit by the weighted DLT.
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

/* ---- P by the DLT from 6 points (EN §4.2, DE §3.2) ---- */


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
    if (poi_repeated_point(d->uv, 2, 0, 6, idx, d->t2))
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
    if (k < 6 || !poi_subset_cond(d->uv, 2, 0, k, idx, &ps.c2) ||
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
        poi_euclid2(d->x + 3 * i, d->uv + 2 * i);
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
    poi_aside_compact(a, k, 2, d->uv);
    d->n = k;
    d->x = xk;
    d->X = Xk;
}

/* the entry of the model in the table of robust_models.c */
const builtin poi_builtin_p = {
    .model = &p_model, .arrays = 2, .cols = {3, 4, 0}, .calib = 0, .out = 12,
    .prepare = NULL, .setup = p_setup, .keep = p_keep, .degensac = 0, .start = NULL,
};
