/*
 * M-estimation in the robust engine (Rousseeuw & Leroy): the cost Σ ρ(r_i) and IRLS over
 * all observations (po_robust_refine, the engine's final M-estimate).
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "internal.h"
#include "robust_internal.h"
#include "porient/robust.h"

/* Σ ρ(r_i) of the model and, in the same pass, its IRLS weights of nonzero value into
 * idx/w (*k of them) */
static double m_cost_weights(const po_robust_model *m, void *user, size_t n, int est,
                             double c, const double *model, size_t *idx, double *w, size_t *k)
{
    double s = 0.0, r[CHUNK];
    size_t i0, i, j = 0;
    for (i0 = 0; i0 < n; i0 += CHUNK) {
        size_t cnt = n - i0 < CHUNK ? n - i0 : CHUNK;
        poi_model_residuals(m, user, model, i0, cnt, r);
        for (i = 0; i < cnt; i++) {
            double r2 = r[i], wi;
            if (!isfinite(r2)) {
                s += poi_m_rho(est, 1e300, c);
                continue;
            }
            s += poi_m_rho(est, r2, c);
            wi = poi_m_weight(est, r2, c);
            if (wi > 0.0) {
                idx[j] = i0 + i;
                w[j++] = wi;
            }
        }
    }
    *k = j;
    return s;
}

po_status poi_irls(const po_robust_model *model, void *user, size_t n, int est, double c,
                   int iterations, size_t *idx, double *w, double *model_inout)
{
    po_robust_model m;
    poi_model_read(model, &m);
    return poi_irls_read(&m, user, n, est, c, iterations, idx, w, model_inout);
}

/* IRLS over all n observations; idx (n) and w (n) are scratch. See po_robust_refine. The
 * residuals of each model give both its cost and the weights of the next step. m is
 * read (poi_model_read). */
po_status poi_irls_read(const po_robust_model *m, void *user, size_t n, int est, double c,
                        int iterations, size_t *idx, double *w, double *model)
{
    double tmp[MAX_DIM], cost;
    size_t min_refit = m->min_refit ? m->min_refit : m->sample_size, k;
    int it;
    cost = m_cost_weights(m, user, n, est, c, model, idx, w, &k);
    for (it = 0; it < iterations; it++) {
        double cnew;
        if (k < min_refit)
            return it == 0 ? PO_ETOOFEW : PO_OK;
        memcpy(tmp, model, sizeof(double) * m->model_dim);
        if (m->refit(user, k, idx, w, tmp) != PO_OK)
            return it == 0 ? PO_EDEGENERATE : PO_OK;
        cnew = m_cost_weights(m, user, n, est, c, tmp, idx, w, &k);
        if (!(cnew < cost))
            break; /* the weighted algebraic refit did not lower ρ: keep the better model */
        memcpy(model, tmp, sizeof(double) * m->model_dim);
        if (cnew > cost * (1.0 - 1e-10)) /* converged */
            break;
        cost = cnew;
    }
    return PO_OK;
}
