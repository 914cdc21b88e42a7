/*
 * The robust engine (src/robust/): RANSAC / MSAC / LMedS with PROSAC, SPRT, LO and the
 * M-estimators, on a toy plug-in model (a 2D line); the batch-residual hook and the old
 * struct size of po_robust_model.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "../models/models_fixtures.h"

typedef struct line_data {
    const double *p; /* n×2 points */
    int calls;       /* minimal-solver calls */
} line_data;

static int line_minimal(void *user, const size_t *idx, double *models)
{
    line_data *d = (line_data *)user;
    const double *a = d->p + 2 * idx[0], *b = d->p + 2 * idx[1];
    double l0 = a[1] - b[1], l1 = b[0] - a[0], s = hypot(l0, l1);
    d->calls++;
    if (!(s > 0.0))
        return 0;
    models[0] = l0 / s;
    models[1] = l1 / s;
    models[2] = (a[0] * b[1] - a[1] * b[0]) / s;
    return 1;
}

static double line_residual(void *user, const double *l, size_t i)
{
    const double *p = ((line_data *)user)->p + 2 * i;
    double r = l[0] * p[0] + l[1] * p[1] + l[2];
    return r * r;
}

/* weighted total least squares: normal = eigenvector of the smallest eigenvalue of the
 * weighted scatter about the weighted centroid */
static int line_refit(void *user, size_t k, const size_t *idx, const double *w, double *l)
{
    const double *p = ((line_data *)user)->p;
    double sw = 0, cx = 0, cy = 0, sxx = 0, sxy = 0, syy = 0, th, s;
    size_t j;
    for (j = 0; j < k; j++) {
        double wj = w ? w[j] : 1.0;
        sw += wj;
        cx += wj * p[2 * idx[j]];
        cy += wj * p[2 * idx[j] + 1];
    }
    if (!(sw > 0))
        return 1;
    cx /= sw;
    cy /= sw;
    for (j = 0; j < k; j++) {
        double wj = w ? w[j] : 1.0, dx = p[2 * idx[j]] - cx, dy = p[2 * idx[j] + 1] - cy;
        sxx += wj * dx * dx;
        sxy += wj * dx * dy;
        syy += wj * dy * dy;
    }
    /* direction angle θ of the largest eigenvector; the normal is perpendicular */
    th = 0.5 * atan2(2 * sxy, sxx - syy);
    s = -sin(th) * l[0] + cos(th) * l[1] < 0 ? -1.0 : 1.0; /* keep the sign of the start */
    l[0] = -s * sin(th);
    l[1] = s * cos(th);
    l[2] = -(l[0] * cx + l[1] * cy);
    return 0;
}

static int line_degenerate(void *user, const size_t *idx)
{
    const double *p = ((line_data *)user)->p;
    return p[2 * idx[0]] == p[2 * idx[1]] && p[2 * idx[0] + 1] == p[2 * idx[1] + 1];
}

static void line_model(po_robust_model *m)
{
    memset(m, 0, sizeof *m);
    m->size = sizeof *m;
    m->sample_size = 2;
    m->model_dim = 3;
    m->max_models = 1;
    m->min_refit = 2;
    m->minimal = line_minimal;
    m->residual = line_residual;
    m->refit = line_refit;
    m->degenerate = line_degenerate;
}

/* n points, the first n_in on y = 0.5 x + 3 (noise σ across the line), the rest uniform in
 * the box [−100, 100]² */
static void line_scene(tu_rng *r, size_t n, size_t n_in, double sigma, double *p)
{
    const double l[3] = {0.5 / sqrt(1.25), -1 / sqrt(1.25), 3 / sqrt(1.25)};
    size_t i;
    for (i = 0; i < n; i++) {
        if (i < n_in) {
            double t = tu_uniform(r, -100, 100), e = sigma * tu_gauss(r);
            p[2 * i] = t + e * l[0];
            p[2 * i + 1] = 0.5 * t + 3 + e * l[1];
        } else {
            p[2 * i] = tu_uniform(r, -100, 100);
            p[2 * i + 1] = tu_uniform(r, -100, 100);
        }
    }
}

