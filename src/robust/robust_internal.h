/* Private interface between the robust engine (robust.c) and its built-in models. */
#ifndef PORIENT_ROBUST_INTERNAL_H
#define PORIENT_ROBUST_INTERNAL_H

#include <stdint.h>

#include "porient/robust.h"

/* xoshiro256** state, seeded by splitmix64 */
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
