/*
 * The built-in model of the robust engine: E from 5 points (EN §5.2, DE §4): the minimal solver, the Sampson residuals of the
 * F = K1⁻ᵀ E K2⁻¹ it implies, and the refit of R, T by Levenberg–Marquardt.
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

/* ---- E from 5 points (EN §5.2, DE §4) ---- */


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
    return poi_repeated_point(d->uv, 4, 0, 5, idx, d->t2) ||
           poi_repeated_point(d->uv, 4, 2, 5, idx, d->t2);
}

static double e_residual(void *user, const double *EF, size_t i)
{
    return poi_sampson2(EF + 9, ((const edata *)user)->uv + 4 * i);
}

/* weighted Σ w d² of the Sampson distances in pixels of E over the subset */
static double e_cost(const edata *d, size_t k, const size_t *idx, const double *w,
                     const double E[9])
{
    double F[9], c = 0.0;
    size_t j;
    e_to_f(d, E, F);
    for (j = 0; j < k; j++)
        c += (w ? w[j] : 1.0) * poi_sampson2(F, d->uv + 4 * idx[j]);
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
    .max_tries = 6, .max_iter = 8, .rel_tol = 1e-10, .damp_add = POI_LM_DAMP_FLAT,
    .damp_zero = POI_LM_DAMP_FLAT,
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
                double g, e2 = poi_sampson2(F, q);
                double x1[3] = {q[0], q[1], 1}, x2[3] = {q[2], q[3], 1}, Fx[3];
                poi_matmul(3, 3, 1, F, x2, Fx);
                g = poi_dot3(x1, Fx);
                r = (g >= 0 ? 1.0 : -1.0) * sqrt(e2);
                for (l = 0; l < 5; l++) {
                    double e2p = poi_sampson2(Fp[l], q), gp;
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
        poi_euclid2(x1 + 3 * i, u);
        poi_euclid2(x2 + 3 * i, u + 2);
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
    poi_aside_compact(a, k, 4, d->uv);
    poi_aside_compact(a, k, 6, d->nn);
    d->n = k;
}

/* the model (E, F) of a refinement's start E */
static void e_start(const void *user, const double *E, double *EF)
{
    e_to_f((const edata *)user, E, EF + 9);
}

/* the entry of the model in the table of robust_models.c */
const builtin poi_builtin_e = {
    .model = &e_model, .arrays = 2, .cols = {3, 3, 0}, .calib = 2, .out = 9,
    .prepare = e_prepare, .setup = e_setup, .keep = e_keep, .degensac = 0, .start = e_start,
};