static void line_outlier_levels(void **state)
{
    static const double outl[] = {0.0, 0.3, 0.6, 0.8};
    const double ltrue[3] = {0.5 / sqrt(1.25), -1 / sqrt(1.25), 3 / sqrt(1.25)};
    size_t k, n = 500;
    (void)state;
    for (k = 0; k < 4; k++) {
        double p[1000], l[3], lall[3], r2[500];
        unsigned char mask[500];
        size_t n_in = (size_t)((1.0 - outl[k]) * (double)n + 0.5), cnt, i, idx[500];
        line_data d = {p, 0};
        po_robust_model m;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        tu_seed(&r, 100 + k);
        line_scene(&r, n, n_in, 0.5, p);
        line_model(&m);
        po_robust_options_init(&opt);
        info.size = sizeof info;
        opt.info = &info;
        assert_int_equal(po_ransac(&m, &d, n, &opt, l, mask, &cnt), PO_OK);
        for (i = 0; i < n; i++)
            r2[i] = line_residual(&d, ltrue, i);
        check_marks(mask, n, n_in, r2, 1.0, 0.93, 0.99);
        assert_int_equal(info.n_inliers, cnt);
        assert_true(info.iterations <= info.cap);
        assert_int_equal(info.cap, 10000); /* automatic: CAP_MIN for samples of 2 */
        assert_int_equal(info.stop_reason, PO_STOP_CONFIDENCE);
        assert_true(info.confidence >= opt.confidence && info.confidence <= 1.0);
        /* as accurate as the least-squares line through the true inliers */
        for (i = 0; i < n_in; i++)
            idx[i] = i;
        memcpy(lall, l, sizeof l);
        line_refit(&d, n_in, idx, NULL, lall);
        if (lall[0] * l[0] + lall[1] * l[1] < 0) {
            lall[0] = -lall[0];
            lall[1] = -lall[1];
            lall[2] = -lall[2];
        }
        assert_near(atan2(l[1], l[0]), atan2(lall[1], lall[0]), 2e-3);
        assert_near(l[2], lall[2], 0.1);
        assert_true(info.rms > 0.3 && info.rms < 0.6);
    }
}

static void line_scorings_and_mestimators(void **state)
{
    static const int scoring[] = {PO_SCORE_MSAC, PO_SCORE_RANSAC, PO_SCORE_LMEDS};
    static const int mest[] = {PO_MEST_NONE, PO_MEST_HUBER, PO_MEST_CAUCHY, PO_MEST_TUKEY};
    const double ltrue[3] = {0.5 / sqrt(1.25), -1 / sqrt(1.25), 3 / sqrt(1.25)};
    double p[800], l[3], r2[400];
    unsigned char mask[400];
    size_t n = 400, n_in = 280, i, s, j;
    line_data d = {p, 0};
    po_robust_model m;
    tu_rng r;
    (void)state;
    tu_seed(&r, 7);
    line_scene(&r, n, n_in, 0.5, p);
    line_model(&m);
    for (i = 0; i < n; i++)
        r2[i] = line_residual(&d, ltrue, i);
    for (s = 0; s < 3; s++)
        for (j = 0; j < 4; j++) {
            po_robust_options opt;
            size_t cnt;
            po_robust_options_init(&opt);
            opt.scoring = scoring[s];
            opt.mestimator = mest[j];
            opt.local_optimization = (int)(j % 2);
            assert_int_equal(po_ransac(&m, &d, n, &opt, l, mask, &cnt), PO_OK);
            check_marks(mask, n, n_in, r2, 1.0, 0.93, 0.99);
            assert_near(fabs(l[0] * ltrue[0] + l[1] * ltrue[1]), 1.0, 1e-5);
        }
}

