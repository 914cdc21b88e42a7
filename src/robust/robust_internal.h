/* Private interface between the robust engine (robust.c) and its built-in models. */
#ifndef PORIENT_ROBUST_INTERNAL_H
#define PORIENT_ROBUST_INTERNAL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "porient/robust.h"

/* xoshiro256** state, seeded by splitmix64 */
/* the engine's limits (robust.h: sample_size, model_dim, max_models of a model) */
#define MAX_SAMPLE 64
#define MAX_DIM 256
#define MAX_MODELS 64
#define ALIGN 16 /* the workspace's arrays start on this many bytes */
#define CHUNK 64 /* residuals computed per batch in the scoring passes */
/* the size of a po_robust_model compiled against the header before the residuals hook */
#define MODEL_SIZE_0 offsetof(po_robust_model, residuals)

typedef struct poi_rng {
    uint64_t s[4];
} poi_rng;

void poi_rng_seed(poi_rng *r, unsigned long seed);
/* uniform integer in [0, n), n ≥ 1 */
size_t poi_rng_below(poi_rng *r, size_t n);

/* defaults overwritten by the caller's fields (its size decides how many); PO_EINVAL for
 * bad values */
po_status poi_robust_resolve(const po_robust_options *in, po_robust_options *out);

/* bytes the engine needs for a model of dim doubles, max_models solutions, n observations */
size_t poi_engine_workspace(size_t dim, size_t max_models, size_t n);
/* bytes the engine needs for a caller's model over n observations, 0 for an invalid model
 * (po_robust_workspace_size with model ≠ NULL) */
size_t poi_model_workspace(const po_robust_model *model, size_t n);

/* IRLS over all n observations with the scratch idx (n) and w (n); model in/out */
/* options.c: a caller's model is usable by the engine; its copy with the fields beyond its
 * size NULL (ABI growth, robust.h), which the engine reads only; b rounded up to ALIGN */
int poi_model_valid(const po_robust_model *m);
void poi_model_read(const po_robust_model *in, po_robust_model *out);
size_t poi_round_up(size_t b);

/* mestimator.c: the M-estimators (Rousseeuw & Leroy): ρ(r) and the IRLS weight ψ(r)/r,
 * r ≥ 0, of r2 = r², scale c */
static inline double poi_m_rho(int est, double r2, double c)
{
    double c2 = c * c, u2 = r2 / c2;
    switch (est) {
    case PO_MEST_HUBER:
        return u2 <= 1.0 ? 0.5 * r2 : c * sqrt(r2) - 0.5 * c2;
    case PO_MEST_CAUCHY:
        return 0.5 * c2 * log1p(u2);
    case PO_MEST_TUKEY:
        if (u2 >= 1.0)
            return c2 / 6.0;
        return c2 / 6.0 * (1.0 - (1.0 - u2) * (1.0 - u2) * (1.0 - u2));
    default:
        return 0.5 * r2;
    }
}

static inline double poi_m_weight(int est, double r2, double c)
{
    double u2 = r2 / (c * c);
    switch (est) {
    case PO_MEST_HUBER:
        return u2 <= 1.0 ? 1.0 : 1.0 / sqrt(u2);
    case PO_MEST_CAUCHY:
        return 1.0 / (1.0 + u2);
    case PO_MEST_TUKEY:
        return u2 >= 1.0 ? 0.0 : (1.0 - u2) * (1.0 - u2);
    default:
        return 1.0;
    }
}

/* the residuals of observations i0..i0+cnt−1 (cnt ≤ CHUNK) under the model into r2: by
 * the model's residuals hook if it has one (one call, not one per observation) */
static inline void poi_model_residuals(const po_robust_model *m, void *user,
                                       const double *model, size_t i0, size_t cnt, double *r2)
{
    size_t j;
    if (m->residuals) {
        m->residuals(user, model, i0, cnt, r2);
        return;
    }
    for (j = 0; j < cnt; j++)
        r2[j] = m->residual(user, model, i0 + j);
}

/* IRLS over all n observations of a model read by poi_model_read (poi_irls reads it) */
po_status poi_irls_read(const po_robust_model *m, void *user, size_t n, int est, double c,
                        int iterations, size_t *idx, double *w, double *model);
po_status poi_irls(const po_robust_model *m, void *user, size_t n, int est, double c,
                   int iterations, size_t *idx, double *w, double *model);

/* the k-th smallest of a[0..n−1], k < n (a is reordered; no NaN) */
double poi_kth_smallest(double *a, size_t n, size_t k);

/* the workspace of a run: the caller's (PO_EWORKSPACE if smaller than need) or allocated
 * (*mem, to be poi_free'd; PO_ENOMEM, PO_EUNSUPPORTED without malloc) */
po_status poi_workspace_get(const po_robust_options *o, size_t need, void **ws, void **mem);
/* the first byte after the engine's arrays in ws (aligned for double), for model scratch */
void *poi_ws_after_engine(void *ws, size_t dim, size_t max_models, size_t n);

/* the engine over a valid model with resolved options o and a workspace of at least
 * poi_engine_workspace bytes (the engine's arrays come first) */
po_status poi_ransac_run(const po_robust_model *model, void *user, size_t n,
                         const po_robust_options *o, void *ws, double *model_out,
                         unsigned char *inliers, size_t *n_inliers);

#endif
