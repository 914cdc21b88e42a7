/*
 * The robust engine's options (defaults, the size rule of ABI growth), the check of a
 * caller's model and the workspace sizes (robust.h).
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "internal.h"
#include "robust_internal.h"
#include "porient/robust.h"

/* ---- options ---- */

void po_robust_options_init(po_robust_options *opt)
{
    if (!opt)
        return;
    memset(opt, 0, sizeof *opt);
    opt->size = sizeof *opt;
    opt->threshold = 1.0;
    opt->confidence = 0.999;
    opt->max_iterations = 0; /* automatic, sized by the confidence (auto_cap) */
    opt->seed = 0x5eedUL;
    opt->scoring = PO_SCORE_MSAC;
    opt->local_optimization = 1;
    opt->mestimator = PO_MEST_TUKEY;
    opt->mestimator_scale = 0.0;
    opt->degeneracy = 1;
    opt->sprt = 1;
}

/* Defaults overwritten by the fields the caller's size covers (ABI growth, robust.h). */
po_status poi_robust_resolve(const po_robust_options *in, po_robust_options *o)
{
    po_robust_options_init(o);
    if (in) {
        size_t s = in->size < sizeof *o ? in->size : sizeof *o;
        if (in->size < sizeof(size_t))
            return PO_EINVAL;
        memcpy(o, in, s);
        o->size = sizeof *o;
    }
    if (!(o->threshold > 0.0) || !isfinite(o->threshold) || !(o->confidence > 0.0) ||
        !(o->confidence < 1.0) || o->scoring < PO_SCORE_MSAC ||
        o->scoring > PO_SCORE_LMEDS || o->mestimator < PO_MEST_NONE ||
        o->mestimator > PO_MEST_TUKEY || !(o->mestimator_scale >= 0.0) ||
        !isfinite(o->mestimator_scale))
        return PO_EINVAL;
    return PO_OK;
}


int poi_model_valid(const po_robust_model *m)
{
    return m && m->size >= MODEL_SIZE_0 && m->sample_size >= 1 &&
           m->sample_size <= MAX_SAMPLE && m->model_dim >= 1 && m->model_dim <= MAX_DIM &&
           m->max_models >= 1 && m->max_models <= MAX_MODELS && m->minimal && m->residual &&
           (m->min_refit == 0 || m->min_refit >= m->sample_size);
}

size_t poi_round_up(size_t b)
{
    return (b + ALIGN - 1) / ALIGN * ALIGN;
}

/* workspace of the engine: doubles first (w, res, models, best, tmp, lo, prev), then the index arrays (perm,
 * inl, idx and PROSAC's quality order), then the best model's inlier flags; 0 when n is
 * so large that the byte count would not fit in size_t (dim ≤ MAX_DIM, max_models ≤
 * MAX_MODELS bound the fixed part) */
size_t poi_engine_workspace(size_t dim, size_t max_models, size_t n)
{
    const size_t per = 2 * sizeof(double) + 4 * sizeof(size_t) + 1;
    const size_t fixed = sizeof(double) * (max_models + 5) * dim + 4 * ALIGN;
    if (n > (SIZE_MAX - fixed) / per)
        return 0;
    return poi_round_up(sizeof(double) * (2 * n + (max_models + 5) * dim)) +
           poi_round_up(sizeof(size_t) * 4 * n) + poi_round_up(n) + ALIGN;
}

/* the caller's model with the fields beyond its size NULL (ABI growth, robust.h): the
 * engine reads the copy only */
void poi_model_read(const po_robust_model *in, po_robust_model *out)
{
    memset(out, 0, sizeof *out);
    memcpy(out, in, in->size >= sizeof *out ? sizeof *out : MODEL_SIZE_0);
}

/* po_robust_workspace_size for a caller's model (0 if invalid); its NULL case, the
 * built-in models, is answered in robust_models.c: the engine does not know its models */
size_t poi_model_workspace(const po_robust_model *model, size_t n)
{
    if (!poi_model_valid(model))
        return 0;
    return poi_engine_workspace(model->model_dim, model->max_models, n);
}