static void line_prosac_and_reproducible(void **state)
{
    double p[1200], q[600], l1[3], l2[3], l3[3];
    unsigned char m1[600], m2[600];
    size_t n = 600, n_in = 180, i, c1, c2;
    line_data d = {p, 0};
    po_robust_model m;
    po_robust_options opt;
    po_robust_info i1, i2;
    tu_rng r;
    (void)state;
    tu_seed(&r, 11);
    line_scene(&r, n, n_in, 0.5, p);
    /* quality: higher for the true inliers, with overlap */
    for (i = 0; i < n; i++)
        q[i] = (i < n_in ? 1.0 : 0.0) + tu_uniform(&r, 0, 1.5);
    line_model(&m);
    po_robust_options_init(&opt);
    i1.size = i2.size = sizeof i1;
    opt.info = &i1;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l1, m1, &c1), PO_OK);
    opt.info = &i2;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l2, m2, &c2), PO_OK);
    /* same seed: bit-identical */
    assert_memory_equal(l1, l2, sizeof l1);
    assert_memory_equal(m1, m2, n);
    assert_int_equal(i1.iterations, i2.iterations);
    /* PROSAC: the same line, found after fewer samples (its own stopping rule: the best
     * matches are mostly inliers) */
    opt.quality = q;
    opt.info = &i2;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l3, m2, &c2), PO_OK);
    assert_int_equal(i2.stop_reason, PO_STOP_CONFIDENCE);
    assert_true(i2.iterations < i1.iterations);
    assert_near(fabs(l3[0] * l1[0] + l3[1] * l1[1]), 1.0, 1e-6);
    /* another seed: a valid result too */
    opt.quality = NULL;
    opt.seed = 12345;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l3, m2, &c2), PO_OK);
    assert_near(fabs(l3[0] * l1[0] + l3[1] * l1[1]), 1.0, 1e-6);
}

static int cancel_after(void *u, size_t it, size_t bound, size_t inl)
{
    (void)bound;
    (void)inl;
    return it >= *(size_t *)u;
}

static void line_bounds_cancel_workspace(void **state)
{
    double p[400], l[3] = {9, 9, 9}, lref[3];
    unsigned char mask[200];
    size_t n = 200, cnt = 77, stopat = 5, need;
    line_data d = {p, 0};
    po_robust_model m;
    po_robust_options opt;
    po_robust_info info;
    tu_rng r;
    void *ws;
    (void)state;
    tu_seed(&r, 3);
    line_scene(&r, n, 20, 0.5, p); /* 90% outliers: the adaptive bound exceeds the cap */
    line_model(&m);
    po_robust_options_init(&opt);
    info.size = sizeof info;
    opt.info = &info;
    opt.max_iterations = 50;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l, mask, &cnt), PO_OK);
    assert_true(info.iterations <= 50);
    assert_true(d.calls <= 50);
    /* cancellation: status, outputs untouched */
    memcpy(lref, l, sizeof l);
    opt.max_iterations = 1000;
    opt.progress = cancel_after;
    opt.progress_user = &stopat;
    cnt = 77;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l, mask, &cnt), PO_ECANCELLED);
    assert_memory_equal(l, lref, sizeof l);
    assert_int_equal(cnt, 77);
    assert_int_equal(info.stop_reason, PO_STOP_CANCELLED);
    assert_int_equal(info.iterations, 5);
    /* workspace given: same result as allocated; too small: PO_EWORKSPACE */
    opt.progress = NULL;
    need = po_robust_workspace_size(&m, n);
    assert_true(need > 0);
    ws = malloc(need);
    assert_non_null(ws);
    assert_int_equal(po_ransac(&m, &d, n, &opt, lref, NULL, NULL), PO_OK);
    opt.workspace = ws;
    opt.workspace_size = need;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l, NULL, NULL), PO_OK);
    assert_memory_equal(l, lref, sizeof l);
    opt.workspace_size = need - 1;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l, NULL, NULL), PO_EWORKSPACE);
    free(ws);
    assert_true(po_robust_workspace_size(NULL, n) > 0);
}

/*
 * A false consensus (issue 12 §4): a 1D location model (m = 1, model {location, flag}) on
 * 40 points near 0 (the true consensus) and 60 spread over [10, 1000]. Its improve hook
 * replaces the first best by a planted model (flag 1) whose "inliers" are the 60 spread
 * points: 60% support, so the adaptive bound asks for about 8 samples. A sample from them
 * gives a location model that explains only itself: the consensus is never confirmed and
 * the run must not stop on its bound (PO_STOP_UNCONFIRMED at the cap, the confidence it
 * would have claimed still reported). Without the planted model the true one is found,
 * confirmed and ends the run by the bound (PO_STOP_CONFIDENCE well below the cap).
 */
typedef struct loc_data {
    double x[100];
    int plant;
} loc_data;

static int loc_minimal(void *user, const size_t *idx, double *model)
{
    model[0] = ((loc_data *)user)->x[idx[0]];
    model[1] = 0.0;
    return 1;
}

static double loc_residual(void *user, const double *model, size_t i)
{
    double d = ((loc_data *)user)->x[i] - model[0];
    if (model[1] != 0.0)
        return i >= 40 ? 0.0 : 1e6; /* the planted false consensus */
    return d * d;
}

static int loc_improve(void *user, const size_t *idx, double threshold, double *model)
{
    loc_data *d = (loc_data *)user;
    (void)idx;
    (void)threshold;
    if (!d->plant)
        return 0;
    d->plant = 0; /* once */
    model[1] = 1.0;
    return 1;
}

static void false_consensus_unconfirmed(void **state)
{
    loc_data d;
    po_robust_model m;
    po_robust_options opt;
    po_robust_info info;
    double l[2];
    size_t i, cnt;
    tu_rng r;
    (void)state;
    tu_seed(&r, 4242);
    for (i = 0; i < 100; i++)
        d.x[i] = i < 40 ? 0.3 * tu_gauss(&r) : tu_uniform(&r, 10.0, 1000.0);
    memset(&m, 0, sizeof m);
    m.size = sizeof m;
    m.sample_size = 1;
    m.model_dim = 2;
    m.max_models = 1;
    m.minimal = loc_minimal;
    m.residual = loc_residual;
    m.improve = loc_improve;
    po_robust_options_init(&opt);
    info.size = sizeof info;
    opt.info = &info;
    opt.mestimator = PO_MEST_NONE;
    opt.max_iterations = 3000;
    d.plant = 1;
    assert_int_equal(po_ransac(&m, &d, 100, &opt, l, NULL, &cnt), PO_OK);
    assert_true(l[1] != 0.0 && cnt == 60); /* the planted model has the lowest cost */
    assert_int_equal(info.iterations, 3000);
    assert_int_equal(info.stop_reason, PO_STOP_UNCONFIRMED);
    assert_true(info.confidence > opt.confidence); /* what the bound alone would claim */
    /* the true consensus: confirmed, ended by its bound log(0.001) / log(1 − 0.4) ≈ 14
     * (with the SPRT's factor), far below the cap */
    d.plant = 0;
    assert_int_equal(po_ransac(&m, &d, 100, &opt, l, NULL, &cnt), PO_OK);
    assert_true(l[1] == 0.0 && fabs(l[0]) < 0.5 && cnt >= 38);
    assert_int_equal(info.stop_reason, PO_STOP_CONFIDENCE);
    assert_true(info.iterations < 100);
    assert_true(info.confidence >= opt.confidence && info.cap == 3000);
}

static void line_bad_input(void **state)
{
    double p[40], l[3], q[20];
    size_t i;
    line_data d = {p, 0};
    po_robust_model m;
    po_robust_options opt;
    po_robust_info info;
    (void)state;
    for (i = 0; i < 40; i++)
        p[i] = 1.0; /* all duplicates */
    line_model(&m);
    po_robust_options_init(&opt);
    info.size = sizeof info;
    opt.info = &info;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EDEGENERATE);
    assert_int_equal(info.stop_reason, PO_STOP_NO_MODEL);
    assert_int_equal(po_ransac(&m, &d, 1, &opt, l, NULL, NULL), PO_ETOOFEW);
    assert_int_equal(po_ransac(NULL, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    assert_int_equal(po_ransac(&m, &d, 20, &opt, NULL, NULL, NULL), PO_EINVAL);
    m.residual = NULL;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    line_model(&m);
    m.size = 8;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    line_model(&m);
    opt.threshold = -1;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    opt.threshold = NAN;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    po_robust_options_init(&opt);
    opt.confidence = 1.0;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    po_robust_options_init(&opt);
    opt.scoring = 9;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    po_robust_options_init(&opt);
    opt.size = 0;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    /* an old, shorter options struct: the fields beyond its size take the defaults */
    po_robust_options_init(&opt);
    opt.size = offsetof(po_robust_options, max_iterations);
    opt.scoring = 9; /* not covered by size: ignored */
    for (i = 0; i < 20; i++) {
        p[2 * i] = (double)i;
        p[2 * i + 1] = 2.0 * (double)i;
    }
#ifdef PORIENT_NO_MALLOC
    /* without an allocator, a struct too short to carry a workspace is refused */
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EUNSUPPORTED);
    po_robust_options_init(&opt);
#endif
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_OK);
    assert_near(l[0] + 2 * l[1], 0, 1e-12);
    /* NaN data: those observations are outliers, never a crash */
    p[0] = NAN;
    p[7] = INFINITY;
    po_robust_options_init(&opt);
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, &i), PO_OK);
    assert_int_equal(i, 18);
    /* NaN quality */
    for (i = 0; i < 20; i++)
        q[i] = 1;
    q[3] = NAN;
    opt.quality = q;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_ENONFINITE);
    /* NULL options: the defaults */
    assert_int_equal(po_ransac(&m, &d, 20, NULL, l, NULL, NULL), PO_OK);
}

static void line_refine(void **state)
{
    const double ltrue[3] = {0.5 / sqrt(1.25), -1 / sqrt(1.25), 3 / sqrt(1.25)};
    double p[600], l[3], l0[3], ws[1000];
    size_t n = 300, i, j;
    line_data d = {p, 0};
    po_robust_model m;
    tu_rng r;
    (void)state;
    tu_seed(&r, 5);
    line_scene(&r, n, 240, 0.5, p);
    line_model(&m);
    /* a start 2 px off: Tukey with c = 2 px pulls it onto the line despite 20% outliers;
     * plain least squares (NONE) is dragged away by the outliers */
    for (j = 1; j <= 3; j++) {
        memcpy(l, ltrue, sizeof l);
        l[2] += 2.0;
        assert_int_equal(po_robust_refine(&m, &d, n, (int)j, 2.0, 20, NULL, 0, l), PO_OK);
        assert_near(fabs(l[0] * ltrue[0] + l[1] * ltrue[1]), 1.0, j == 1 ? 1e-3 : 1e-5);
        if (j != PO_MEST_HUBER)
            assert_near(l[2], ltrue[2], 0.2);
    }
    memcpy(l0, ltrue, sizeof l0);
    assert_int_equal(po_robust_refine(&m, &d, n, PO_MEST_NONE, 2.0, 1, NULL, 0, l0), PO_OK);
    assert_true(fabs(l0[2] - ltrue[2]) > fabs(l[2] - ltrue[2]));
    /* caller workspace, errors */
    memcpy(l0, ltrue, sizeof l0);
    assert_int_equal(po_robust_refine(&m, &d, n, PO_MEST_TUKEY, 2.0, 20, ws, 100, l0),
                     PO_EWORKSPACE);
    memcpy(l0, ltrue, sizeof l0);
    l0[2] += 2.0;
    assert_int_equal(po_robust_refine(&m, &d, 50, PO_MEST_TUKEY, 2.0, 20, ws, sizeof ws, l0),
                     PO_OK);
    assert_int_equal(po_robust_refine(&m, &d, n, 7, 2.0, 20, NULL, 0, l0), PO_EINVAL);
    assert_int_equal(po_robust_refine(&m, &d, n, PO_MEST_TUKEY, 0.0, 20, NULL, 0, l0),
                     PO_EINVAL);
    assert_int_equal(po_robust_refine(&m, &d, 1, PO_MEST_TUKEY, 1.0, 20, NULL, 0, l0),
                     PO_ETOOFEW);
    l0[0] = NAN;
    assert_int_equal(po_robust_refine(&m, &d, n, PO_MEST_TUKEY, 1.0, 20, NULL, 0, l0),
                     PO_ENONFINITE);
    m.refit = NULL;
    assert_int_equal(po_robust_refine(&m, &d, n, PO_MEST_TUKEY, 1.0, 20, NULL, 0, l),
                     PO_EINVAL);
    for (i = 0; i < 3; i++)
        assert_true(isfinite(l[i]));
}

/* the line model's data with a count of the batch hook's calls (line_data first: the line
 * callbacks take the same user pointer) */
typedef struct batch_data {
    line_data line;
    size_t batch_calls, batch_obs;
} batch_data;

/* line_residual over observations i0..i0+count−1: the same values, one call */
static void line_residuals(void *user, const double *l, size_t i0, size_t count, double *r2)
{
    batch_data *b = (batch_data *)user;
    size_t j;
    assert_true(count >= 1 && count <= 64);
    b->batch_calls++;
    b->batch_obs += count;
    for (j = 0; j < count; j++)
        r2[j] = line_residual(user, l, i0 + j);
}

/* po_robust_model as the header declared it before the residuals hook: what a caller
 * compiled against that header passes */
typedef struct old_model {
    size_t size, sample_size, model_dim, max_models, min_refit;
    int (*minimal)(void *user, const size_t *idx, double *models);
    double (*residual)(void *user, const double *model, size_t i);
    int (*refit)(void *user, size_t k, const size_t *idx, const double *w, double *model);
    int (*degenerate)(void *user, const size_t *idx);
    int (*improve)(void *user, const size_t *idx, double threshold, double *model);
} old_model;

/* one run and one refinement of the line model: model, marks, statistics */
typedef struct line_result {
    po_status st, st_refine;
    double l[3], lr[3];
    unsigned char mask[300];
    size_t cnt;
    po_robust_info info;
} line_result;

static void line_run(const po_robust_model *m, batch_data *b, size_t n, line_result *res)
{
    po_robust_options opt;
    const double start[3] = {0.5 / sqrt(1.25), -1 / sqrt(1.25), 5 / sqrt(1.25)};
    memset(res, 0, sizeof *res);
    po_robust_options_init(&opt);
    opt.seed = 17;
    res->info.size = sizeof res->info;
    opt.info = &res->info;
    res->st = po_ransac(m, b, n, &opt, res->l, res->mask, &res->cnt);
    memcpy(res->lr, start, sizeof start);
    res->st_refine = po_robust_refine(m, b, n, PO_MEST_TUKEY, 2.0, 10, NULL, 0, res->lr);
}

static void assert_same_run(const line_result *a, const line_result *b, size_t n)
{
    assert_int_equal(a->st, PO_OK);
    assert_int_equal(b->st, PO_OK);
    assert_int_equal(a->st_refine, PO_OK);
    assert_int_equal(b->st_refine, PO_OK);
    assert_memory_equal(a->l, b->l, sizeof a->l);
    assert_memory_equal(a->lr, b->lr, sizeof a->lr);
    assert_memory_equal(a->mask, b->mask, n);
    assert_int_equal(a->cnt, b->cnt);
    assert_int_equal(a->info.iterations, b->info.iterations);
    assert_int_equal(a->info.models, b->info.models);
    assert_int_equal(a->info.local_optimizations, b->info.local_optimizations);
    assert_int_equal(a->info.stop_reason, b->info.stop_reason);
    assert_memory_equal(&a->info.rms, &b->info.rms, sizeof a->info.rms);
    assert_memory_equal(&a->info.score, &b->info.score, sizeof a->info.score);
}

/* the same seed gives the same run with the hook as without it (the hook gives the same
 * values), and the engine calls it: for the scoring passes, the refits and IRLS */
static void line_batch_hook(void **state)
{
    double p[600];
    size_t n = 300, calls;
    batch_data b;
    po_robust_model m;
    line_result plain, hooked;
    tu_rng r;
    (void)state;
    tu_seed(&r, 23);
    line_scene(&r, n, 150, 0.5, p);
    memset(&b, 0, sizeof b);
    b.line.p = p;
    line_model(&m);
    line_run(&m, &b, n, &plain);
    assert_int_equal(b.batch_calls, 0);
    m.residuals = line_residuals;
    line_run(&m, &b, n, &hooked);
    assert_same_run(&plain, &hooked, n);
    /* every call but the last of a pass covers 64 observations: the passes over all 300
     * give 4 of 64 and one of 44 */
    assert_true(b.batch_calls >= 5 && b.batch_obs >= n);
    /* po_robust_refine alone uses it too */
    calls = b.batch_calls;
    hooked.lr[2] += 1.0;
    assert_int_equal(po_robust_refine(&m, &b, n, PO_MEST_HUBER, 2.0, 3, NULL, 0, hooked.lr),
                     PO_OK);
    assert_true(b.batch_calls > calls);
    assert_true(po_robust_workspace_size(&m, n) > 0);
}

/* a struct of the old size, which ends at improve: accepted, and nothing beyond it is
 * read (a residuals pointer behind it, as garbage in an old caller's memory, is not
 * called); a size between the two is an old one; a size shorter than the old struct is
 * refused */
static void line_old_model_size(void **state)
{
    double p[600];
    size_t n = 300;
    batch_data b;
    po_robust_model m, cur;
    struct {
        old_model old;
        void (*beyond)(void *user, const double *model, size_t i0, size_t count, double *r2);
    } mem;
    line_result plain, old;
    tu_rng r;
    (void)state;
    tu_seed(&r, 23);
    line_scene(&r, n, 150, 0.5, p);
    memset(&b, 0, sizeof b);
    b.line.p = p;
    line_model(&m);
    line_run(&m, &b, n, &plain);
    memset(&mem, 0, sizeof mem);
    mem.old.size = sizeof mem.old;
    mem.old.sample_size = m.sample_size;
    mem.old.model_dim = m.model_dim;
    mem.old.max_models = m.max_models;
    mem.old.min_refit = m.min_refit;
    mem.old.minimal = m.minimal;
    mem.old.residual = m.residual;
    mem.old.refit = m.refit;
    mem.old.degenerate = m.degenerate;
    mem.beyond = line_residuals;
    assert_int_equal(sizeof mem.old, offsetof(po_robust_model, residuals));
    line_run((const po_robust_model *)(const void *)&mem.old, &b, n, &old);
    assert_same_run(&plain, &old, n);
    assert_int_equal(b.batch_calls, 0);
    assert_int_equal(po_robust_workspace_size((const po_robust_model *)(const void *)&mem.old, n),
                     po_robust_workspace_size(&m, n));
    /* the new struct with an old size: residuals not read */
    cur = m;
    cur.residuals = line_residuals;
    cur.size = offsetof(po_robust_model, residuals) + 1;
    line_run(&cur, &b, n, &old);
    assert_same_run(&plain, &old, n);
    assert_int_equal(b.batch_calls, 0);
    cur.size = offsetof(po_robust_model, residuals) - 1;
    assert_int_equal(po_ransac(&cur, &b, n, NULL, old.l, NULL, NULL), PO_EINVAL);
    assert_int_equal(po_robust_workspace_size(&cur, n), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(line_outlier_levels),
        cmocka_unit_test(line_scorings_and_mestimators),
        cmocka_unit_test(line_prosac_and_reproducible),
        cmocka_unit_test(line_bounds_cancel_workspace),
        cmocka_unit_test(line_bad_input),
        cmocka_unit_test(false_consensus_unconfirmed),
        cmocka_unit_test(line_refine),
        cmocka_unit_test(line_batch_hook),
        cmocka_unit_test(line_old_model_size),
    };
    return cmocka_run_group_tests_name("robust", tests, NULL, NULL);
}
